#include "replay/decode_detections.hpp"

#include <gtest/gtest.h>

#include <geometry_msgs/Pose2D.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/Marker.h>

#include "replay/internal/ros_message_schema.hpp"
#include "tests/replay/decode_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using testing::HandMadeMessage;
using testing::TempDir;
using testing::WireWriter;

constexpr char kTopic[] = "/yolo_detector/detected_bounding_boxes";
constexpr TimeNs kReceiveNs = 20500000000;
constexpr char kSeparator[] =
    "================================================================================\n";

// vision_msgs 1.x (ROS 1 Noetic), as `gendeps --cat` stores it in a bag: the root type, then
// each nested type once, with comments and constants kept.
std::string NoeticDefinition() {
  return std::string(
             "# A list of 2D detections, for a multi-object 2D detector.\n"
             "Header header\n"
             "\n"
             "# A list of the detected proposals.\n"
             "Detection2D[] detections\n") +
         kSeparator +
         "MSG: std_msgs/Header\n"
         "uint32 seq\n"
         "time stamp\n"
         "string frame_id\n" +
         kSeparator +
         "MSG: vision_msgs/Detection2D\n"
         "Header header\n"
         "ObjectHypothesisWithPose[] results\n"
         "BoundingBox2D bbox\n"
         "sensor_msgs/Image source_img\n" +
         kSeparator +
         "MSG: vision_msgs/ObjectHypothesisWithPose\n"
         "int64 id\n"
         "float64 score\n"
         "geometry_msgs/PoseWithCovariance pose\n" +
         kSeparator +
         "MSG: geometry_msgs/PoseWithCovariance\n"
         "geometry_msgs/Pose pose\n"
         "float64[36] covariance\n" +
         kSeparator +
         "MSG: geometry_msgs/Pose\n"
         "Point position\n"
         "Quaternion orientation\n" +
         kSeparator +
         "MSG: geometry_msgs/Point\n"
         "float64 x\nfloat64 y\nfloat64 z\n" +
         kSeparator +
         "MSG: geometry_msgs/Quaternion\n"
         "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n" +
         kSeparator +
         "MSG: vision_msgs/BoundingBox2D\n"
         "# The 2D position (in pixels) and orientation of the bounding box center.\n"
         "geometry_msgs/Pose2D center\n"
         "float64 size_x\n"
         "float64 size_y\n" +
         kSeparator +
         "MSG: geometry_msgs/Pose2D\n"
         "float64 x\nfloat64 y\nfloat64 theta\n" +
         kSeparator +
         "MSG: sensor_msgs/Image\n"
         "Header header\n"
         "uint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 step\n"
         "uint8[] data\n";
}

// A newer layout: hypothesis with a string class id, a centre with a nested position.
std::string NewerDefinition() {
  return std::string("std_msgs/Header header\nDetection2D[] detections\n") + kSeparator +
         "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n" + kSeparator +
         "MSG: vision_msgs/Detection2D\nstd_msgs/Header header\n"
         "ObjectHypothesisWithPose[] results\nBoundingBox2D bbox\nstring id\n" +
         kSeparator +
         "MSG: vision_msgs/ObjectHypothesisWithPose\nObjectHypothesis hypothesis\n"
         "geometry_msgs/PoseWithCovariance pose\n" +
         kSeparator + "MSG: vision_msgs/ObjectHypothesis\nstring class_id\nfloat64 score\n" +
         kSeparator +
         "MSG: geometry_msgs/PoseWithCovariance\ngeometry_msgs/Pose pose\nfloat64[36] covariance\n" +
         kSeparator + "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n" +
         kSeparator + "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + kSeparator +
         "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n" +
         kSeparator +
         "MSG: vision_msgs/BoundingBox2D\nvision_msgs/Pose2D center\nfloat64 size_x\n"
         "float64 size_y\n" +
         kSeparator + "MSG: vision_msgs/Pose2D\nvision_msgs/Point2D position\nfloat64 theta\n" +
         kSeparator + "MSG: vision_msgs/Point2D\nfloat64 x\nfloat64 y\n";
}

struct Box {
  double center_x, center_y, size_x, size_y;
  bool has_result;
  std::int64_t id;
  std::string class_id;
  double score;
};

