#pragma once

/// @file
/// The replay run: the one place that knows both a bag's events and the pipeline's stages
/// (DESIGN.md §1). It resolves the bag's topics (replay/topic_profile.hpp), runs the bag-time
/// scheduler with the stage timers of the active profile, decodes each message into the
/// pipeline's input types, keeps what every timer callback may see (the latest frames, the
/// pose history, the tf tree, the camera model), runs the planner on its timer
/// (planner_tick.hpp), and writes `timeline.csv` and `ticks.csv` (ticks_csv.hpp) into the
/// output folder, with `report.json` (report_json.hpp: near-collision events and their likely
/// causes, the run's metrics), `report.html` (report_html.hpp) and, when asked for, `frames/` and `video.mp4`
/// (panel_recorder.hpp). Bad messages are skipped and counted per topic and reason, never fatal (an invalid transform
/// drops only itself from its TFMessage); a bag that cannot be replayed at all (no depth, no
/// pose, not one usable depth frame) is an error.
///
/// The camera model is settled once, at the first timer tick after a depth frame when the
/// bag's depth camera_info and its tf chain from camera.base_frame to the frame's optical frame
/// have arrived, or camera.model_wait_s after the first depth frame, whichever comes first;
/// stage ticks wait meanwhile (ticks_waiting_for_camera). X_BC is looked up at the depth
/// frame's stamp, a /tf edge's nearest sample serving up to camera.tf_tolerance_s outside its
/// samples. A camera_info with a non-zero distortion vector is refused: the pipeline projects
/// rectified depth only. The window ends at the bag's end whatever --duration says.
///
/// detector.person_source auto becomes the bag's boxes when it has a detections topic, else
/// FastestDet (pipeline::ResolvePersonSource); the summary says which ran.
///
/// When the bag has the simulator's /sim/ ground truth (replay/decode_ground_truth.hpp; read
/// whole before the run), each planner tick also measures the ground-truth clearance at the
/// bag's pose (truth_clearance.hpp), and the events and metrics use it.
///
/// Usage:
/// @code
///   ReplayRequest request;
///   request.bag_path = "run.bag";
///   request.out_dir = "out";
///   ReplaySummary summary = RunReplay(request, parameters, ReplayHooks{});
/// @endcode

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "analysis/near_collision.hpp"
#include "analysis/panel_recorder.hpp"
#include "analysis/parameters.hpp"
#include "analysis/planner_tick.hpp"
#include "analysis/run_metrics.hpp"
#include "pipeline/detector_config.hpp"
#include "pipeline/perception/perception_stage.hpp"
#include "replay/bag_damage.hpp"
#include "replay/scheduler.hpp"
#include "replay/topic_profile.hpp"

