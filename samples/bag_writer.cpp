#include "samples/bag_writer.hpp"

#include "replay/bag_output.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>


#include <algorithm>
#include <cstring>
#include <exception>
#include <map>

#include "common/error.hpp"
#include "replay/point_field.hpp"
#include "common/image_codec.hpp"
#include "samples/internal/detection_array_message.hpp"

namespace pccbf::samples {
namespace {

constexpr char kOdomFrame[] = "odom";
constexpr char kBaseFrame[] = "base_link";

ros::Time RosTime(TimeNs time_ns) {
  ros::Time time;
  time.fromNSec(static_cast<std::uint64_t>(time_ns));
  return time;
}

std_msgs::Header MakeHeader(TimeNs stamp_ns, const std::string& frame_id, std::uint32_t seq) {
  std_msgs::Header header;
  header.seq = seq;
  header.stamp = RosTime(stamp_ns);
  header.frame_id = frame_id;
  return header;
}

geometry_msgs::Pose PoseOf(const Eigen::Isometry3d& X) {
  geometry_msgs::Pose pose;
  pose.position.x = X.translation().x();
  pose.position.y = X.translation().y();
  pose.position.z = X.translation().z();
  const Eigen::Quaterniond q(X.linear());
  pose.orientation.x = q.x();
  pose.orientation.y = q.y();
  pose.orientation.z = q.z();
  pose.orientation.w = q.w();
  return pose;
}

Eigen::Isometry3d PlanarPose(double x_m, double y_m, double z_m, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  return X;
}

// A raw image of 4 bytes per pixel (32FC1 or bgra8), its data sized but not filled.
void SetImageLayout(const std_msgs::Header& header, int width_px, int height_px,
                    const char* encoding, sensor_msgs::Image* msg) {
  msg->header = header;
  msg->height = static_cast<std::uint32_t>(height_px);
  msg->width = static_cast<std::uint32_t>(width_px);
  msg->encoding = encoding;
  msg->is_bigendian = 0;
  msg->step = msg->width * 4;
  msg->data.resize(static_cast<std::size_t>(msg->step) * msg->height);
}

}  // namespace

struct BagWriter::Impl {
  explicit Impl(const std::string& path) : bag(path, "", true) {}
  replay::BagOutput bag;
  BagWriterOptions options;
  std::int64_t num_messages = 0;
  // Header seq numbers, per topic as each ROS publisher keeps its own.
  std::map<std::string, std::uint32_t> seq_by_topic;
  std::uint32_t NextSeq(const std::string& topic) { return seq_by_topic[topic]++; }
  // Reused per frame, so that the image buffers are not reallocated.
  sensor_msgs::Image image;
  sensor_msgs::CompressedImage compressed;

  std::function<void(replay::RawMessage)> tap;
  std::map<std::string, std::shared_ptr<const replay::ConnectionType>> types;  // By datatype.

  template <typename M>
  void Write(const char* topic, TimeNs receive_ns, const M& message) {
    bag.Write(topic, receive_ns, message);
    ++num_messages;
    if (tap) tap(Serialize(topic, receive_ns, message));
  }

