#include "analysis/internal/replay_sink.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <set>
#include <utility>

#include "analysis/internal/planner_runner.hpp"
#include "common/error.hpp"
#include "pipeline/perception/depth_projection.hpp"
#include "replay/decode_camera_info.hpp"
#include "replay/decode_color.hpp"
#include "replay/decode_depth.hpp"
#include "replay/decode_detections.hpp"
#include "replay/decode_field_record.hpp"
#include "replay/decode_pose.hpp"
#include "replay/pose_buffer.hpp"
#include "replay/tf_tree.hpp"

namespace pccbf::analysis::internal {
namespace {

using replay::DecodeResult;
using replay::Role;
using replay::ScheduledEvent;

std::size_t HeldBytes(const DepthFrame& frame) { return frame.depth_m.size() * sizeof(float); }
std::size_t HeldBytes(const ColorFrame& frame) { return frame.bgr.size(); }

// A frame decoded ahead, on the bag reader's thread.
template <typename Frame>
class PreparedDecode final : public replay::PreparedMessage {
 public:
  explicit PreparedDecode(DecodeResult<Frame> result) : result_(std::move(result)) {}
  std::size_t size_bytes() const override { return result_.ok() ? HeldBytes(result_.value()) : 0; }
  DecodeResult<Frame>& result() { return result_; }

 private:
  DecodeResult<Frame> result_;
};

// The decoded frame the reader prepared with `decode`, or `decode` run now.
template <typename Frame>
DecodeResult<Frame> TakeOrDecode(const replay::RawMessage& message,
                                 DecodeResult<Frame> (*decode)(const replay::RawMessage&)) {
  if (auto* prepared = dynamic_cast<PreparedDecode<Frame>*>(message.prepared.get())) {
    return std::move(prepared->result());
  }
  return decode(message);
}

// Log lines per topic and reason before the rest are only counted.
constexpr int kLogLinesPerReason = 3;
// Progress is reported every this many events.
constexpr std::uint64_t kProgressEvents = 256;

// Everything a timer callback may see: the inputs received up to its time.
struct Inputs {
  std::optional<DepthFrame> depth;
  std::optional<ColorFrame> color;
  std::optional<Detections2D> detections;
  std::optional<replay::CameraInfoSample> depth_info;
  std::optional<replay::CameraInfoSample> color_info;
  replay::PoseBuffer poses;
  replay::TfTree tf;  // With camera.tf_tolerance_s; set by the sink.
  std::vector<VelocityCommand> field_commands;
  std::vector<PlannedPath> field_paths;
  std::optional<CameraModel> camera;
  std::uint64_t pose_samples = 0;
};

CameraIntrinsics ConfiguredIntrinsics(const pipeline::CameraConfig& config) {
  CameraIntrinsics intrinsics;
  intrinsics.width_px = config.width_px;
  intrinsics.height_px = config.height_px;
  intrinsics.fx_px = config.fx_px;
  intrinsics.fy_px = config.fy_px;
  intrinsics.cx_px = config.cx_px;
  intrinsics.cy_px = config.cy_px;
  return intrinsics;
}

// The scheduler's timers, in the pipeline's stage order; StageTimers() lists them so.
enum StageTimer {
  kDetectionTimer,
  kTrackingTimer,
  kClassificationTimer,
  kPredictionTimer,
  kFreeMapTimer,
  kMapUpdateTimer,
  kStaticRiskTimer,
  kPlannerTimer,
};

}  // namespace

std::vector<replay::TimerSpec> StageTimers(const replay::SchedulerConfig& config, const replay::TopicProfile& topics) {
  using replay::SecondsToNs;
  std::vector<replay::TimerSpec> timers{
      {"detection", SecondsToNs(config.detection_period_s), ""},
      {"tracking", SecondsToNs(config.tracking_period_s), ""},
      {"classification", SecondsToNs(config.classification_period_s), ""},
      {"prediction", SecondsToNs(config.prediction_period_s), ""},
      {"free_map", SecondsToNs(config.free_map_period_s), ""},
      {"map_update", SecondsToNs(config.map_update_period_s), ""},
      {"static_risk", SecondsToNs(config.static_risk_period_s), ""},
      {"planner", SecondsToNs(config.planner_period_s), ""},
  };
  if (config.timing == replay::PlannerTiming::kRecorded) {
    const replay::ResolvedRole& cmd_vel = topics.role(Role::kCmdVel);
    PCCBF_THROW_UNLESS(cmd_vel.present, kConfig,
                       "scheduler.timing=recorded needs the field planner's /cmd_vel, and the bag has none "
                       "(remap it with --topic cmd_vel:=/topic, or use --timing nominal)");
    timers.back().follow_topic = cmd_vel.topic;
  }
  return timers;
}

namespace {

// Feeds the scheduler's events to the inputs, the stages and the timeline.
class Sink final : public ReplaySink {
 public:
  Sink(const Parameters& parameters, const ReplayRequest& request, const std::map<std::string, Role>& roles,
       replay::TimelineWriter* timeline, TicksCsvWriter* ticks, ReplaySummary& summary, const ReplayHooks& hooks,
       const replay::GroundTruth* truth)
      : parameters_(parameters),
        run_stages_(request.run_stages),
        color_pixels_(request.run_stages && (summary.person_source.source == pipeline::PersonSource::kFastestDet ||
                                             hooks.planner_draws_color)),
        bag_path_(request.bag_path),
        roles_(roles),
        timeline_(timeline),
        summary_(summary),
        hooks_(hooks),
        detections_(replay::DetectionDecodeOptions{parameters.detector.bag_center_is_top_left}) {
    replay::TfTreeOptions tf_options;
    tf_options.max_extrapolation_s = parameters.camera.tf_tolerance_s;
    inputs_.tf = replay::TfTree(tf_options);
    // Only a run with stages builds them (and loads FastestDet).
    if (run_stages_) {
      pipeline::DetectorConfig detector = parameters.detector;
      detector.person_source = summary_.person_source.source;
      perception_.emplace(pipeline::PerceptionConfigs{parameters.camera, parameters.depth, parameters.map, detector,
                                                      parameters.tracker, parameters.classifier});
      planner_.emplace(parameters, ticks, summary, hooks, truth);
    }
  }

