#include "replay/topic_profile.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <utility>

#include "common/error.hpp"
#include "common/params/nearest_key.hpp"

namespace pccbf::replay {
namespace {

constexpr char kImage[] = "sensor_msgs/Image";
constexpr char kCompressedImage[] = "sensor_msgs/CompressedImage";

// The defaults of one role.
struct RoleSpec {
  Role role;
  const char* name;
  bool under_camera;              // The topic is relative to the camera prefix.
  const char* topic;              // The raw (or only) topic.
  std::vector<std::string> types; // Types of the raw (or only) variant.
  const char* compressed_suffix;  // Appended to the raw topic for the compressed variant, or "".
};

const std::array<RoleSpec, kNumRoles>& Specs() {
  static const std::array<RoleSpec, kNumRoles> specs{{
      {Role::kDepth, "depth", true, "depth/depth_registered", {kImage}, "/compressedDepth"},
      {Role::kColor, "color", true, "rgb/image_rect_color", {kImage}, "/compressed"},
      {Role::kDepthInfo, "depth_info", true, "depth/camera_info", {"sensor_msgs/CameraInfo"}, ""},
      {Role::kColorInfo, "color_info", true, "rgb/camera_info", {"sensor_msgs/CameraInfo"}, ""},
      {Role::kOdom, "odom", true, "odom", {"nav_msgs/Odometry"}, ""},
      {Role::kPose, "pose", true, "pose", {"geometry_msgs/PoseStamped"}, ""},
      {Role::kTf, "tf", false, "/tf", {"tf2_msgs/TFMessage", "tf/tfMessage"}, ""},
      {Role::kTfStatic, "tf_static", false, "/tf_static", {"tf2_msgs/TFMessage", "tf/tfMessage"}, ""},
      {Role::kDetections, "detections", false, "/yolo_detector/detected_bounding_boxes",
       {"vision_msgs/Detection2DArray"}, ""},
      {Role::kCmdVel, "cmd_vel", false, "/cmd_vel", {"geometry_msgs/Twist"}, ""},
      {Role::kPath, "path", false, "/path_predict", {"nav_msgs/Path"}, ""},
  }};
  return specs;
}

const RoleSpec& Spec(Role role) { return Specs()[static_cast<std::size_t>(role)]; }

bool HasCompressedVariant(const RoleSpec& spec) { return spec.compressed_suffix[0] != '\0'; }

std::string RoleList() {
  std::string list;
  for (const RoleSpec& spec : Specs()) list += (list.empty() ? "" : ", ") + std::string(spec.name);
  return list;
}

// The types a role accepts, for messages: "sensor_msgs/Image or sensor_msgs/CompressedImage".
std::string ExpectedTypes(const RoleSpec& spec) {
  std::string text;
  for (const std::string& type : spec.types) text += (text.empty() ? "" : " or ") + type;
  if (HasCompressedVariant(spec)) text += std::string(" or ") + kCompressedImage;
  return text;
}

bool IsRawType(const RoleSpec& spec, const std::string& type) {
  for (const std::string& accepted : spec.types) {
    if (type == accepted) return true;
  }
  return false;
}

bool IsCompressedType(const RoleSpec& spec, const std::string& type) {
  return HasCompressedVariant(spec) && type == kCompressedImage;
}

using TopicTypes = std::map<std::string, std::string>;

constexpr char kDefaultPrefix[] = "/zed2i/zed_node/";
constexpr char kZed2Prefix[] = "/zed2/zed_node/";

// True when `relative` is a camera role's default topic or its compressed variant.
bool IsCameraTopic(const std::string& relative) {
  for (const RoleSpec& spec : Specs()) {
    if (!spec.under_camera) continue;
    if (relative == spec.topic) return true;
    if (HasCompressedVariant(spec) && relative == spec.topic + std::string(spec.compressed_suffix)) return true;
  }
  return false;
}

// Counts the camera-relative default topics present under `prefix`.
int CountCameraTopics(const TopicTypes& topics, const std::string& prefix) {
  int count = 0;
  for (const auto& [name, type] : topics) {
    if (name.compare(0, prefix.size(), prefix) == 0 && IsCameraTopic(name.substr(prefix.size()))) ++count;
  }
  return count;
}

// Every prefix ending in "zed2i/zed_node/" or "zed2/zed_node/" that holds camera topics, best
// first: most camera topics, then the root ZED2i and ZED2 prefixes, then name order.
std::vector<std::string> CameraPrefixes(const TopicTypes& topics) {
  std::map<std::string, int> counts;
  for (const auto& [name, type] : topics) {
    for (const char* marker : {kDefaultPrefix, kZed2Prefix}) {
      const std::size_t at = name.rfind(marker);
      if (at == std::string::npos) continue;
      const std::string prefix = name.substr(0, at + std::strlen(marker));
      if (IsCameraTopic(name.substr(prefix.size()))) ++counts[prefix];
    }
  }
  std::vector<std::string> prefixes;
  for (const auto& entry : counts) prefixes.push_back(entry.first);
  const auto rank = [](const std::string& prefix) { return prefix == kDefaultPrefix ? 0 : prefix == kZed2Prefix ? 1 : 2; };
  std::stable_sort(prefixes.begin(), prefixes.end(), [&](const std::string& a, const std::string& b) {
    if (counts[a] != counts[b]) return counts[a] > counts[b];
    return rank(a) < rank(b);
  });
  return prefixes;
}

// "/robot1/zed2i/zed_node/" -> "--camera-ns /robot1/zed2i/zed_node".
std::string CameraNsOption(const std::string& prefix) { return "--camera-ns " + prefix.substr(0, prefix.size() - 1); }

std::string CameraName(const std::string& prefix) {
  const std::string zed2 = kZed2Prefix;
  const bool is_zed2 = prefix.size() >= zed2.size() && prefix.compare(prefix.size() - zed2.size(), zed2.size(), zed2) == 0;
  return is_zed2 ? "zed2" : "zed2i";
}

// Chooses the camera prefix: the one `camera_ns` names, else the best detected.
void ChoosePrefix(const TopicTypes& topics, const std::string& camera_ns, TopicProfile* profile) {
  std::vector<std::string> detected = CameraPrefixes(topics);
  if (!camera_ns.empty()) {
    PCCBF_THROW_UNLESS(camera_ns[0] == '/', kConfig,
                       "--camera-ns " + camera_ns + ": expected an absolute namespace such as /robot1/zed2i/zed_node");
    std::string prefix = camera_ns;
    while (prefix.size() > 1 && prefix.back() == '/') prefix.pop_back();
    prefix += prefix == "/" ? "" : "/";
    if (CountCameraTopics(topics, prefix) == 0) {
      std::string options;
      for (const std::string& p : detected) options += (options.empty() ? "" : " or ") + CameraNsOption(p);
      ThrowConfigError("--camera-ns " + camera_ns + ": the bag has no camera topics under " + prefix +
                       (options.empty() ? "; it has no ZED2i or ZED2 camera topics at all"
                                        : "; did you mean " + options + "?"));
    }
    profile->prefix = prefix;
    detected.erase(std::remove(detected.begin(), detected.end(), prefix), detected.end());
  } else if (detected.empty()) {
    profile->prefix = kDefaultPrefix;
  } else {
    profile->prefix = detected.front();
    detected.erase(detected.begin());
  }
  profile->camera = CameraName(profile->prefix);
  profile->other_prefixes = detected;
}


// Uses `topic` for the role when the bag has it with a usable type. Returns false (and sets a
// note when the bag has it with another type) otherwise.
bool TryUse(const RoleSpec& spec, const TopicTypes& topics, const std::string& topic,
            ResolvedRole* resolved) {
  const auto it = topics.find(topic);
  if (it == topics.end()) return false;
  const bool raw = IsRawType(spec, it->second);
  if (!raw && !IsCompressedType(spec, it->second)) {
    if (!resolved->note.empty()) resolved->note += "; ";
    resolved->note += topic + " has type " + it->second + ", expected " + ExpectedTypes(spec);
    return false;
  }
  resolved->present = true;
  resolved->topic = topic;
  resolved->datatype = it->second;
  resolved->variant = raw ? TopicVariant::kRaw : TopicVariant::kCompressed;
  return true;
}

ResolvedRole ResolveRemapped(const RoleSpec& spec, const TopicTypes& topics, const std::string& topic) {
  ResolvedRole resolved;
  resolved.role = spec.role;
  resolved.remapped = true;
  resolved.looked_for = topic;
  const auto it = topics.find(topic);
  if (it == topics.end()) return resolved;
  if (!TryUse(spec, topics, topic, &resolved)) {
    ThrowConfigError("--topic " + std::string(spec.name) + ":=" + topic + ": " + topic + " has type " +
                     it->second + ", expected " + ExpectedTypes(spec));
  }
  const std::string compressed = topic + spec.compressed_suffix;
  if (HasCompressedVariant(spec) && resolved.variant == TopicVariant::kRaw && topics.count(compressed)) {
    resolved.ignored.push_back(compressed);
  }
  return resolved;
}

ResolvedRole ResolveDefault(const RoleSpec& spec, const TopicTypes& topics, const std::string& prefix) {
  ResolvedRole resolved;
  resolved.role = spec.role;
  const std::string raw = (spec.under_camera ? prefix : std::string()) + spec.topic;
  resolved.looked_for = raw;
  const bool raw_used = TryUse(spec, topics, raw, &resolved);
  if (!HasCompressedVariant(spec)) return resolved;
  const std::string compressed = raw + spec.compressed_suffix;
  if (raw_used) {
    const auto it = topics.find(compressed);
    if (it != topics.end() && IsCompressedType(spec, it->second)) resolved.ignored.push_back(compressed);
    return resolved;
  }
  (void)TryUse(spec, topics, compressed, &resolved);
  return resolved;
}

// "did you mean --topic color:=/a or --topic color:=/b?", or which types the bag lacks.
std::string RemapHint(const ResolvedRole& role) {
  const RoleSpec& spec = Spec(role.role);
  if (role.close_matches.empty()) return "the bag has no topic of type " + ExpectedTypes(spec);
  std::string hint;
  for (const std::string& match : role.close_matches) {
    hint += (hint.empty() ? "" : " or ") + ("--topic " + std::string(spec.name) + ":=" + match);
  }
  return "did you mean " + hint + "?";
}

// Fills close_matches and the note of each missing role: the bag's topics of a usable type
// that no other role uses, nearest to the name looked for.
void SuggestCloseMatches(const TopicTypes& topics, TopicProfile* profile) {
  std::set<std::string> used;
  for (const ResolvedRole& role : profile->roles) {
    if (role.present) used.insert(role.topic);
  }
  for (ResolvedRole& role : profile->roles) {
    if (role.present) continue;
    const RoleSpec& spec = Spec(role.role);
    std::vector<std::pair<std::size_t, std::string>> ranked;
    for (const auto& [name, type] : topics) {
      if (used.count(name) == 0 && (IsRawType(spec, type) || IsCompressedType(spec, type))) {
        ranked.emplace_back(params::EditDistance(name, role.looked_for), name);
      }
    }
    std::sort(ranked.begin(), ranked.end());
    for (std::size_t i = 0; i < ranked.size() && i < 3; ++i) role.close_matches.push_back(ranked[i].second);
    if (role.remapped) {
      role.note = "remapped to " + role.looked_for + ", which is not in the bag; " + RemapHint(role);
    } else if (!role.close_matches.empty()) {
      role.note += (role.note.empty() ? "" : "; ") + role.looked_for + " is not in the bag; " + RemapHint(role);
    }
  }
}

bool Missing(const TopicProfile& profile, Role role) { return !profile.role(role).present; }

}  // namespace

const std::array<Role, kNumRoles>& AllRoles() {
  static const std::array<Role, kNumRoles> roles = [] {
    std::array<Role, kNumRoles> all{};
    for (std::size_t i = 0; i < kNumRoles; ++i) all[i] = Specs()[i].role;
    return all;
  }();
  return roles;
}

const char* RoleName(Role role) { return Spec(role).name; }

const char* VariantName(TopicVariant variant) {
  return variant == TopicVariant::kRaw ? "raw" : "compressed";
}

std::vector<TopicRemap> ParseTopicRemaps(const std::vector<std::string>& specs) {
  std::vector<TopicRemap> remaps;
  std::set<Role> seen;
  for (const std::string& text : specs) {
    const std::size_t sep = text.find(":=");
    const std::string usage = "--topic " + text + ": expected ROLE:=/TOPIC with ROLE one of " + RoleList();
    if (sep == std::string::npos) ThrowConfigError(usage);
    const std::string name = text.substr(0, sep);
    const std::string topic = text.substr(sep + 2);
    const RoleSpec* found = nullptr;
    for (const RoleSpec& spec : Specs()) {
      if (name == spec.name) found = &spec;
    }
    if (found == nullptr) {
      ThrowConfigError("--topic " + text + ": unknown role '" + name + "'; the roles are " + RoleList());
    }
    if (topic.size() < 2 || topic[0] != '/' || topic.find_first_of(" \t") != std::string::npos) {
      ThrowConfigError("--topic " + text + ": the topic must be an absolute name such as /my/" + name);
    }
    if (!seen.insert(found->role).second) {
      ThrowConfigError("--topic " + text + ": role '" + name + "' is remapped more than once");
    }
    remaps.push_back({found->role, topic});
  }
  return remaps;
}

TopicProfile ResolveTopicProfile(const std::vector<BagTopicType>& topics,
                                 const std::vector<TopicRemap>& remaps, const std::string& camera_ns) {
  TopicTypes types;
  for (const BagTopicType& topic : topics) types.emplace(topic.name, topic.datatype);
  TopicProfile profile;
  ChoosePrefix(types, camera_ns, &profile);
  for (const RoleSpec& spec : Specs()) {
    const TopicRemap* remap = nullptr;
    for (const TopicRemap& candidate : remaps) {
      if (candidate.role == spec.role) remap = &candidate;
    }
    profile.roles[static_cast<std::size_t>(spec.role)] =
        remap ? ResolveRemapped(spec, types, remap->topic) : ResolveDefault(spec, types, profile.prefix);
  }
  SuggestCloseMatches(types, &profile);
  return profile;
}

void RequireRemappedTopics(const TopicProfile& profile) {
  for (const ResolvedRole& role : profile.roles) {
    if (!role.remapped || role.present) continue;
    ThrowConfigError("--topic " + std::string(RoleName(role.role)) + ":=" + role.looked_for + ": " + role.looked_for +
                     " is not in the bag; " + RemapHint(role));
  }
}

bool CanReplay(const TopicProfile& profile) {
  return !Missing(profile, Role::kDepth) &&
         !(Missing(profile, Role::kOdom) && Missing(profile, Role::kPose));
}

std::vector<ReplayConsequence> ReplayConsequences(const TopicProfile& profile) {
  std::vector<ReplayConsequence> lines;
  const auto add_if = [&](bool condition, const char* line, bool blocks = false) {
    if (condition) lines.push_back({line, blocks});
  };
  // The lines of depth, colour and the pose carry the role's note: what was looked for, what to remap.
  const auto add_with_note = [&](Role role, const std::string& line, bool blocks) {
    if (!Missing(profile, role)) return;
    const std::string& note = profile.role(role).note;
    lines.push_back({line + (note.empty() ? "" : " (" + note + ")"), blocks});
  };
  const bool no_color = Missing(profile, Role::kColor);
  add_with_note(Role::kDepth, "no depth image: a replay cannot run, the pipeline needs depth frames", true);
  add_with_note(Role::kColor, "no colour image: FastestDet cannot run offline and frames show depth only", false);
  add_if(Missing(profile, Role::kDepthInfo), "no depth camera_info: the configured intrinsics will be used");
  add_if(Missing(profile, Role::kColorInfo), "no colour camera_info: the configured intrinsics will be used");
  if (Missing(profile, Role::kOdom)) {
    if (Missing(profile, Role::kPose)) {
      add_with_note(Role::kOdom, "no odometry or pose: a replay cannot run, the pipeline needs a pose", true);
    }
    add_if(!Missing(profile, Role::kPose), "no odometry: the camera's pose topic gives the robot pose");
  }
  add_if(Missing(profile, Role::kTf), "no /tf: transforms come from odometry and /tf_static only");
  add_if(Missing(profile, Role::kTfStatic), "no /tf_static: the configured camera extrinsics will be used");
  if (Missing(profile, Role::kDetections)) {
    add_if(!no_color, "no recorded 2-D detections: person boxes only from FastestDet (the model shipped with pccbf, or detector.model_path)");
    add_if(no_color,
           "no recorded 2-D detections and no colour image: the YOLO-Fusion detector has no input, "
           "only the depth detectors run");
  }
  add_if(Missing(profile, Role::kCmdVel),
         "no /cmd_vel: no field record of the planner's commands to compare against, and "
         "--timing recorded is not available");
  add_if(Missing(profile, Role::kPath), "no /path_predict: no field record of predicted paths to compare against");
  return lines;
}

}  // namespace pccbf::replay