  // The message as a bag reader returns it: rosbag stores these traits in the connection record.
  template <typename M>
  replay::RawMessage Serialize(const char* topic, TimeNs receive_ns, const M& message) {
    replay::RawMessage raw;
    raw.topic = topic;
    raw.receive_ns = receive_ns;
    const std::string datatype = ros::message_traits::datatype<M>();
    std::shared_ptr<const replay::ConnectionType>& type = types[datatype];
    if (!type) {
      type = std::make_shared<const replay::ConnectionType>(replay::ConnectionType{
          datatype, ros::message_traits::md5sum<M>(), ros::message_traits::definition<M>()});
    }
    raw.type = type;
    const std::uint32_t size = ros::serialization::serializationLength(message);
    ros::serialization::OStream stream(raw.bytes.Allocate(size), size);
    ros::serialization::serialize(stream, message);
    return raw;
  }
};

BagWriter::BagWriter(const std::string& path, const BagWriterOptions& options)
{
  PCCBF_THROW_UNLESS(options.jpeg_quality >= 1 && options.jpeg_quality <= 100, kConfig,
                     "jpeg_quality must be in 1..100, got " + std::to_string(options.jpeg_quality));
  impl_ = std::make_unique<Impl>(path);
  impl_->options = options;
}

BagWriter::~BagWriter() = default;
BagWriter::BagWriter(BagWriter&&) noexcept = default;
BagWriter& BagWriter::operator=(BagWriter&&) noexcept = default;

void BagWriter::WriteDepth(const DepthFrame& frame, TimeNs receive_ns) {
  const std_msgs::Header header = MakeHeader(frame.stamp_ns, frame.frame_id, impl_->NextSeq(BagTopics::kDepth));
  if (impl_->options.compressed) {
    replay::CompressedDepthImage payload = EncodeCompressedDepth(frame, impl_->options.depth_codec);
    sensor_msgs::CompressedImage& msg = impl_->compressed;
    msg.header = header;
    msg.format = payload.format;
    msg.data = std::move(payload.data);
    impl_->Write(BagTopics::kDepthCompressed, receive_ns, msg);
    return;
  }
  sensor_msgs::Image& msg = impl_->image;
  SetImageLayout(header, frame.width_px, frame.height_px, "32FC1", &msg);
  PCCBF_DEMAND(frame.depth_m.size() * sizeof(float) == msg.data.size());
  std::memcpy(msg.data.data(), frame.depth_m.data(), msg.data.size());
  impl_->Write(BagTopics::kDepth, receive_ns, msg);
}

void BagWriter::WriteColor(const ColorFrame& frame, TimeNs receive_ns) {
  const std_msgs::Header header = MakeHeader(frame.stamp_ns, frame.frame_id, impl_->NextSeq(BagTopics::kColor));
  if (impl_->options.compressed) {
    sensor_msgs::CompressedImage& msg = impl_->compressed;
    msg.header = header;
    msg.format = "bgr8; jpeg compressed bgr8";
    Image bgr;
    bgr.width_px = frame.width_px;
    bgr.height_px = frame.height_px;
    bgr.channels = 3;
    bgr.pixels = frame.bgr;
    msg.data = EncodeJpeg(bgr, impl_->options.jpeg_quality);
    impl_->Write(BagTopics::kColorCompressed, receive_ns, msg);
    return;
  }
  sensor_msgs::Image& msg = impl_->image;
  SetImageLayout(header, frame.width_px, frame.height_px, "bgra8", &msg);
  const std::size_t num_pixels = static_cast<std::size_t>(frame.width_px) * frame.height_px;
  PCCBF_DEMAND(frame.bgr.size() == 3 * num_pixels);
  for (std::size_t i = 0; i < num_pixels; ++i) {
    std::memcpy(&msg.data[4 * i], &frame.bgr[3 * i], 3);
    msg.data[4 * i + 3] = 255;
  }
  impl_->Write(BagTopics::kColor, receive_ns, msg);
}

void BagWriter::WriteCameraInfo(bool depth, const CameraIntrinsics& k, const std::string& frame_id,
                                TimeNs stamp_ns, TimeNs receive_ns) {
  sensor_msgs::CameraInfo msg;
  msg.header = MakeHeader(stamp_ns, frame_id, impl_->NextSeq(depth ? BagTopics::kDepthInfo : BagTopics::kColorInfo));
  msg.height = static_cast<std::uint32_t>(k.height_px);
  msg.width = static_cast<std::uint32_t>(k.width_px);
  msg.distortion_model = "plumb_bob";
  msg.D.assign(5, 0.0);
  msg.K = {k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0};
  msg.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  msg.P = {k.fx_px, 0.0, k.cx_px, 0.0, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0};
  impl_->Write(depth ? BagTopics::kDepthInfo : BagTopics::kColorInfo, receive_ns, msg);
}

void BagWriter::WriteOdometry(const OdometrySample& odometry, TimeNs receive_ns) {
  nav_msgs::Odometry msg;
  msg.header = MakeHeader(odometry.stamp_ns, kOdomFrame, impl_->NextSeq(BagTopics::kOdom));
  msg.child_frame_id = kBaseFrame;
  msg.pose.pose = PoseOf(odometry.X_WB);
  msg.twist.twist.linear.x = odometry.v_B_mps.x();
  msg.twist.twist.linear.y = odometry.v_B_mps.y();
  msg.twist.twist.linear.z = odometry.v_B_mps.z();
  msg.twist.twist.angular.x = odometry.w_B_radps.x();
  msg.twist.twist.angular.y = odometry.w_B_radps.y();
  msg.twist.twist.angular.z = odometry.w_B_radps.z();
  impl_->Write(BagTopics::kOdom, receive_ns, msg);
  geometry_msgs::PoseStamped pose;
  pose.header = msg.header;
  pose.pose = msg.pose.pose;
  impl_->Write(BagTopics::kPose, receive_ns, pose);
}

void BagWriter::WriteTransforms(bool is_static, const std::vector<NamedTransform>& transforms,
                                TimeNs stamp_ns, TimeNs receive_ns) {
  tf2_msgs::TFMessage msg;
  for (const NamedTransform& transform : transforms) {
    geometry_msgs::TransformStamped stamped;
    stamped.header = MakeHeader(stamp_ns, transform.parent_frame, 0);
    stamped.child_frame_id = transform.child_frame;
    const geometry_msgs::Pose pose = PoseOf(transform.X_PC);
    stamped.transform.translation.x = pose.position.x;
    stamped.transform.translation.y = pose.position.y;
    stamped.transform.translation.z = pose.position.z;
    stamped.transform.rotation = pose.orientation;
    msg.transforms.push_back(stamped);
  }
  impl_->Write(is_static ? BagTopics::kTfStatic : BagTopics::kTf, receive_ns, msg);
}

void BagWriter::WriteCmdVel(const VelocityCommand& command, TimeNs receive_ns) {
  geometry_msgs::Twist msg;
  msg.linear.x = command.linear_mps;
  msg.angular.z = command.angular_radps;
  impl_->Write(BagTopics::kCmdVel, receive_ns, msg);
}

void BagWriter::WritePath(const PlannedPath& path, TimeNs receive_ns) {
  nav_msgs::Path msg;
  msg.header = MakeHeader(path.stamp_ns, kOdomFrame, impl_->NextSeq(BagTopics::kPath));
  for (const Pose2D& pose : path.poses) {
    geometry_msgs::PoseStamped stamped;
    stamped.header = msg.header;
    stamped.pose = PoseOf(PlanarPose(pose.x_m, pose.y_m, 0.0, pose.yaw_rad));
    msg.poses.push_back(stamped);
  }
  impl_->Write(BagTopics::kPath, receive_ns, msg);
}

void BagWriter::WriteRiskPoints(const std::vector<pipeline::RiskPoint>& points, TimeNs stamp_ns,
                                TimeNs receive_ns) {
  sensor_msgs::PointCloud2 msg;
  msg.header = MakeHeader(stamp_ns, kOdomFrame, impl_->NextSeq(BagTopics::kRiskPoints));
  using replay::PointFieldOf;
  using sensor_msgs::PointField;
  msg.fields = {PointFieldOf("x", 0, PointField::FLOAT32),  PointFieldOf("y", 4, PointField::FLOAT32),
                PointFieldOf("z", 8, PointField::FLOAT32),  PointFieldOf("step", 12, PointField::INT32),
                PointFieldOf("kind", 16, PointField::UINT8), PointFieldOf("source", 17, PointField::UINT8)};
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(points.size());
  msg.is_bigendian = false;
  msg.point_step = 18;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.resize(msg.row_step);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint8_t* out = &msg.data[i * msg.point_step];
    const float xyz[3] = {static_cast<float>(points[i].position_m.x()), static_cast<float>(points[i].position_m.y()),
                          0.0f};
    const std::int32_t step = points[i].step;
    std::memcpy(out, xyz, sizeof(xyz));
    std::memcpy(out + 12, &step, sizeof(step));
    out[16] = points[i].kind == pipeline::RiskKind::kStatic ? 0 : 1;
    out[17] = static_cast<std::uint8_t>(points[i].source);
  }
  impl_->Write(BagTopics::kRiskPoints, receive_ns, msg);
}