  void OnEvent(const ScheduledEvent& event) override {
    if (event.kind == ScheduledEvent::Kind::kTimer) {
      OnTimer(event);
    } else {
      OnMessage(event);
    }
  }

  std::uint64_t pose_samples() const override { return inputs_.pose_samples; }

  // Only decompressing pixels is worth a second thread: the checks are cheap, and a raw
  // frame's decoding is a copy that costs less than the move of its bytes between the cores
  // (measured: a 20 s raw bag replayed 5 % slower with it).
  replay::MessagePreparer Preparer() const override {
    std::set<std::string> depth_topics, color_topics;
    for (const auto& [topic, role] : roles_) {
      if (role == Role::kDepth && run_stages_) depth_topics.insert(topic);
      if (role == Role::kColor && color_pixels_) color_topics.insert(topic);
    }
    if (depth_topics.empty() && color_topics.empty()) return nullptr;
    return [depth_topics, color_topics](const replay::RawMessage& message) -> std::shared_ptr<replay::PreparedMessage> {
      if (message.type->datatype != "sensor_msgs/CompressedImage") return nullptr;
      if (depth_topics.count(message.topic) != 0) {
        return std::make_shared<PreparedDecode<DepthFrame>>(replay::DecodeDepth(message));
      }
      if (color_topics.count(message.topic) != 0) {
        return std::make_shared<PreparedDecode<ColorFrame>>(replay::DecodeColor(message));
      }
      return nullptr;
    };
  }

 private:
  void OnTimer(const ScheduledEvent& event) {
    if (!inputs_.camera && inputs_.depth && CameraSourcesReady(event.time_ns)) SettleCameraModel(event.time_ns);
    Timeline(event);
    if (!run_stages_) return;
    switch (event.timer_index) {
      case kMapUpdateTimer:
        UpdateMap();
        return;
      case kDetectionTimer:
        DetectAndTrack(event.time_ns);
        return;
      case kPlannerTimer:
        // Static risk points run inside the planner's Step, at the planner's ticks.
        planner_->Tick(event.time_ns, last_perception_ ? &*last_perception_ : nullptr, *perception_, inputs_.poses,
                       inputs_.field_commands, inputs_.color && color_pixels_ ? &*inputs_.color : nullptr,
                       inputs_.camera ? &*inputs_.camera : nullptr);
        return;
      default:
        // Tracking and classification run inside DetectAndTrack, once per new depth frame.
        return;
    }
  }