void PutPoseWithCovariance(WireWriter* w) {
  for (int i = 0; i < 3; ++i) w->F64(0.0);          // position
  w->F64(0.0).F64(0.0).F64(0.0).F64(1.0);            // orientation
  for (int i = 0; i < 36; ++i) w->F64(0.01 * i);     // covariance
}

std::vector<std::uint8_t> NoeticBytes(const std::vector<Box>& boxes) {
  WireWriter w;
  w.Header(7, 20, 400000000, "zed2i_left_camera_optical_frame");
  w.U32(static_cast<std::uint32_t>(boxes.size()));
  for (const Box& box : boxes) {
    w.Header(0, 20, 400000000, "");
    w.U32(box.has_result ? 1 : 0);
    if (box.has_result) {
      w.I64(box.id).F64(box.score);
      PutPoseWithCovariance(&w);
    }
    w.F64(box.center_x).F64(box.center_y).F64(0.0).F64(box.size_x).F64(box.size_y);
    // An empty source_img.
    w.Header(0, 0, 0, "").U32(0).U32(0).Str("").U8(0).U32(0).U32(0);
  }
  return w.bytes();
}

std::vector<std::uint8_t> NewerBytes(const std::vector<Box>& boxes) {
  WireWriter w;
  w.Header(1, 20, 400000001, "cam");
  w.U32(static_cast<std::uint32_t>(boxes.size()));
  for (const Box& box : boxes) {
    w.Header(0, 0, 0, "");
    w.U32(box.has_result ? 1 : 0);
    if (box.has_result) {
      w.Str(box.class_id).F64(box.score);
      PutPoseWithCovariance(&w);
    }
    w.F64(box.center_x).F64(box.center_y).F64(0.3).F64(box.size_x).F64(box.size_y);
    w.Str("track-1");
  }
  return w.bytes();
}

std::string Md5OfDefinition(const std::string& definition) {
  internal::MessageSchema schema;
  const Status status =
      internal::ParseMessageSchema("vision_msgs/Detection2DArray", definition, &schema);
  EXPECT_TRUE(status.ok()) << status.message();
  return internal::ComputeMd5(schema);
}

HandMadeMessage Detections(const std::string& definition, const std::vector<std::uint8_t>& bytes) {
  return HandMadeMessage{"vision_msgs/Detection2DArray", Md5OfDefinition(definition), definition,
                         bytes};
}

std::vector<RawMessage> WriteAndRead(const std::filesystem::path& path,
                                     const std::vector<HandMadeMessage>& messages) {
  testing::TestBag bag(path);
  for (std::size_t i = 0; i < messages.size(); ++i) {
    bag.Write(kTopic + std::string(i == 0 ? "" : "_" + std::to_string(i)), kReceiveNs, messages[i]);
  }
  return bag.ReadAll();
}

template <typename M>
void ExpectMd5OfCompiledType() {
  internal::MessageSchema schema;
  const Status status = internal::ParseMessageSchema(
      ros::message_traits::DataType<M>::value(), ros::message_traits::Definition<M>::value(),
      &schema);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(internal::ComputeMd5(schema), ros::message_traits::MD5Sum<M>::value())
      << ros::message_traits::DataType<M>::value();
}

TEST(RosMessageSchema, Md5MatchesTheCompiledTypes) {
  // Nested types, fixed and variable arrays, Header, time and constants (Marker).
  ExpectMd5OfCompiledType<sensor_msgs::Image>();
  ExpectMd5OfCompiledType<sensor_msgs::CameraInfo>();
  ExpectMd5OfCompiledType<nav_msgs::Odometry>();
  ExpectMd5OfCompiledType<nav_msgs::Path>();
  ExpectMd5OfCompiledType<tf2_msgs::TFMessage>();
  ExpectMd5OfCompiledType<geometry_msgs::Pose2D>();
  ExpectMd5OfCompiledType<visualization_msgs::Marker>();
}