void BagWriter::WriteDetections(const Detections2D& detections, const std::string& frame_id,
                                TimeNs receive_ns) {
  impl_->Write(BagTopics::kDetections, receive_ns,
               internal::SerializeDetections(detections, frame_id, impl_->NextSeq(BagTopics::kDetections)));
}

void BagWriter::WritePedestrianTruth(const PedestrianTruth& truth, TimeNs receive_ns) {
  nav_msgs::Odometry msg;
  msg.header = MakeHeader(truth.stamp_ns, kOdomFrame, impl_->NextSeq(BagTopics::kSimPedestrians));
  msg.child_frame_id = truth.name;
  msg.pose.pose = PoseOf(PlanarPose(truth.position_m.x(), truth.position_m.y(),
                                    truth.position_m.z(), truth.yaw_rad));
  msg.twist.twist.linear.x = truth.speed_mps;
  impl_->Write(BagTopics::kSimPedestrians, receive_ns, msg);
}

void BagWriter::WriteObjects(const std::vector<GroundTruthSolid>& solids, TimeNs stamp_ns,
                             TimeNs receive_ns) {
  visualization_msgs::MarkerArray msg;
  const std_msgs::Header header = MakeHeader(stamp_ns, kOdomFrame, impl_->NextSeq(BagTopics::kSimObjects));
  for (const GroundTruthSolid& solid : solids) {
    visualization_msgs::Marker marker;
    marker.header = header;
    marker.ns = solid.type;
    marker.id = solid.id;
    marker.type = solid.is_cylinder ? visualization_msgs::Marker::CYLINDER
                                    : visualization_msgs::Marker::CUBE;
    marker.action = visualization_msgs::Marker::ADD;
    marker.pose = PoseOf(solid.X_WS);
    marker.scale.x = solid.size_m.x();
    marker.scale.y = solid.size_m.y();
    marker.scale.z = solid.size_m.z();
    marker.color.r = solid.rgb[0] / 255.0f;
    marker.color.g = solid.rgb[1] / 255.0f;
    marker.color.b = solid.rgb[2] / 255.0f;
    marker.color.a = 1.0f;
    marker.text = solid.name;
    msg.markers.push_back(marker);
  }
  impl_->Write(BagTopics::kSimObjects, receive_ns, msg);
}