  // The pose at the current depth frame's stamp, or null (and counted) when none is known yet
  // or the nearest sample is more than scheduler.max_pose_gap_s from the stamp.
  const OdometrySample* PoseAtDepth() {
    const std::optional<replay::PoseAtStamp> pose =
        inputs_.poses.At(inputs_.depth->stamp_ns, parameters_.scheduler.pose_lookup);
    if (!pose) {
      ++summary_.ticks_without_pose;
      return nullptr;
    }
    if (pose->nearest_gap_ns > replay::SecondsToNs(parameters_.scheduler.max_pose_gap_s)) {
      ++summary_.ticks_pose_too_far;
      summary_.largest_pose_gap_ns = std::max(summary_.largest_pose_gap_ns, pose->nearest_gap_ns);
      return nullptr;
    }
    depth_pose_ = pose->sample;
    return &depth_pose_;
  }

  // True when a stage may use the depth frame of `sequence`: one arrived since `used` and the
  // camera model is settled; a new frame waiting for the model is counted.
  bool NewFrameReady(std::uint64_t used) {
    if (depth_sequence_ == used) return false;
    if (!inputs_.camera) ++summary_.ticks_waiting_for_camera;
    return inputs_.camera.has_value();
  }

  // Stage 1, as upstream: only when a depth frame arrived since the last update.
  void UpdateMap() {
    if (!NewFrameReady(mapped_sequence_)) return;
    const OdometrySample* pose = PoseAtDepth();
    if (pose == nullptr) return;
    mapped_sequence_ = depth_sequence_;
    const auto start = std::chrono::steady_clock::now();
    perception_->UpdateMap({*inputs_.depth, *inputs_.camera, *pose, nullptr, nullptr});
    map_cost_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++summary_.map_updates;
  }

  // Stage 2 on each new depth frame, with the latest person boxes and whether they are new.
  void DetectAndTrack(TimeNs time_ns) {
    if (!NewFrameReady(detected_sequence_)) return;
    const OdometrySample* pose = PoseAtDepth();
    if (pose == nullptr) return;
    detected_sequence_ = depth_sequence_;
    const Detections2D* people = inputs_.detections ? &*inputs_.detections : nullptr;
    const bool people_are_new = detections_sequence_ != used_detections_sequence_;
    used_detections_sequence_ = detections_sequence_;
    const ColorFrame* color = inputs_.color && color_pixels_ ? &*inputs_.color : nullptr;
    const auto start = std::chrono::steady_clock::now();
    const pipeline::PerceptionOutput& output = last_perception_.emplace(
        perception_->DetectAndTrack({*inputs_.depth, *inputs_.camera, *pose, people, color, people_are_new}));
    const double cost_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++summary_.perception_ticks;
    if (hooks_.perception) {
      hooks_.perception(
          PerceptionTick{time_ns, *inputs_.depth, *pose, *inputs_.camera, output, *perception_, map_cost_s_, cost_s});
    }
  }

  void OnMessage(const ScheduledEvent& event) {
    const replay::RawMessage& message = *event.message;
    const Role role = roles_.at(message.topic);
    TopicDecodeCounts& counts = summary_.decode[message.topic];
    counts.role = replay::RoleName(role);
    ++counts.received;
    if (event.stamp_check != replay::StampCheck::kOk) {
      const char* reason = event.stamp_check == replay::StampCheck::kDuplicate ? "duplicate stamp" : "backward stamp";
      Skip(event, counts, reason,
           replay::DescribeMessage(message) + ": header stamp " +
               (event.stamp_check == replay::StampCheck::kDuplicate
                    ? "repeats the previous message's; skipped"
                    : "is earlier than the previous message's; skipped"));
      return;
    }
    std::string failure_reason;
    std::string failure_message;
    Decode(role, message, &failure_reason, &failure_message);
    if (!failure_reason.empty()) {
      if (counts.first_failure.empty()) counts.first_failure = failure_message;
      Skip(event, counts, failure_reason, failure_message + "; skipped");
      return;
    }
    for (const std::string& line : dropped_transforms_) Count(event, counts, "invalid transform", line + "; dropped");
    dropped_transforms_.clear();
    ++counts.decoded;
    if (role == Role::kDepth && depth_sequence_++ == 0) first_depth_ns_ = event.time_ns;
    if (role == Role::kDetections) ++detections_sequence_;
    Timeline(event);
  }

