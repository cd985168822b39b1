#pragma once

/// @file
/// The perception bench: replays a synthetic bag (one written by `pccbf sample`) under one
/// parameter set and compares the perception stages (paper §III-A) with the bag's `/sim/`
/// ground truth (replay/decode_ground_truth.hpp). Every figure is deterministic except the
/// stage costs, which are wall times.
///
/// Views are judged with the bag's true depth camera (replay::GroundTruth::camera()) where the
/// bag has camera_info and /tf_static, else with the pipeline's camera model, so every profile
/// is measured against the same views. The map figures (footprint, recall, false occupied) are
/// taken on the map as it stands after the last perception tick of the window ("at the end").
///
/// How each figure is measured, per perception tick (the depth frame's stamp t):
/// - Tracking: each true pedestrian alive at t is paired with the nearest dynamic obstacle
///   (Kalman position, x-y plane) within max_match_distance_m, closest pairs first, one
///   obstacle per pedestrian. Position error |p_kf - p_true| (x-y) and velocity error
///   |v_kf - v_true| (x-y), m and m/s, over all matched pedestrian-frames.
/// - Visible: the body centre projects into the image, lies in front of the camera within
///   visible_range_m, and the recorded depth at its pixel is within visible_depth_tolerance_m
///   of the centre's depth (not hidden). Detection delay: first matched tick minus first visible
///   tick, s (0 if it was matched first), per pedestrian that was ever visible.
/// - False dynamic tracks: distinct track ids of dynamic obstacles never matched.
/// - Footprint: at the end, occupied static voxels whose centre lies in a pedestrian's swept
///   body (the union over its samples of an upright box of half width 0.5 hypot(w, d) around
///   the body centre, floor to head) and farther than false_occupied_margin_m from every
///   static solid: a wall or a table beside (or, in the simulator, under) a walker's path is
///   the solid's, not the walker's. Goal 0.
/// - Static recall: each static solid's surface is sampled at half the map resolution within
///   the map's height band; a surface voxel is "seen" when at some tick one of its points faces
///   the camera (its outward normal within 90 degrees of the line of sight), is in the image,
///   within surface_view_range_m of the camera, and the recorded depth at its pixel is within
///   surface_depth_tolerance_m of the point's depth. Recall = seen surface voxels occupied at
///   the end (the voxel itself or the one half a voxel outside along the surface normal) / seen
///   surface voxels. It is also given per solid type, per band of the nearest distance the voxel
///   was seen from (1 m bands), per band of the smallest angle it was seen at between the
///   surface normal and the line of sight (30 degree bands) and per band of the number of ticks
///   it was seen in (1, 2-3, 4-9, 10 or more): stereo depth sees a plain wall at a stray pixel
///   or two, which the map's noise filter is meant to drop. And by whether it was ever seen
///   away from people, or only beside them: a sighting is beside a pedestrian when the surface
///   point lies within beside_person_m of his true body (an upright cylinder of radius
///   0.5 hypot(w, d), floor to head) at that tick. Stereo sees a plain wall where a person
///   walking along it gives the matcher an edge, and there the map drops returns as the
///   mover's (his free region, the people mask), so those voxels count, in the recall too, but
///   say why they are missed.
/// - False occupied: occupied static voxels at the end whose centre is farther than
///   false_occupied_margin_m from every static solid and every pedestrian sweep, over all
///   occupied static voxels at the end.
/// - Costs: per tick, the wall time of the latest map update, of detection, tracking and
///   classification, s, and of all of them together. With person_source fastestdet the network's time is taken out of detection +
///   tracking and reported apart, as person_detector_cost_s.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "analysis/parameters.hpp"
#include "replay/decode_ground_truth.hpp"