void BagWriter::WriteCollision(const Eigen::Vector3d& position_m, const std::string& what,
                               TimeNs stamp_ns, TimeNs receive_ns) {
  visualization_msgs::Marker marker;
  marker.header = MakeHeader(stamp_ns, kOdomFrame, impl_->NextSeq(BagTopics::kSimCollisions));
  marker.ns = "collision";
  marker.id = static_cast<int>(impl_->num_messages % 1000000);
  marker.type = visualization_msgs::Marker::SPHERE;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose = PoseOf(PlanarPose(position_m.x(), position_m.y(), position_m.z(), 0.0));
  marker.scale.x = marker.scale.y = marker.scale.z = 0.3;
  marker.color.r = 1.0f;
  marker.color.a = 1.0f;
  marker.text = what;
  visualization_msgs::MarkerArray msg;
  msg.markers.push_back(marker);
  impl_->Write(BagTopics::kSimCollisions, receive_ns, msg);
}

std::vector<replay::BagTopicType> BagWriter::TopicsWritten(const BagWriterOptions& options) {
  using ros::message_traits::datatype;
  const char* image = datatype<sensor_msgs::Image>();
  const char* compressed = datatype<sensor_msgs::CompressedImage>();
  std::vector<replay::BagTopicType> topics = {
      {options.compressed ? BagTopics::kDepthCompressed : BagTopics::kDepth, options.compressed ? compressed : image},
      {options.compressed ? BagTopics::kColorCompressed : BagTopics::kColor, options.compressed ? compressed : image},
      {BagTopics::kDepthInfo, datatype<sensor_msgs::CameraInfo>()},
      {BagTopics::kColorInfo, datatype<sensor_msgs::CameraInfo>()},
      {BagTopics::kOdom, datatype<nav_msgs::Odometry>()},
      {BagTopics::kPose, datatype<geometry_msgs::PoseStamped>()},
      {BagTopics::kTf, datatype<tf2_msgs::TFMessage>()},
      {BagTopics::kTfStatic, datatype<tf2_msgs::TFMessage>()},
      {BagTopics::kCmdVel, datatype<geometry_msgs::Twist>()},
      {BagTopics::kPath, datatype<nav_msgs::Path>()},
      {BagTopics::kRiskPoints, datatype<sensor_msgs::PointCloud2>()},
      {BagTopics::kDetections, internal::kDetection2DArrayType},
      {BagTopics::kSimPedestrians, datatype<nav_msgs::Odometry>()},
      {BagTopics::kSimObjects, datatype<visualization_msgs::MarkerArray>()},
      {BagTopics::kSimCollisions, datatype<visualization_msgs::MarkerArray>()},
  };
  std::sort(topics.begin(), topics.end(),
            [](const replay::BagTopicType& a, const replay::BagTopicType& b) { return a.name < b.name; });
  return topics;
}

void BagWriter::SetTap(std::function<void(replay::RawMessage message)> tap) { impl_->tap = std::move(tap); }

std::int64_t BagWriter::num_messages() const { return impl_->num_messages; }

void BagWriter::Close() { impl_->bag.Close(); }

}  // namespace pccbf::samples