  void Skip(const ScheduledEvent& event, TopicDecodeCounts& counts, const std::string& reason,
            const std::string& line) {
    Count(event, counts, reason, line);
    Timeline(event, "skipped: " + reason);
  }

  // Counts a skipped message or part of one (a transform) by reason; logs the first few.
  void Count(const ScheduledEvent& event, TopicDecodeCounts& counts, const std::string& reason,
             const std::string& line) {
    const std::uint64_t seen = ++counts.skipped[reason];
    if (seen <= kLogLinesPerReason) Log(line);
    if (seen == kLogLinesPerReason) {
      Log(event.message->topic + ": further '" + reason + "' messages are only counted");
    }
  }

  // Stores the decoded value into `slot`, or reports the failure.
  template <typename T, typename Slot>
  static void Store(DecodeResult<T>&& result, Slot* slot, std::string* reason, std::string* message) {
    if (!result.ok()) {
      *reason = replay::DecodeFailureName(result.failure());
      *message = result.message();
      return;
    }
    *slot = std::move(result.value());
  }

  void Decode(Role role, const replay::RawMessage& message, std::string* reason, std::string* text) {
    switch (role) {
      // Without stages nothing looks at the pixels or depths: frames are checked, not decoded.
      // Colour pixels are used only by FastestDet and by a hook that draws the camera view.
      case Role::kDepth:
        Store(TakeOrDecode(message, run_stages_ ? replay::DecodeDepth : replay::CheckDepth), &inputs_.depth, reason,
              text);
        return;
      case Role::kColor:
        Store(TakeOrDecode(message, color_pixels_ ? replay::DecodeColor : replay::CheckColor), &inputs_.color, reason,
              text);
        return;
      case Role::kDepthInfo:
        Store(replay::DecodeCameraInfo(message), &inputs_.depth_info, reason, text);
        return;
      case Role::kColorInfo:
        Store(replay::DecodeCameraInfo(message), &inputs_.color_info, reason, text);
        return;
      case Role::kOdom:
      case Role::kPose: {
        std::optional<OdometrySample> sample;
        Store(replay::DecodePose(message), &sample, reason, text);
        if (!sample) return;
        if (!inputs_.poses.Add(*sample)) {
          *reason = "pose stamp not after the previous";
          *text = replay::DescribeMessage(message) + ": pose stamp is not after the previous pose's";
          return;
        }
        ++inputs_.pose_samples;
        return;
      }
      case Role::kTf:
      case Role::kTfStatic: {
        std::optional<int> added;
        Store(inputs_.tf.AddMessage(message, role == Role::kTfStatic, &dropped_transforms_), &added, reason, text);
        return;
      }
      case Role::kDetections:
        Store(detections_.Decode(message), &inputs_.detections, reason, text);
        return;
      case Role::kCmdVel: {
        std::optional<VelocityCommand> command;
        Store(replay::DecodeVelocityCommand(message), &command, reason, text);
        if (command) inputs_.field_commands.push_back(*command);
        return;
      }
      case Role::kPath: {
        std::optional<PlannedPath> path;
        Store(replay::DecodePlannedPath(message), &path, reason, text);
        if (path) inputs_.field_paths.push_back(std::move(*path));
        return;
      }
    }
  }

  bool InBag(Role role) const { return roles_.count(summary_.topics.role(role).topic) != 0; }

  // True when the camera model can be settled at `time_ns`: the bag's camera_info and tf chain
  // (as far as the bag has them and the config uses them) have arrived, or camera.model_wait_s
  // has passed since the first depth frame.
  bool CameraSourcesReady(TimeNs time_ns) const {
    const pipeline::CameraConfig& config = parameters_.camera;
    if (time_ns - first_depth_ns_ >= replay::SecondsToNs(config.model_wait_s)) return true;
    const bool wants_info = config.use_bag_camera_info && InBag(Role::kDepthInfo);
    if (wants_info && !inputs_.depth_info) return false;
    const bool wants_tf = config.use_bag_tf && (InBag(Role::kTf) || InBag(Role::kTfStatic));
    return !wants_tf || inputs_.tf.Lookup(config.base_frame, inputs_.depth->frame_id, inputs_.depth->stamp_ns).ok();
  }