namespace pccbf::analysis {

/// What to replay and where to write.
struct ReplayRequest {
  std::string bag_path;
  std::string out_dir;                    ///< Created if missing; "" = write no files (the closed loop).
  std::vector<std::string> topic_remaps;  ///< `role:=/topic`, e.g. `depth:=/cam/depth`.
  std::string camera_ns;                  ///< The camera's namespace; "" = detected (topic_profile.hpp).
  double start_s = 0.0;                   ///< Offset of the window from the bag's first message, s, >= 0.
  double duration_s = 0.0;                ///< Length of the window, s; 0 = to the end of the bag.
  /// False: only the replay layer runs (reading, decoding, scheduling, the timeline); the
  /// pipeline's stages are not called. For timeline-only runs and the replay benchmark.
  bool run_stages = true;
  /// Pictures (panel_recorder.hpp), with stages and an out_dir only: out_dir/frames/NNNNNN.png
  /// per planner tick, out_dir/video.mp4 played at video_speed times real speed.
  bool write_frames = false;
  bool write_video = false;
  double video_speed = 1.0;
  /// out_dir/results.bag (results_bag.hpp), with stages and an out_dir only.
  bool write_results_bag = false;
  /// True: a second thread reads and decompresses the bag ahead of the pipeline (bag_reader.hpp).
  /// The outputs are the same bytes either way.
  bool read_ahead = true;
};

/// Decode outcome of one topic.
struct TopicDecodeCounts {
  std::string role;            ///< The role the topic feeds.
  std::uint64_t received = 0;  ///< Messages delivered by the scheduler.
  std::uint64_t decoded = 0;   ///< Decoded and handed to the inputs.
  /// Messages skipped, by reason ("duplicate stamp", "invalid", ...); "invalid transform"
  /// counts transforms dropped from TFMessages that were otherwise decoded.
  std::map<std::string, std::uint64_t> skipped;
  std::string first_failure;  ///< Why the first message that failed to decode did; "" if none did.
};

/// What a replay did. Deterministic: no wall-clock value is stored here.
struct ReplaySummary {
  replay::TopicProfile topics;
  replay::ScheduleSummary schedule;
  std::vector<std::string> timer_names;             ///< In the schedule's order.
  std::map<std::string, TopicDecodeCounts> decode;  ///< By topic.
  std::vector<std::string> warnings;                ///< Fallbacks taken (camera model, ...).
  TimeNs bag_begin_ns = 0;
  TimeNs bag_end_ns = 0;
  TimeNs window_begin_ns = 0;
  TimeNs window_end_ns = 0;            ///< The last event's time when open-ended.
  bool camera_model_settled = false;   ///< A camera model was chosen (a depth frame came).
  TimeNs camera_model_settled_ns = 0;  ///< The tick that settled it.
  bool intrinsics_from_camera_info = false;
  bool extrinsic_from_tf = false;
  std::uint64_t map_updates = 0;         ///< Depth frames integrated into the map.
  std::uint64_t perception_ticks = 0;    ///< Depth frames run through detection and tracking.
  std::uint64_t ticks_without_pose = 0;  ///< Stage ticks skipped: no pose at the frame's stamp yet.
  /// Stage ticks skipped: the nearest pose was more than scheduler.max_pose_gap_s from the
  /// frame's stamp (a warning gives the largest gap).
  std::uint64_t ticks_pose_too_far = 0;
  TimeNs largest_pose_gap_ns = 0;  ///< The largest such gap.
  /// Stage ticks with a new depth frame skipped while waiting for the camera model.
  std::uint64_t ticks_waiting_for_camera = 0;
  pipeline::PersonSourceChoice person_source;  ///< The person source that ran, and why.
  /// Parts of the bag that could not be read (a cut end, damaged chunks); the run is complete
  /// only when this is empty.
  std::vector<replay::BagDamage> damage;
  std::uint64_t planner_ticks = 0;          ///< Planner timer ticks (with stages).
  std::uint64_t planner_ticks_skipped = 0;  ///< Of those, ticks that could not plan.
  std::uint64_t planner_fallbacks = 0;      ///< Ticks that planned but fell back (§III-D).
  /// Ticks with a recorded /cmd_vel to compare with, and the largest |replayed -
  /// recorded| command difference over them (0 = every compared command bit-identical).
  std::uint64_t commands_compared = 0;
  double max_command_diff_v_mps = 0.0;
  double max_command_diff_omega_radps = 0.0;
  std::string timeline_path;       ///< "" when no files are written.
  std::string ticks_path;          ///< ticks.csv; "" when no files are written.
  PanelRecordingSummary pictures;  ///< Frames and video; empty when not asked for.
  /// Near-collision events (near_collision.hpp), with stages; report.json (report_json.hpp) is
  /// written when files are.
  std::vector<NearCollisionEvent> events;
  /// The run's metrics as the paper's Table I (run_metrics.hpp), with stages.
  RunMetrics metrics;
  std::string report_path;       ///< report.json; "" when no files are written.
  std::string report_html_path;  ///< report.html (report_html.hpp); "" likewise.
  std::string results_bag_path;  ///< results.bag; "" unless asked for.
};

/// One perception tick (the detection timer with a new depth frame), as the bench and the
/// report see it. References are valid during the call only.
struct PerceptionTick {
  TimeNs time_ns = 0;          ///< The tick's bag time.
  const DepthFrame& depth;     ///< The frame processed.
  const OdometrySample& pose;  ///< Robot pose at the frame's stamp.
  const CameraModel& camera;
  const pipeline::PerceptionOutput& output;  ///< Dynamic obstacles and P_dyn,0.
  const pipeline::PerceptionStage& stage;    ///< The map and tracker after the tick.
  double map_cost_s = 0.0;                   ///< Wall time of the latest map update, s (reports only).
  double detect_cost_s = 0.0;                ///< Wall time of this detection and tracking, s (reports only);
                                             ///< stage.last_detection() splits it.
};

/// Optional callbacks of a run; any may be empty. None of them can change a result.
struct ReplayHooks {
  /// Called now and then with the bag time replayed so far and the window's length, in s.
  std::function<void(double done_s, double total_s)> progress;
  /// Receives one line per warning or skipped message, as it happens.
  std::function<void(const std::string& line)> log;
  /// Called after each perception tick.
  std::function<void(const PerceptionTick& tick)> perception;
  /// Called at each planner tick (runs with stages only), after the tick is recorded.
  std::function<void(const PlannerTick& tick)> planner;
  /// True when `planner` draws PlannerTick::color. Colour frames are decoded to pixels only
  /// then or for FastestDet; otherwise they are checked (size, encoding, a JPEG's end marker)
  /// and PlannerTick::color is null.
  bool planner_draws_color = false;
};

/// Runs the replay.
/// @throws pccbf::Error (kInput) if the bag cannot be read, has no depth topic, holds no
///   usable odometry or pose or no usable depth frame, its depth camera_info has distortion or
///   another size than the depth frames, or (with stages) no depth frame could be used; (kConfig)
///   for a bad remap (a topic not in the bag included), camera namespace or window.
ReplaySummary RunReplay(const ReplayRequest& request, const Parameters& parameters, const ReplayHooks& hooks);

}  // namespace pccbf::analysis
