// The built-in parameter profiles, as YAML text. Each one lists only the values it sets; the
// layering in parameters.cpp applies them over the built-in defaults in the order named.
// Errors inside a profile point at "profile NAME:LINE", like a user's file.

#include <map>
#include <string>
#include <vector>

#include "analysis/parameters.hpp"
#include "common/error.hpp"

namespace pccbf::analysis {
namespace {

// The paper (Liang, Yang, Dai, IROS 2025) as published. The in-class defaults already hold
// these values; restating them here makes `config show` say where each published one comes from.
constexpr const char* kPaperProfile = R"yaml(# Every value the paper states.
map:
  resolution_m: 0.1            # §IV: "a resolution of 0.1 meter"
  local_update_x_m: 5.0        # §IV: local perception range 5 x 5 m
  local_update_y_m: 5.0
  p_miss: 0.4                  # ours: OctoMap's miss; upstream's 0.25 lets a stereo frame's stray rays clear a surface
  free_sweep_s: 0.5            # ours: a mover's free region covers where it was 0.5 s ago, with a voxel's margin
  free_margin_x_m: 0.1
  free_margin_y_m: 0.1
  evidence_from_measured_rays: true  # ours: a pixel without depth is no evidence of free space
detector:
  range_half_m: 5.0
  yolo_cluster_top_ratio: 0.15 # ours: the paper keeps the largest cluster, often what stands before or behind the person
  yolo_static_map_max_ratio: 0.3  # ours: a box on mapped structure is a false detection
  yolo_person_min_height_m: 1.2  # ours: a person cluster at least this tall at its depth
  yolo_person_min_top_m: 1.0   # ours: a person cluster's points reach at least this high
  yolo_merge_duplicate_people: true  # ours: two boxes lifted onto one person are one
classifier:
  dynamic_velocity_mps: 0.1    # §IV: V_dyn = 0.1 m/s
  voting_ratio: 0.8            # §IV: V_vote = 0.8
  max_skip_ratio: 0.5          # §IV: T_ratio = 0.5
  dynamic_from_yolo: true      # §III-A: YOLO-Fusion plus the U-depth/DBSCAN ensemble
  dynamic_from_voting: true
  dynamic_from_free_space: true  # ours: points landing in space rays had just cleared are a mover's
  voting_static_map_max_ratio: 0.5  # ours: a voting candidate on mapped structure is static
  voting_static_map_slack_m: 0.2   # ours: ... or within stereo's error in front of it
  voting_depth_noise_per_m: 0.0056  # ours: a point's motion counts beyond its stereo depth noise
  voting_skips_hidden_points: true  # ours: what a walker uncovers has not moved
tracker:
  time_base: stamps            # DESIGN §3: Kalman time base from real stamps
  one_box_per_track: true      # ours: a second box beside a track starts its own
  overlap_margin_m: 0.1        # ours: a voxel's slack in the overlap test, for small, shifting boxes up close
  averaging_frames: 9          # ours: velocity over 9 frames (0.6 s); 10, upstream's, tracked a walker late in closed loop
  velocity_noise_by_window: true  # ours: a young track's velocity, from few frames, is trusted less
  keep_unseen_s: 0.15  # ours: a frame the detectors miss does not end a track
ftd:
  num_steps: 30                # eq. (1): N predicted clouds
  model: constant_velocity     # §III-B: constant velocity Kalman filter
  time_base: stamps
risk:
  static_detection: barrier    # eq. (9)
  history_dedup: true          # DESIGN §3: a de-duplicated historical set
  history_removal: behind_robot
  dynamic_source: point_cloud  # eq. (11): dynamic point cloud risk points
  dynamic_rows: whole_track    # ours: a track nearer than delta_d at one step constrains every step, held 2 s
  dynamic_hold_s: 2.0
  plan_rechecks: 3             # ours: a plan that meets a risk point its rows lack is solved again
mpc:
  horizon: 30                  # §IV: N = 30
  fallback: brake              # ours: §III-D's input with zero speed; the paper's keeps driving the old plan
detour:
  enabled: true                # ours: a way round when the fixed-goal cost holds the robot before an obstacle
cbf:
  gamma: 0.9                   # §IV-A: gamma = 0.9
  delta_s_m: 0.271             # §IV-A: delta = 0.271 m
  delta_d_m: 0.271             # eq. (12): delta_d >= delta_s
  barrier: squared             # eqs. (6), (10), (12)
robot:
  max_linear_mps: 1.2          # §IV-B: Jackal, 1.2 m/s
  max_angular_radps: 1.2       # §IV-B: 1.2 rad/s
scheduler:
  detection_period_s: 0.033    # §IV: perception at 33 Hz
  tracking_period_s: 0.033
  classification_period_s: 0.033
  planner_period_s: 0.1        # §IV: planning at 10 Hz
)yaml";

// What the authors' released code does (upstream-algorithms.md), wherever it differs from the
// paper profile, quirks included where they change behaviour.
constexpr const char* kUpstreamProfile = R"yaml(# Faduo-Liang/PCCBF-MPC at 158ef1c, as the code runs.
camera:
  use_bag_camera_info: false   # §2.1: fixed yaml intrinsics
  fx_px: 241.245043295
  fy_px: 242.02536811
  cx_px: 320.13062082
  cy_px: 174.93689173
  use_bag_tf: false            # §2.1: fixed body_to_camera
  extrinsic:
    x_m: 0.0
    y_m: 0.0                   # no 6 cm lateral offset
    z_m: 0.3
  map_depth_scale: 10          # §1.2: 0.1 m depth quantisation for the map
  detector_depth_scale: 100    # §1.2: 1 cm for the detector
depth:
  too_near: clamp              # §2.2: d < 0.3 clamps to 0.3 m and counts a hit
map:
  follow_robot: false          # §2.2: a fixed box, x, y in [-20, 20] m around the odometry origin
  size_x_m: 40.0
  size_y_m: 40.0
  p_miss: 0.25                 # §2.1: dynamic_map_param.yaml
  use_voxel_filter: false      # §2.2: plain log-odds, no voxel filter in the map
  clear_only_in_view: false    # §2.2: every voxel a ray crosses takes the miss
  people_mask_max_age_s: 0.0   # §2.2: person pixels enter the map like any other
  hold_coasting_movers: false  # §3.7: no track coasts
  evidence_from_measured_rays: false  # no free-space evidence upstream: every miss counts alike
  upstream_ray_counting: true  # §2.2: free ends and walk stops count their misses (occupancyMap.cpp 642-652, 858-888)
  upstream_free_region: true   # §3.11: top at centre + height + 0.3, every voxel touched set free
  free_sweep_s: 0.0            # §3.11: the box itself, with wide margins
  free_margin_x_m: 0.3
  free_margin_y_m: 0.5         # §3.11: 0.3 + 2 resolutions
detector:
  too_far: clamp               # §3.1: d > 5.0 becomes 5.0 and counts
  ground_height_m: 0.0         # §3 ground_height
  dbscan_metric: squared       # §3.3: epsilon compared with the squared distance
  voxel_representative: filling_point  # §3.2: the point that reaches 15, camera-centred grid
  voxel_range_fraction: 0.0    # §3.2: a fixed 15 points per voxel
  person_box_from_yolo: false  # §3.6: the union of the YOLO and the depth box
  yolo_confirms_single_depth_box: false  # §3.6: a near YOLO box needs a UV-DBSCAN pair
  movers_confirm_single_depth_box: false  # §3.6: every unpaired depth box is dropped
  yolo_box_shrink_px: 10       # §3.5: a 10 px rim whatever the box's size
  yolo_box_shrink_ratio: 0.0
  yolo_merge_duplicate_people: false  # §3.5: each box lifts its own cluster
  dbscan_epsilon: 0.1
  yolo_dbscan_epsilon: 0.05
  yolo_border_erase_px: 5      # §3.1: YOLO rectangles drawn as zero depth
  yolo_cluster_top_ratio: 0.0  # §3.5: the largest cluster
  yolo_person_min_height_m: 0.0
  yolo_person_min_top_m: 0.0
  yolo_static_map_max_ratio: 1.0  # §3.5: every box's cluster is a person
  keep_stale_yolo_boxes: true  # §3.5
  person_boxes_without_points: true  # §3.6: emptyPoints, emptyPcFeat
  person_boxes_reuse_s: 1.0e9  # §3.5: the latest message's boxes, whatever their age
  uv_blur_rows: 9              # §3.4: cv::Size(5,9) is 5 columns x 9 rows
  uv_blur_cols: 5
  uv_resize_linear: true       # §3.4: INTER_LINEAR half-width resize, holes as 0
  uv_area_from_edges: true     # §3.4: cv::Rect area, (columns - 1) x (rows - 1)
  uv_bottom_below_run: false   # §3.4: y_down = j, not j + 15
  bag_center_is_top_left: true # §1.3: bbox.center carries the top-left corner
  use_own_extrinsic: true      # §3: body_to_camera (0.065, 0.01, 0.12)
tracker:
  motion_model: constant_acceleration  # §3.8
  time_base: fixed             # §3.8: dt = 0.033 s whatever the real interval
  fixed_dt_s: 0.033
  clear_on_missed_tick: true   # §3.7
  coast_out_of_view_s: 0.0     # §3.7: a track no box continued ends
  keep_unseen_s: 0.0
  max_match_distance_m: 0.0    # §3.7: any track of the highest similarity
  one_box_per_track: false     # §3.7: no one-to-one constraint
  overlap_margin_m: 0.0        # §3.7: the 3-D IoU with the propagated box is non-zero
  velocity_noise_by_window: false  # §3.8: e_r_vel whatever the window
classifier:
  dynamic_from_voting: false   # §3.9: only YOLO-confirmed persons are dynamic
  dynamic_from_free_space: false
  voting_static_map_max_ratio: 1.0
  voting_static_map_slack_m: 0.0
  voting_depth_noise_per_m: 0.0
  voting_skips_hidden_points: false
  reshape_first_box_only: true # §3.9
ftd:
  model: obs_kf                # §4.1
  time_base: fixed             # §4.1: T = 0.1 s fixed
  fixed_dt_s: 0.1
  use_slot_hack: true          # §4.1: x > 10 m forced into one slot
risk:
  band_min_z_m: 0.0            # §5: voxel centre z in [0, 0.3]
  band_max_z_m: 0.3
  static_detection: thresholds # §5
  forward_threshold_m: 0.533
  inverse_threshold_m: 0.311
  inverse_second_half_only: true
  use_nearest_step1_point: true
  use_occupied_state_point: true
  use_last_step: false         # §6.2: slot 30 is never read
  history_dedup: false         # §6.2: repeats are appended every cycle
  history_removal: x_ahead     # §6.2: drop when o.x < x_robot + 0.3
  history_margin_m: 0.3
  dynamic_source: kf_centre    # §6.3
  dynamic_rows: per_step       # eq. (11), should dynamic_source be point_cloud
  plan_rechecks: 0             # §6.3: risk points from the previous prediction only
mpc:
  fallback: previous_plan      # §6.5
detour:
  enabled: false               # §6.6: the fixed goal only
cbf:
  gamma: 0.7                   # §6.1
  delta_s_m: 0.333
  delta_d_m: 0.533
  barrier: linear              # §6.1: |p - o| - delta
  use_inside_recovery: false   # eq. (4) at every step, x_0 inside or not
solver:
  use_warm_start: false        # §6.4: Opti starts from zeros
  linear_solver: mumps         # §6.4: Ipopt's default under CasADi
  mumps_scaling: 77            # §6.4: Ipopt's defaults under CasADi
  mumps_mem_percent: 1000
)yaml";

