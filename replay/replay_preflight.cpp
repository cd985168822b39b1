#include "replay/replay_preflight.hpp"

#include <memory>
#include <optional>

#include "replay/bag_reader.hpp"
#include "replay/decode_camera_info.hpp"
#include "replay/decode_depth.hpp"

namespace pccbf::replay {
namespace {

// The first message of `topic`, or nullopt when it has none.
std::optional<RawMessage> FirstMessage(BagReader& bag, const std::string& topic) {
  // One message is wanted: reading ahead would decompress chunks for nothing.
  const std::unique_ptr<MessageSource> source = bag.Messages({topic}, 0, 0, /*read_ahead=*/false);
  RawMessage message;
  if (!source->Next(&message)) return std::nullopt;
  return message;
}

std::string SizeText(int width_px, int height_px) {
  return std::to_string(width_px) + "x" + std::to_string(height_px) + " px";
}

}  // namespace

std::vector<std::string> PreflightProblems(const std::string& bag_path, const TopicProfile& profile,
                                           const CameraIntrinsics& configured) {
  std::vector<std::string> problems;
  const ResolvedRole& depth_role = profile.role(Role::kDepth);
  if (!depth_role.present) return problems;
  BagReader bag(bag_path);
  const std::optional<RawMessage> depth_message = FirstMessage(bag, depth_role.topic);
  if (!depth_message) return {depth_role.topic + ": no message, expected depth frames"};
  const DecodeResult<DepthFrame> depth = DecodeDepth(*depth_message);
  if (!depth.ok()) problems.push_back(depth.message());

  const ResolvedRole& info_role = profile.role(Role::kDepthInfo);
  if (!info_role.present) {
    if (depth.ok() && (configured.width_px != depth.value().width_px || configured.height_px != depth.value().height_px)) {
      problems.push_back(depth_role.topic + ": depth frames are " +
                         SizeText(depth.value().width_px, depth.value().height_px) +
                         ", the bag has no depth camera_info, and the configured intrinsics (camera.width_px, "
                         "camera.height_px) are for " + SizeText(configured.width_px, configured.height_px));
    }
    return problems;
  }
  const std::optional<RawMessage> info_message = FirstMessage(bag, info_role.topic);
  if (!info_message) return problems;
  const DecodeResult<CameraInfoSample> info = DecodeCameraInfo(*info_message);
  if (!info.ok()) {
    problems.push_back(info.message());
    return problems;
  }
  const std::string distortion = DistortionProblem(info.value());
  if (!distortion.empty()) problems.push_back(info_role.topic + ": " + distortion);
  const CameraIntrinsics& k = info.value().intrinsics;
  if (depth.ok() && (k.width_px != depth.value().width_px || k.height_px != depth.value().height_px)) {
    problems.push_back(info_role.topic + ": camera_info is for " + SizeText(k.width_px, k.height_px) +
                       " but the depth frames on " + depth_role.topic + " are " +
                       SizeText(depth.value().width_px, depth.value().height_px) + ", expected the same size");
  }
  return problems;
}

}  // namespace pccbf::replay
