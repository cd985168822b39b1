#pragma once

/// @file
/// The ZED2i topic profile: which topic of a bag feeds which input of the pipeline.
///
/// A field bag from a ZED2i robot holds the camera wrapper's topics under a prefix
/// (`/zed2i/zed_node/` by default, `/zed2/zed_node/` in the upstream configs), the robot's
/// `/tf` and `/tf_static`, and perhaps the field run's detections and planner outputs
/// (DESIGN.md §4). ResolveTopicProfile takes the bag's topics with their types and the user's
/// remaps (`--topic depth:=/my/depth`) and says, per role, which topic was chosen, with what
/// type and variant, or that the role is missing. It is plain data: no rosbag type appears.
///
/// Usage:
/// @code
///   const std::vector<TopicRemap> remaps = ParseTopicRemaps({"depth:=/cam/depth"});
///   const TopicProfile profile = ResolveTopicProfile(bag_topics, remaps, "/robot1/zed2i/zed_node");
///   if (!CanReplay(profile)) ...;   // ReplayConsequences(profile) says why
///   const ResolvedRole& depth = profile.role(Role::kDepth);
/// @endcode
///
/// Defaults, relative to the camera prefix P:
/// | role | topic | type |
/// |---|---|---|
/// | depth | P`depth/depth_registered` (raw) or P`depth/depth_registered/compressedDepth` | sensor_msgs/Image or sensor_msgs/CompressedImage |
/// | color | P`rgb/image_rect_color` (raw) or P`rgb/image_rect_color/compressed` | sensor_msgs/Image or sensor_msgs/CompressedImage |
/// | depth_info, color_info | P`depth/camera_info`, P`rgb/camera_info` | sensor_msgs/CameraInfo |
/// | odom, pose | P`odom`, P`pose` | nav_msgs/Odometry, geometry_msgs/PoseStamped |
/// | tf, tf_static | `/tf`, `/tf_static` | tf2_msgs/TFMessage (or the older tf/tfMessage) |
/// | detections | `/yolo_detector/detected_bounding_boxes` | vision_msgs/Detection2DArray |
/// | cmd_vel, path | `/cmd_vel`, `/path_predict` | geometry_msgs/Twist, nav_msgs/Path |

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace pccbf::replay {

/// What a topic feeds. The order is the order of reports.
enum class Role {
  kDepth,       ///< Depth images (metres or millimetres), raw or compressedDepth.
  kColor,       ///< Colour images, raw or compressed (jpeg/png).
  kDepthInfo,   ///< The depth camera's camera_info.
  kColorInfo,   ///< The colour camera's camera_info.
  kOdom,        ///< Odometry of the robot.
  kPose,        ///< The camera wrapper's pose.
  kTf,          ///< Dynamic transforms.
  kTfStatic,    ///< Static transforms (camera extrinsics).
  kDetections,  ///< Recorded 2-D person detections of the field run.
  kCmdVel,      ///< Recorded planner commands of the field run.
  kPath,        ///< Recorded predicted paths of the field run.
};
inline constexpr std::size_t kNumRoles = 11;

/// Every role, in report order.
const std::array<Role, kNumRoles>& AllRoles();

/// The role's name as remaps and reports spell it: "depth", "color", "depth_info", ...
const char* RoleName(Role role);

/// Which encoding of an image role a topic carries.
enum class TopicVariant {
  kRaw,         ///< sensor_msgs/Image (or the role's only type for non-image roles).
  kCompressed,  ///< sensor_msgs/CompressedImage (`compressed` or `compressedDepth`).
};

/// "raw" or "compressed".
const char* VariantName(TopicVariant variant);

/// A topic as the bag declares it.
struct BagTopicType {
  std::string name;      ///< e.g. "/zed2i/zed_node/odom".
  std::string datatype;  ///< e.g. "nav_msgs/Odometry".
};

/// One `role:=/topic` remap.
struct TopicRemap {
  Role role = Role::kDepth;
  std::string topic;  ///< Absolute topic name, starting with '/'.
};

/// Parses remaps of the form `role:=/topic`.
/// @throws pccbf::Error (kConfig) naming the remap when it is malformed (no ":=", an empty or
///   relative topic) or the role is unknown; the message lists the roles. A role remapped twice
///   is an error too.
std::vector<TopicRemap> ParseTopicRemaps(const std::vector<std::string>& specs);

/// What the profile chose for one role.
struct ResolvedRole {
  Role role = Role::kDepth;
  bool present = false;       ///< False: the role is missing from the bag.
  std::string topic;          ///< The chosen topic ("" when missing).
  std::string datatype;       ///< Its type ("" when missing).
  TopicVariant variant = TopicVariant::kRaw;
  bool remapped = false;      ///< True when the topic came from a remap.
  /// The topic looked for, present or not: the remap's target, else the default (raw variant)
  /// under the camera prefix. Messages about a missing role name it.
  std::string looked_for;
  std::vector<std::string> ignored;  ///< Other variants present but not used (raw is preferred).
  /// When missing: up to three bag topics of a type the role accepts, not used by another role,
  /// closest in name first (what a `--topic role:=` remap could name).
  std::vector<std::string> close_matches;
  std::string note;           ///< Why a candidate was not used, or what to remap to; or "".
};

/// The outcome of ResolveTopicProfile.
struct TopicProfile {
  std::string camera;  ///< "zed2i" or "zed2": the camera name the prefix was taken from.
  std::string prefix;  ///< The camera topics' prefix, e.g. "/zed2i/zed_node/" or "/robot1/zed2i/zed_node/".
  /// Other prefixes under which the bag holds ZED camera topics (a second camera), best first.
  std::vector<std::string> other_prefixes;
  std::array<ResolvedRole, kNumRoles> roles;  ///< Indexed by Role.

  const ResolvedRole& role(Role r) const { return roles[static_cast<std::size_t>(r)]; }
};

/// Chooses a topic per role among `topics`.
///
/// The camera prefix is `camera_ns` + "/" when given (`--camera-ns /robot1/zed2i/zed_node`).
/// Otherwise it is detected: every prefix ending in `zed2i/zed_node/` or `zed2/zed_node/`, under
/// any namespace, is scored by how many of the default camera topics it holds; the most wins,
/// a tie goes to `/zed2i/zed_node/`, then `/zed2/zed_node/`, then the first in name order. With
/// no camera topics at all the prefix is `/zed2i/zed_node/`. A remapped role uses exactly its
/// remap's topic (missing when the bag lacks it; see `close_matches`). For depth and color, the
/// raw topic is preferred when both variants are present; the other goes into `ignored`. A
/// default topic of another type than the role's is not used (see `note`).
/// @throws pccbf::Error (kConfig) when a remapped topic is in the bag with a type the role
///   cannot use (the message names the remap, the type found and the types expected), or when
///   `camera_ns` is not absolute or holds no camera topic (the message lists the prefixes that do).
TopicProfile ResolveTopicProfile(const std::vector<BagTopicType>& topics,
                                 const std::vector<TopicRemap>& remaps, const std::string& camera_ns = "");

/// For commands that run on the bag (replay, bench): a remap must name a topic of the bag.
/// @throws pccbf::Error (kConfig) "--topic color:=/nope: /nope is not in the bag; did you mean
///   /zed2i/zed_node/rgb/image_rect_color?" for the first remapped role that is missing.
void RequireRemappedTopics(const TopicProfile& profile);

/// True when a replay can run: depth is present, and odom or pose is.
bool CanReplay(const TopicProfile& profile);

/// What one missing input means for a replay.
struct ReplayConsequence {
  std::string text;            ///< e.g. "no odometry or pose: a replay cannot run, the pipeline needs a pose".
  bool blocks_replay = false;  ///< The replay cannot run without it.
};

/// One consequence per missing input, in role order, with the role's note when it has one.
/// Empty when nothing is missing; some entry blocks the replay exactly when CanReplay is false.
std::vector<ReplayConsequence> ReplayConsequences(const TopicProfile& profile);

}  // namespace pccbf::replay