namespace pccbf::analysis {

/// The bench's own settings (not pipeline parameters).
struct PerceptionBenchOptions {
  double max_match_distance_m = 1.0;       ///< Pedestrian-to-obstacle pairing radius, m, > 0.
  double visible_range_m = 5.0;            ///< Pedestrians count as visible up to this depth, m (ZED2i 5 m).
  double visible_depth_tolerance_m = 0.5;  ///< Not hidden: recorded depth within this of the centre's, m.
  double surface_view_range_m = 4.0;       ///< Surface points count as in view up to this range, m.
  double surface_depth_tolerance_m = 0.2;  ///< Visible surface point: depth within this, m (2 voxels).
  double false_occupied_margin_m = 0.15;   ///< Occupied voxels nearer than this to truth are not false, m.
  double beside_person_m = 0.5;            ///< A surface sighting this near a pedestrian's body is beside him, m.
  std::string camera_ns;                   ///< The camera's namespace; "" = detected (replay/topic_profile.hpp).
};

/// Median, 95th percentile and maximum of a sample; all zero when count is 0.
struct Distribution {
  int count = 0;
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};

/// The summary of values (any order). Percentiles by linear interpolation between ranks.
Distribution Summarize(std::vector<double> values);

/// Seen and occupied surface voxels of one group: a solid type, a distance or an angle band.
struct RecallGroup {
  std::string label;  ///< e.g. "box box", "2-3 m", "30-60 deg".
  int seen = 0;
  int occupied = 0;   ///< Of the seen ones, as the map last held them (at the end, or when its window left them).
};

/// When a pedestrian was first visible and first tracked.
struct PedestrianDelay {
  std::string name;
  bool visible = false;         ///< Ever visible.
  bool tracked = false;         ///< Ever matched to a dynamic obstacle.
  double first_visible_s = 0.0; ///< Bag time since the replay window began, s.
  double first_tracked_s = 0.0;
  double delay_s = 0.0;         ///< max(0, first_tracked_s - first_visible_s), when both.
};

/// A dynamic track that never matched a pedestrian, and what it most likely was.
struct FalseTrack {
  int track_id = -1;
  double first_s = 0.0;                  ///< First and last tick it was dynamic, from the window's start.
  double last_s = 0.0;
  Eigen::Vector2d first_position_m = Eigen::Vector2d::Zero();  ///< Its Kalman position then, in W.
  bool is_human = false;                 ///< Ever marked human (from a person box).
  std::string nearest_solid;             ///< Marker name of the static solid nearest its first box ("" if none).
  double nearest_solid_m = 0.0;          ///< Distance from its first box centre to that solid.
};

/// Every figure of one bench run.
struct PerceptionBenchResult {
  std::string label;                    ///< e.g. "paper" or "paper --set map.use_voxel_filter=false".
  std::vector<std::string> profiles;
  std::vector<std::string> sets;
  std::uint64_t perception_ticks = 0;
  double replayed_s = 0.0;              ///< Length of the replay window, s.
  int num_pedestrians = 0;
  int visible_pedestrian_frames = 0;    ///< Pedestrian-ticks visible.
  int alive_pedestrian_frames = 0;      ///< Pedestrian-ticks with ground truth.
  int matched_pedestrian_frames = 0;
  Distribution position_error_m;
  Distribution velocity_error_mps;
  std::vector<PedestrianDelay> delays;
  Distribution detection_delay_s;       ///< Over pedestrians visible and tracked.
  int num_dynamic_tracks = 0;           ///< Distinct dynamic track ids.
  int num_false_dynamic_tracks = 0;
  std::vector<FalseTrack> false_tracks;  ///< By track id.
  int footprint_voxels = 0;
  int surface_voxels = 0;               ///< Surface voxels in the map's height band, anywhere in the world.
  int surface_voxels_seen = 0;
  int surface_voxels_occupied = 0;      ///< Of the seen ones, as the map last held them.
  double static_recall = 0.0;           ///< surface_voxels_occupied / surface_voxels_seen (0 if none seen).
  /// By solid type and shape ("table cylinder" are a table's legs, "table box" its top, "box
  /// box", "cylinder cylinder"), sorted by label, to say what is missed.
  std::vector<RecallGroup> recall_by_type;
  std::vector<RecallGroup> recall_by_distance;    ///< By nearest viewing distance, 1 m bands.
  std::vector<RecallGroup> recall_by_view_angle;  ///< By smallest viewing angle, 30 degree bands.
  std::vector<RecallGroup> recall_by_ticks_seen;  ///< By the number of ticks seen in: 1, 2-3, 4-9, 10+.
  std::vector<RecallGroup> recall_by_sighting;    ///< "away from people", "only beside people".
  int occupied_voxels = 0;              ///< As the map last held them (at the end, or when its window left them).
  int false_occupied_voxels = 0;
  double false_occupied_rate = 0.0;     ///< false_occupied_voxels / occupied_voxels (0 if none).
  Distribution map_cost_s;              ///< Wall time.
  Distribution detection_cost_s;        ///< Wall time: projection, filter, detectors, ensemble.
  Distribution tracking_cost_s;         ///< Wall time: association and Kalman filters.
  Distribution classification_cost_s;  ///< Wall time: voting and dynamic-region removal.
  Distribution total_cost_s;            ///< Wall time of all stages per tick, without FastestDet.
  Distribution person_detector_cost_s;  ///< FastestDet's wall time per tick (0 unless it runs).
  bool fastestdet = false;              ///< person_source was fastestdet.
  int frame_width_px = 0;
  int frame_height_px = 0;
};

/// One goal of the perception issue and whether a result meets it.
struct BenchGoal {
  std::string name;     ///< e.g. "position error median".
  double value = 0.0;   ///< In the goal's unit.
  std::string unit;     ///< "m", "m/s", "%", "voxels", "ms".
  std::string goal;     ///< e.g. "<= 0.15".
  bool met = false;
};

/// The issues' goals (position median <= 0.15 m, velocity median <= 0.25 m/s, footprint 0,
/// recall >= 90 %, false occupied < 2 %, no false dynamic track, all stages <= 4 ms median and
/// <= 6 ms p95) checked on `result`.
std::vector<BenchGoal> EvaluateGoals(const PerceptionBenchResult& result);

/// The index in recall_by_ticks_seen of a voxel seen in `ticks` ticks (>= 1): 0 for 1 tick,
/// 1 for 2-3, 2 for 4-9, 3 for 10 or more.
int TicksSeenBand(int ticks);

/// Replays `bag_path` with `parameters` (resolved from `request`) and measures every figure.
/// `out_dir` receives the replay's timeline.csv. `progress` may be empty.
/// @throws pccbf::Error (kInput) for a bag without /sim/ ground truth or one RunReplay refuses;
///   (kConfig) for bad options.
PerceptionBenchResult RunPerceptionBench(const std::string& bag_path, const std::string& out_dir,
                                         const ParameterRequest& request,
                                         const replay::GroundTruth& truth,
                                         const PerceptionBenchOptions& options,
                                         const std::function<void(double, double)>& progress);

}  // namespace pccbf::analysis
