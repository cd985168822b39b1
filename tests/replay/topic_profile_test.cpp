#include "replay/topic_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace pccbf::replay {
namespace {

std::vector<std::string> ConsequenceTexts(const TopicProfile& profile) {
  std::vector<std::string> texts;
  for (const ReplayConsequence& c : ReplayConsequences(profile)) texts.push_back(c.text);
  return texts;
}

constexpr char kRoleList[] =
    "depth, color, depth_info, color_info, odom, pose, tf, tf_static, detections, cmd_vel, path";

// The config error `specs` raise, or "" when they parse.
std::string RemapError(const std::vector<std::string>& specs) {
  try {
    (void)ParseTopicRemaps(specs);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    return e.what();
  }
  return "";
}

std::vector<BagTopicType> ZedTopics(const std::string& camera) {
  const std::string p = "/" + camera + "/zed_node/";
  return {{p + "depth/depth_registered", "sensor_msgs/Image"},
          {p + "rgb/image_rect_color", "sensor_msgs/Image"},
          {p + "rgb/image_rect_color/compressed", "sensor_msgs/CompressedImage"},
          {p + "rgb/camera_info", "sensor_msgs/CameraInfo"},
          {p + "depth/camera_info", "sensor_msgs/CameraInfo"},
          {p + "odom", "nav_msgs/Odometry"},
          {"/tf", "tf2_msgs/TFMessage"},
          {"/tf_static", "tf2_msgs/TFMessage"}};
}

TEST(RoleName, RolesAreNamedAsRemapsSpellThem) {
  std::string names;
  for (Role role : AllRoles()) names += (names.empty() ? "" : ", ") + std::string(RoleName(role));
  EXPECT_EQ(names, kRoleList);
}

TEST(ParseTopicRemaps, ParsesRoleAndTopic) {
  const auto remaps = ParseTopicRemaps({"depth:=/my/depth", "cmd_vel:=/robot/cmd_vel"});
  ASSERT_EQ(remaps.size(), 2u);
  EXPECT_EQ(remaps[0].role, Role::kDepth);
  EXPECT_EQ(remaps[0].topic, "/my/depth");
  EXPECT_EQ(remaps[1].role, Role::kCmdVel);
  EXPECT_EQ(remaps[1].topic, "/robot/cmd_vel");
}

TEST(ParseTopicRemaps, RejectsMistakesNamingThemAndListingRoles) {
  EXPECT_EQ(RemapError({"dpth:=/x"}),
            std::string("--topic dpth:=/x: unknown role 'dpth'; the roles are ") + kRoleList);
  EXPECT_EQ(RemapError({"depth=/x"}),
            std::string("--topic depth=/x: expected ROLE:=/TOPIC with ROLE one of ") + kRoleList);
  EXPECT_EQ(RemapError({"depth:=relative"}),
            "--topic depth:=relative: the topic must be an absolute name such as /my/depth");
  EXPECT_EQ(RemapError({"depth:="}), "--topic depth:=: the topic must be an absolute name such as /my/depth");
  EXPECT_EQ(RemapError({"odom:=/a", "odom:=/b"}), "--topic odom:=/b: role 'odom' is remapped more than once");
}

TEST(ResolveTopicProfile, FindsTheZed2iDefaultsAndPrefersRaw) {
  const TopicProfile profile = ResolveTopicProfile(ZedTopics("zed2i"), {});
  EXPECT_EQ(profile.camera, "zed2i");
  EXPECT_EQ(profile.prefix, "/zed2i/zed_node/");
  const ResolvedRole& color = profile.role(Role::kColor);
  EXPECT_TRUE(color.present);
  EXPECT_EQ(color.topic, "/zed2i/zed_node/rgb/image_rect_color");
  EXPECT_EQ(color.variant, TopicVariant::kRaw);
  ASSERT_EQ(color.ignored.size(), 1u);
  EXPECT_EQ(color.ignored[0], "/zed2i/zed_node/rgb/image_rect_color/compressed");
  EXPECT_TRUE(profile.role(Role::kDepth).ignored.empty());
  EXPECT_EQ(profile.role(Role::kOdom).datatype, "nav_msgs/Odometry");
  EXPECT_FALSE(profile.role(Role::kPose).present);
  EXPECT_FALSE(profile.role(Role::kDetections).present);
  EXPECT_TRUE(CanReplay(profile));
  EXPECT_EQ(ConsequenceTexts(profile),
            (std::vector<std::string>{
                "no recorded 2-D detections: person boxes only from FastestDet (the model shipped with pccbf, or "
                "detector.model_path)",
                "no /cmd_vel: no field record of the planner's commands to compare against, and --timing "
                "recorded is not available",
                "no /path_predict: no field record of predicted paths to compare against"}));
}

TEST(ResolveTopicProfile, DetectsTheZed2Prefix) {
  const TopicProfile profile = ResolveTopicProfile(ZedTopics("zed2"), {});
  EXPECT_EQ(profile.camera, "zed2");
  EXPECT_EQ(profile.role(Role::kDepth).topic, "/zed2/zed_node/depth/depth_registered");
  EXPECT_EQ(profile.role(Role::kOdom).topic, "/zed2/zed_node/odom");
}

TEST(ResolveTopicProfile, UsesTheCompressedVariantWhenItIsTheOnlyOne) {
  const TopicProfile profile = ResolveTopicProfile(
      {{"/zed2i/zed_node/depth/depth_registered/compressedDepth", "sensor_msgs/CompressedImage"},
       {"/zed2i/zed_node/pose", "geometry_msgs/PoseStamped"}},
      {});
  const ResolvedRole& depth = profile.role(Role::kDepth);
  EXPECT_TRUE(depth.present);
  EXPECT_EQ(depth.variant, TopicVariant::kCompressed);
  EXPECT_EQ(depth.topic, "/zed2i/zed_node/depth/depth_registered/compressedDepth");
  EXPECT_TRUE(CanReplay(profile));
  const auto lines = ConsequenceTexts(profile);
  EXPECT_NE(std::find(lines.begin(), lines.end(), "no odometry: the camera's pose topic gives the robot pose"),
            lines.end());
}

TEST(ResolveTopicProfile, ADefaultTopicOfAnotherTypeIsNotUsed) {
  const TopicProfile profile = ResolveTopicProfile({{"/cmd_vel", "geometry_msgs/TwistStamped"}}, {});
  const ResolvedRole& cmd_vel = profile.role(Role::kCmdVel);
  EXPECT_FALSE(cmd_vel.present);
  EXPECT_EQ(cmd_vel.note, "/cmd_vel has type geometry_msgs/TwistStamped, expected geometry_msgs/Twist");
  EXPECT_FALSE(CanReplay(profile));
  const auto lines = ConsequenceTexts(profile);
  EXPECT_EQ(lines.front(), "no depth image: a replay cannot run, the pipeline needs depth frames");
  EXPECT_NE(std::find(lines.begin(), lines.end(),
                      "no odometry or pose: a replay cannot run, the pipeline needs a pose"),
            lines.end());
  // Exactly those two block the replay.
  int blocking = 0;
  for (const ReplayConsequence& c : ReplayConsequences(profile)) blocking += c.blocks_replay ? 1 : 0;
  EXPECT_EQ(blocking, 2);
}

TEST(ResolveTopicProfile, RemapsChooseTheirTopic) {
  std::vector<BagTopicType> topics = ZedTopics("zed2i");
  topics.push_back({"/robot/depth", "sensor_msgs/Image"});
  topics.push_back({"/robot/depth/compressedDepth", "sensor_msgs/CompressedImage"});
  topics.push_back({"/robot/odom", "nav_msgs/Odometry"});
  const TopicProfile profile =
      ResolveTopicProfile(topics, ParseTopicRemaps({"depth:=/robot/depth", "pose:=/robot/pose"}));
  const ResolvedRole& depth = profile.role(Role::kDepth);
  EXPECT_TRUE(depth.remapped);
  EXPECT_EQ(depth.topic, "/robot/depth");
  EXPECT_EQ(depth.ignored, std::vector<std::string>{"/robot/depth/compressedDepth"});
  const ResolvedRole& pose = profile.role(Role::kPose);
  EXPECT_FALSE(pose.present);
  EXPECT_TRUE(pose.remapped);
  EXPECT_EQ(pose.note,
            "remapped to /robot/pose, which is not in the bag; the bag has no topic of type geometry_msgs/PoseStamped");
}

// The config error `profile` raises in RequireRemappedTopics, or "" when every remap is found.
std::string RequireError(const TopicProfile& profile) {
  try {
    RequireRemappedTopics(profile);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    return e.what();
  }
  return "";
}

TEST(RequireRemappedTopics, ARemapNotInTheBagNamesItAndTheCloseMatches) {
  const TopicProfile profile = ResolveTopicProfile(ZedTopics("zed2i"), ParseTopicRemaps({"color:=/nope"}));
  const ResolvedRole& color = profile.role(Role::kColor);
  EXPECT_FALSE(color.present);
  // Image topics not used by another role, nearest in name first; depth's topic is taken.
  EXPECT_EQ(color.close_matches, (std::vector<std::string>{"/zed2i/zed_node/rgb/image_rect_color",
                                                           "/zed2i/zed_node/rgb/image_rect_color/compressed"}));
  EXPECT_EQ(RequireError(profile),
            "--topic color:=/nope: /nope is not in the bag; did you mean --topic "
            "color:=/zed2i/zed_node/rgb/image_rect_color or --topic color:=/zed2i/zed_node/rgb/image_rect_color/"
            "compressed?");
  EXPECT_EQ(RequireError(ResolveTopicProfile(ZedTopics("zed2i"), ParseTopicRemaps({"odom:=/zed2i/zed_node/odom"}))),
            "");
}

TEST(ResolveTopicProfile, AMissingDepthSuggestsARemap) {
  const TopicProfile profile = ResolveTopicProfile(
      {{"/cam/depth_image", "sensor_msgs/Image"}, {"/zed2i/zed_node/odom", "nav_msgs/Odometry"}}, {});
  EXPECT_FALSE(profile.role(Role::kDepth).present);
  EXPECT_EQ(profile.role(Role::kDepth).looked_for, "/zed2i/zed_node/depth/depth_registered");
  EXPECT_EQ(ConsequenceTexts(profile).front(),
            "no depth image: a replay cannot run, the pipeline needs depth frames (/zed2i/zed_node/depth/"
            "depth_registered is not in the bag; did you mean --topic depth:=/cam/depth_image?)");
  EXPECT_EQ(profile.role(Role::kDepthInfo).looked_for, "/zed2i/zed_node/depth/camera_info");
}

// ZedTopics under `ns`, e.g. "/robot1/zed2i/zed_node/depth/depth_registered" for ns "robot1".
std::vector<BagTopicType> NamespacedZedTopics(const std::string& ns, std::size_t count) {
  std::vector<BagTopicType> topics;
  for (BagTopicType topic : ZedTopics("zed2i")) {
    if (topic.name.rfind("/zed2i/", 0) != 0 || topics.size() == count) continue;
    topic.name = "/" + ns + topic.name;
    topics.push_back(topic);
  }
  return topics;
}

TEST(ResolveTopicProfile, FindsACameraUnderANamespaceAndNamesTheOthers) {
  std::vector<BagTopicType> topics = NamespacedZedTopics("robot1", 6);
  const std::vector<BagTopicType> second = NamespacedZedTopics("robot2", 2);
  topics.insert(topics.end(), second.begin(), second.end());
  const TopicProfile profile = ResolveTopicProfile(topics, {});
  EXPECT_EQ(profile.camera, "zed2i");
  EXPECT_EQ(profile.prefix, "/robot1/zed2i/zed_node/");
  EXPECT_EQ(profile.other_prefixes, std::vector<std::string>{"/robot2/zed2i/zed_node/"});
  EXPECT_EQ(profile.role(Role::kDepth).topic, "/robot1/zed2i/zed_node/depth/depth_registered");
  EXPECT_EQ(profile.role(Role::kOdom).topic, "/robot1/zed2i/zed_node/odom");
  EXPECT_TRUE(CanReplay(profile));

  const TopicProfile chosen = ResolveTopicProfile(topics, {}, "/robot2/zed2i/zed_node/");
  EXPECT_EQ(chosen.prefix, "/robot2/zed2i/zed_node/");
  EXPECT_EQ(chosen.other_prefixes, std::vector<std::string>{"/robot1/zed2i/zed_node/"});
  EXPECT_EQ(chosen.role(Role::kDepth).topic, "/robot2/zed2i/zed_node/depth/depth_registered");
  EXPECT_FALSE(chosen.role(Role::kOdom).present);
}

TEST(ResolveTopicProfile, ACameraNamespaceWithoutCameraTopicsIsAConfigError) {
  const std::vector<BagTopicType> topics = NamespacedZedTopics("robot1", 6);
  const auto error_of = [&](const std::string& camera_ns) -> std::string {
    try {
      (void)ResolveTopicProfile(topics, {}, camera_ns);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kConfig);
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of("/robot3/zed2i/zed_node"),
            "--camera-ns /robot3/zed2i/zed_node: the bag has no camera topics under /robot3/zed2i/zed_node/; did "
            "you mean --camera-ns /robot1/zed2i/zed_node?");
  EXPECT_EQ(error_of("robot1/zed2i/zed_node"),
            "--camera-ns robot1/zed2i/zed_node: expected an absolute namespace such as /robot1/zed2i/zed_node");
  EXPECT_EQ(error_of("/robot1/zed2i/zed_node"), "");
}

TEST(ResolveTopicProfile, ARemapToATopicOfAnotherTypeIsAConfigError) {
  try {
    (void)ResolveTopicProfile(ZedTopics("zed2i"), ParseTopicRemaps({"depth:=/tf"}));
    FAIL() << "expected a config error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_EQ(std::string(e.what()),
              "--topic depth:=/tf: /tf has type tf2_msgs/TFMessage, expected sensor_msgs/Image or "
              "sensor_msgs/CompressedImage");
  }
}

TEST(ResolveTopicProfile, AcceptsTheOlderTfMessageType) {
  const TopicProfile profile = ResolveTopicProfile({{"/tf", "tf/tfMessage"}}, {});
  EXPECT_TRUE(profile.role(Role::kTf).present);
}

}  // namespace
}  // namespace pccbf::replay