// The real-robot experiment of §IV-A.
constexpr const char* kTurtlebot4Profile = R"yaml(# TurtleBot4, paper §IV-A.
robot:
  name: turtlebot4
  max_linear_mps: 0.3
  max_angular_radps: 1.2
  length_m: 0.342              # 342 x 339 x 351 mm
  width_m: 0.339
  height_m: 0.351
cbf:
  gamma: 0.9
  delta_s_m: 0.271
  delta_d_m: 0.271
risk:
  band_max_z_m: 0.451          # robot height + 0.1 m
)yaml";

// The simulation robot of §IV-B with upstream's safe distances.
constexpr const char* kJackalProfile = R"yaml(# Clearpath Jackal, paper §IV-B; safe distances of the upstream code.
robot:
  name: jackal
  max_linear_mps: 1.2
  max_angular_radps: 1.2
  length_m: 0.508              # 508 x 430 x 250 mm
  width_m: 0.43
  height_m: 0.25
cbf:
  delta_s_m: 0.333
  delta_d_m: 0.533
risk:
  band_max_z_m: 0.35           # robot height + 0.1 m
)yaml";

const std::map<std::string, std::string>& Profiles() {
  static const std::map<std::string, std::string> profiles = {{"paper", kPaperProfile},
                                                              {"upstream", kUpstreamProfile},
                                                              {"turtlebot4", kTurtlebot4Profile},
                                                              {"jackal", kJackalProfile}};
  return profiles;
}

}  // namespace

std::vector<std::string> ProfileNames() { return {"paper", "upstream", "turtlebot4", "jackal"}; }

const std::string& ProfileYaml(const std::string& name) {
  const auto found = Profiles().find(name);
  if (found == Profiles().end()) {
    std::string known;
    for (const std::string& profile : ProfileNames()) known += (known.empty() ? "" : ", ") + profile;
    ThrowConfigError("unknown profile '" + name + "'; known profiles: " + known);
  }
  return found->second;
}

}  // namespace pccbf::analysis