TEST(RosMessageSchema, WalkerReadsWhatRoscppWrote) {
  nav_msgs::Odometry odom;
  odom.header.stamp.fromNSec(5000000123);
  odom.child_frame_id = "base_link";
  odom.pose.pose.position.y = -2.5;
  odom.pose.covariance[35] = 0.125;
  const std::vector<std::uint8_t> bytes = testing::Serialize(odom);
  internal::MessageSchema schema;
  ASSERT_TRUE(internal::ParseMessageSchema("nav_msgs/Odometry",
                                           ros::message_traits::Definition<nav_msgs::Odometry>::value(),
                                           &schema)
                  .ok());
  internal::WireValue value;
  const Status status = internal::ReadWireMessage(schema, bytes.data(), bytes.size(), &value);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(value.Path("header.stamp")->integer, 5000000123);
  EXPECT_EQ(value.Path("child_frame_id")->text, "base_link");
  EXPECT_EQ(value.Path("pose.pose.position.y")->number, -2.5);
  EXPECT_EQ(value.Path("pose.covariance")->elements.at(35).number, 0.125);
  EXPECT_EQ(value.Path("pose.pose.nothing"), nullptr);
}

TEST(DecodeDetections, NoeticLayoutCentreOrTopLeft) {
  const std::vector<Box> boxes = {{120.5, 80.25, 40.0, 90.0, true, 0, "", 0.875},
                                  {300.0, 200.0, 12.0, 30.0, false, 0, "", 0.0}};
  TempDir dir;
  const std::vector<RawMessage> raw =
      WriteAndRead(dir / "d.bag", {Detections(NoeticDefinition(), NoeticBytes(boxes))});
  DetectionDecoder standard;
  const auto result = standard.Decode(raw.at(0));
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result.value().stamp_ns, 20400000000);
  ASSERT_EQ(result.value().boxes.size(), 2u);
  const Detection2D& first = result.value().boxes[0];
  EXPECT_EQ(first.x_min_px, 120.5 - 20.0);  // centre - size / 2
  EXPECT_EQ(first.y_min_px, 80.25 - 45.0);
  EXPECT_EQ(first.width_px, 40.0);
  EXPECT_EQ(first.height_px, 90.0);
  EXPECT_EQ(first.score, 0.875);
  EXPECT_EQ(first.class_id, 0);
  const Detection2D& second = result.value().boxes[1];
  EXPECT_EQ(second.x_min_px, 294.0);
  EXPECT_EQ(second.score, 1.0);  // No results recorded, as upstream publishes.

  DetectionDecoder upstream(DetectionDecodeOptions{true});
  const auto quirk = upstream.Decode(raw.at(0));
  ASSERT_TRUE(quirk.ok()) << quirk.message();
  EXPECT_EQ(quirk.value().boxes[0].x_min_px, 120.5);  // center holds the top-left corner
  EXPECT_EQ(quirk.value().boxes[0].y_min_px, 80.25);
  EXPECT_EQ(quirk.value().boxes[1].x_min_px, 300.0);
  // The cached schema serves a second message of the same connection.
  const auto again = upstream.Decode(raw.at(0));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.value().boxes.size(), 2u);
}

TEST(DecodeDetections, NewerLayoutWithStringClassIds) {
  const std::vector<Box> boxes = {{50.0, 60.0, 10.0, 20.0, true, 0, "person", 0.5},
                                  {70.0, 80.0, 4.0, 6.0, true, 0, "56", 0.25},
                                  {90.0, 100.0, 2.0, 2.0, true, 0, "chair", 0.125}};
  TempDir dir;
  const std::vector<RawMessage> raw =
      WriteAndRead(dir / "d.bag", {Detections(NewerDefinition(), NewerBytes(boxes))});
  DetectionDecoder decoder;
  const auto result = decoder.Decode(raw.at(0));
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result.value().stamp_ns, 20400000001);
  ASSERT_EQ(result.value().boxes.size(), 3u);
  EXPECT_EQ(result.value().boxes[0].x_min_px, 45.0);
  EXPECT_EQ(result.value().boxes[0].y_min_px, 50.0);
  EXPECT_EQ(result.value().boxes[0].class_id, 0);
  EXPECT_EQ(result.value().boxes[0].score, 0.5);
  EXPECT_EQ(result.value().boxes[1].class_id, 56);
  EXPECT_EQ(result.value().boxes[2].class_id, -1);
  EXPECT_EQ(result.value().boxes[2].score, 0.125);
}

