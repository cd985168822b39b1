#include "analysis/internal/replay_checks.hpp"

#include "common/error.hpp"
#include "replay/decode_result.hpp"

namespace pccbf::analysis::internal {

using replay::Role;

namespace {

// "TOPIC: R received, D decoded (first failure: ...)" for a topic the run read, or "" when the
// bag lacks it.
std::string DecodeCountsOf(const ReplaySummary& summary, Role role) {
  const replay::ResolvedRole& resolved = summary.topics.role(role);
  if (!resolved.present) return "";
  const auto counts = summary.decode.find(resolved.topic);
  if (counts == summary.decode.end()) return resolved.topic + ": none received";
  const TopicDecodeCounts& c = counts->second;
  return resolved.topic + ": " + std::to_string(c.received) + " received, " + std::to_string(c.decoded) + " decoded" +
         (c.first_failure.empty() ? "" : "; first failure: " + c.first_failure);
}

// "; the bag has N unreadable part(s), the first at byte B: WHAT" when it has any, else "".
std::string DamageOf(const ReplaySummary& summary) {
  if (summary.damage.empty()) return "";
  const replay::BagDamage& first = summary.damage.front();
  return "; the bag has " + std::to_string(summary.damage.size()) + " unreadable part(s), the first at byte " +
         std::to_string(first.offset_bytes) + ": " + first.what;
}

}  // namespace

void RequireUsableDepth(const ReplayRequest& request, const Parameters& parameters, const ReplaySummary& summary) {
  const std::string& topic = summary.topics.role(Role::kDepth).topic;
  const auto counts = summary.decode.find(topic);
  const std::uint64_t received = counts == summary.decode.end() ? 0 : counts->second.received;
  const std::uint64_t decoded = counts == summary.decode.end() ? 0 : counts->second.decoded;
  const std::string first_failure = counts == summary.decode.end() ? "" : counts->second.first_failure;
  // None in a window that holds only part of the bag: say so, not that the topic is wrong.
  const bool part_of_bag = summary.window_begin_ns > summary.bag_begin_ns ||
                           (summary.window_end_ns != 0 && summary.window_end_ns < summary.bag_end_ns);
  PCCBF_THROW_UNLESS(received > 0 || !part_of_bag, kInput,
                     request.bag_path + ": no depth frame on " + topic + " between " +
                         replay::FormatTimeS(summary.window_begin_ns - summary.bag_begin_ns) + " and " +
                         replay::FormatTimeS(summary.window_end_ns - summary.bag_begin_ns) +
                         " s after the bag's first message; choose a later or longer window");
  PCCBF_THROW_UNLESS(decoded > 0, kInput,
                     request.bag_path + ": no usable depth frame on " + topic + " (" + std::to_string(received) +
                         " received, none decoded" + (first_failure.empty() ? "" : "; first: " + first_failure) +
                         "); expected sensor_msgs/Image 32FC1 or 16UC1, or compressedDepth" + DamageOf(summary));
  if (!request.run_stages || summary.map_updates > 0 || summary.perception_ticks > 0) return;
  const std::string camera_info = DecodeCountsOf(summary, Role::kDepthInfo);
  ThrowInputError(request.bag_path + ": none of the " + std::to_string(decoded) + " depth frames on " + topic +
                  " could be used: " + std::to_string(summary.ticks_without_pose) + " stage ticks had no pose yet, " +
                  std::to_string(summary.ticks_pose_too_far) + " a pose more than scheduler.max_pose_gap_s = " +
                  std::to_string(parameters.scheduler.max_pose_gap_s) + " s from the frame, " +
                  std::to_string(summary.ticks_waiting_for_camera) + " waited for the camera model" +
                  (summary.ticks_waiting_for_camera > 0 && !camera_info.empty() ? " (" + camera_info + ")" : "") +
                  DamageOf(summary));
}

std::string PoseGapWarning(const Parameters& parameters, const ReplaySummary& summary) {
  if (summary.ticks_pose_too_far == 0) return "";
  return std::to_string(summary.ticks_pose_too_far) + " stage ticks skipped: the nearest pose was up to " +
         replay::FormatTimeS(summary.largest_pose_gap_ns) +
         " s from the depth frame's stamp, more than scheduler.max_pose_gap_s = " +
         std::to_string(parameters.scheduler.max_pose_gap_s) + " s";
}

}  // namespace pccbf::analysis::internal