  // Settles the camera model from what has arrived, with X_BC at the depth frame's stamp.
  void SettleCameraModel(TimeNs time_ns) {
    const pipeline::CameraConfig& config = parameters_.camera;
    const replay::CameraInfoSample* recorded =
        config.use_bag_camera_info && inputs_.depth_info ? &*inputs_.depth_info : nullptr;
    replay::TfTree no_tf;
    const replay::TfTree& tf = config.use_bag_tf ? inputs_.tf : no_tf;
    replay::CameraModelChoice choice = replay::ChooseCameraModel(
        recorded, ConfiguredIntrinsics(config), tf, config.base_frame, inputs_.depth->frame_id, inputs_.depth->stamp_ns,
        pipeline::ExtrinsicToIsometry(config.extrinsic), summary_.topics.role(Role::kDepthInfo).looked_for);
    const std::string& info_topic = summary_.topics.role(Role::kDepthInfo).topic;
    if (choice.intrinsics_from_camera_info) {
      const std::string problem = replay::DistortionProblem(*recorded);
      PCCBF_THROW_UNLESS(problem.empty(), kInput, bag_path_ + ": " + info_topic + ": " + problem);
    }
    for (const std::string& warning : choice.warnings) {
      summary_.warnings.push_back(warning);
      Log("warning: " + warning);
    }
    const CameraIntrinsics& intrinsics = choice.model.intrinsics;
    const DepthFrame& depth = *inputs_.depth;
    PCCBF_THROW_UNLESS(
        intrinsics.width_px == depth.width_px && intrinsics.height_px == depth.height_px, kInput,
        bag_path_ + ": " + summary_.topics.role(Role::kDepth).topic + ": depth frames are " + std::to_string(depth.width_px) + "x" +
            std::to_string(depth.height_px) + " px but the intrinsics " +
            (choice.intrinsics_from_camera_info ? "of " + summary_.topics.role(Role::kDepthInfo).topic
                                                : std::string("configured (camera.width_px, camera.height_px)")) +
            " are for " + std::to_string(intrinsics.width_px) + "x" + std::to_string(intrinsics.height_px) +
            " px; record camera_info at the depth resolution or set camera.* to match");
    summary_.camera_model_settled = true;
    summary_.camera_model_settled_ns = time_ns;
    summary_.intrinsics_from_camera_info = choice.intrinsics_from_camera_info;
    summary_.extrinsic_from_tf = choice.model.extrinsic_from_tf;
    inputs_.camera = choice.model;
  }

  void Log(const std::string& line) const {
    if (hooks_.log) hooks_.log(line);
  }

  void Timeline(const ScheduledEvent& event, const std::string& note = "") {
    if (timeline_ != nullptr) timeline_->Write(event, note);
  }

  const Parameters& parameters_;
  const bool run_stages_;
  const bool color_pixels_;  // Colour frames are decoded to pixels, not only checked.
  const std::string bag_path_;
  const std::map<std::string, Role>& roles_;
  replay::TimelineWriter* timeline_;  // Null: no timeline is written.
  ReplaySummary& summary_;
  const ReplayHooks& hooks_;
  replay::DetectionDecoder detections_;
  std::optional<pipeline::PerceptionStage> perception_;        // Only when stages run.
  std::optional<pipeline::PerceptionOutput> last_perception_;  // Of the latest detection tick.
  std::optional<PlannerRunner> planner_;                       // Only when stages run.
  Inputs inputs_;
  OdometrySample depth_pose_;
  std::vector<std::string> dropped_transforms_;  // Of the TFMessage being decoded.
  TimeNs first_depth_ns_ = 0;  // Receive time of the first decoded depth frame.
  // Counters of decoded depth frames and detections, and the last ones each stage used.
  std::uint64_t depth_sequence_ = 0;
  std::uint64_t mapped_sequence_ = 0;
  std::uint64_t detected_sequence_ = 0;
  std::uint64_t detections_sequence_ = 0;
  std::uint64_t used_detections_sequence_ = 0;
  double map_cost_s_ = 0.0;
};

}  // namespace

std::unique_ptr<ReplaySink> MakeReplaySink(const Parameters& parameters, const ReplayRequest& request,
                                           const std::map<std::string, replay::Role>& roles,
                                           replay::TimelineWriter* timeline, TicksCsvWriter* ticks,
                                           ReplaySummary& summary, const ReplayHooks& hooks,
                                           const replay::GroundTruth* truth) {
  return std::make_unique<Sink>(parameters, request, roles, timeline, ticks, summary, hooks, truth);
}

}  // namespace pccbf::analysis::internal