TEST(DecodeDetections, BadMessagesAreRejected) {
  const std::string prefix = std::string(kTopic);
  const std::vector<Box> one = {{1.0, 2.0, 3.0, 4.0, false, 0, "", 0.0}};
  HandMadeMessage wrong_md5 = Detections(NoeticDefinition(), NoeticBytes(one));
  const std::string right_md5 = wrong_md5.md5sum;
  wrong_md5.md5sum = "ffffffffffffffffffffffffffffffff";
  std::vector<std::uint8_t> cut = NoeticBytes(one);
  cut.resize(cut.size() - 3);
  const std::vector<Box> negative = {{1.0, 2.0, -3.0, 4.0, false, 0, "", 0.0}};
  HandMadeMessage no_bbox = Detections("Header header\nint32[] detections\n", {});
  WireWriter no_bbox_bytes;
  no_bbox_bytes.Header(0, 1, 0, "").U32(1).U32(5);
  no_bbox = Detections(no_bbox.definition, no_bbox_bytes.bytes());
  HandMadeMessage bad_definition = Detections(NoeticDefinition(), NoeticBytes(one));
  bad_definition.definition = "Header header\nDetection2D[] detections\n";
  HandMadeMessage other_type = Detections(NoeticDefinition(), NoeticBytes(one));
  other_type.datatype = "vision_msgs/Detection3DArray";

  TempDir dir;
  const std::vector<RawMessage> raw = WriteAndRead(
      dir / "bad.bag", {wrong_md5, Detections(NoeticDefinition(), cut),
                        Detections(NoeticDefinition(), NoeticBytes(negative)), no_bbox,
                        bad_definition, other_type});
  // All six share one receive time, so find each by its topic.
  const auto by_suffix = [&](const std::string& suffix) -> const RawMessage& {
    for (const RawMessage& message : raw) {
      if (message.topic == prefix + suffix) return message;
    }
    ADD_FAILURE() << "no message on " << prefix + suffix;
    return raw.front();
  };
  DetectionDecoder decoder;
  const std::string at = " at 20.500000000 s: ";
  auto result = decoder.Decode(by_suffix(""));
  EXPECT_EQ(result.failure(), DecodeFailure::kWrongType);
  EXPECT_EQ(result.message(), prefix + at +
                                  "MD5 ffffffffffffffffffffffffffffffff does not match the stored "
                                  "definition of vision_msgs/Detection2DArray (" +
                                  right_md5 + ")");
  result = decoder.Decode(by_suffix("_1"));
  EXPECT_EQ(result.failure(), DecodeFailure::kMalformed);
  // One Detection2D takes at least 97 bytes (header 16, results 4, bbox 40, source_img 37).
  EXPECT_EQ(result.message(), prefix + "_1" + at +
                                  "array detections claims 1 elements but only 94 bytes remain");
  result = decoder.Decode(by_suffix("_2"));
  EXPECT_EQ(result.failure(), DecodeFailure::kInvalid);
  EXPECT_EQ(result.message(),
            prefix + "_2" + at + "detection 0 has a negative size -3.000000 x 4.000000 px");
  result = decoder.Decode(by_suffix("_3"));
  EXPECT_EQ(result.message(), prefix + "_3" + at + "detection 0 has no field bbox");
  result = decoder.Decode(by_suffix("_4"));
  EXPECT_EQ(result.failure(), DecodeFailure::kInvalid);
  EXPECT_EQ(result.message(),
            prefix + "_4" + at +
                "the stored definition does not parse: vision_msgs/Detection2DArray.detections "
                "has type vision_msgs/Detection2D, which the definition does not define");
  result = decoder.Decode(by_suffix("_5"));
  EXPECT_EQ(result.failure(), DecodeFailure::kWrongType);
  EXPECT_EQ(result.message(), prefix + "_5" + at +
                                  "type vision_msgs/Detection3DArray, expected "
                                  "vision_msgs/Detection2DArray");
}

}  // namespace
}  // namespace pccbf::replay
