# Every value the paper states.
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
