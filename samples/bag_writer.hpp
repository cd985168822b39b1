#pragma once

/// @file
/// Writes a synthetic field run as a real ZED2i robot records it: a ROS 1 bag (v2.0, LZ4
/// chunks) written with the rosbag C++ API, with the ZED2i ROS 1 wrapper's topic names and
/// encodings (DESIGN.md §4, replay/topic_profile.hpp), the robot's and planner's topics, and
/// ground truth under /sim/.
///
/// Topics (P = `/zed2i/zed_node/`):
/// | topic | type | content |
/// |---|---|---|
/// | P`depth/depth_registered` | sensor_msgs/Image | 32FC1 metres, NaN = no return (raw mode) |
/// | P`depth/depth_registered/compressedDepth` | sensor_msgs/CompressedImage | replay::EncodeCompressedDepth (compressed mode) |
/// | P`rgb/image_rect_color` | sensor_msgs/Image | bgra8, alpha 255 (raw mode) |
/// | P`rgb/image_rect_color/compressed` | sensor_msgs/CompressedImage | "bgr8; jpeg compressed bgr8" (compressed mode) |
/// | P`depth/camera_info`, P`rgb/camera_info` | sensor_msgs/CameraInfo | K, P, R = I, plumb_bob, D zeros, per frame |
/// | P`odom` | nav_msgs/Odometry | frame `odom`, child `base_link`, twist in base_link |
/// | P`pose` | geometry_msgs/PoseStamped | the same pose, frame `odom` |
/// | `/tf` | tf2_msgs/TFMessage | odom → base_link |
/// | `/tf_static` | tf2_msgs/TFMessage | base_link → zed2i_camera_center → zed2i_left_camera_frame → zed2i_left_camera_optical_frame |
/// | `/cmd_vel` | geometry_msgs/Twist | the driver's commands |
/// | `/path_predict` | nav_msgs/Path | the driver's predicted path (frame `odom`) |
/// | `/risk_points` | sensor_msgs/PointCloud2 | the planner's risk points (closed loop; frame `odom`): x, y, z float32 (z = 0), step int32 (-1 for historical points), kind uint8 (0 static, 1 dynamic), source uint8 (pipeline::RiskSource) |
/// | `/yolo_detector/detected_bounding_boxes` | vision_msgs/Detection2DArray (Noetic) | person boxes, bbox.center = box centre |
/// | `/sim/pedestrians` | nav_msgs/Odometry | ground truth: one per pedestrian per colour frame; frame `odom`, child_frame_id = the pedestrian's name, pose = body centre (z = half its height) and heading, twist in the pedestrian's frame (linear.x = walking speed) |
/// | `/sim/objects` | visualization_msgs/MarkerArray | ground truth: every obstacle part and pedestrian body as CUBE or CYLINDER markers, frame `odom`, ns = the type ("box", "table", "pedestrian", ...), text = "<type> <index>" or the pedestrian's name, scale = size in metres |
/// | `/sim/collisions` | visualization_msgs/MarkerArray | one message per collision start: a SPHERE at the robot's position, ns "collision", text = what was hit ("cylinder 1", "pedestrian actor2") |
///
/// Every method takes the message's header stamp (bag time, ns) inside its argument and the
/// receive time (the bag's record time) separately. A tap, if set, receives every message as
/// the bag stores it (the closed loop feeds them to its replay session). Not thread-safe;
/// move-only.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "pipeline/planning/planning_types.hpp"
#include "replay/compressed_depth.hpp"
#include "replay/raw_message.hpp"
#include "replay/topic_profile.hpp"

namespace pccbf::samples {

/// The topic names the writer uses.
struct BagTopics {
  static constexpr const char* kPrefix = "/zed2i/zed_node/";
  static constexpr const char* kDepth = "/zed2i/zed_node/depth/depth_registered";
  static constexpr const char* kDepthCompressed =
      "/zed2i/zed_node/depth/depth_registered/compressedDepth";
  static constexpr const char* kColor = "/zed2i/zed_node/rgb/image_rect_color";
  static constexpr const char* kColorCompressed = "/zed2i/zed_node/rgb/image_rect_color/compressed";
  static constexpr const char* kDepthInfo = "/zed2i/zed_node/depth/camera_info";
  static constexpr const char* kColorInfo = "/zed2i/zed_node/rgb/camera_info";
  static constexpr const char* kOdom = "/zed2i/zed_node/odom";
  static constexpr const char* kPose = "/zed2i/zed_node/pose";
  static constexpr const char* kTf = "/tf";
  static constexpr const char* kTfStatic = "/tf_static";
  static constexpr const char* kCmdVel = "/cmd_vel";
  static constexpr const char* kPath = "/path_predict";
  static constexpr const char* kRiskPoints = "/risk_points";
  static constexpr const char* kDetections = "/yolo_detector/detected_bounding_boxes";
  static constexpr const char* kSimPedestrians = "/sim/pedestrians";
  static constexpr const char* kSimObjects = "/sim/objects";
  static constexpr const char* kSimCollisions = "/sim/collisions";
};

/// The compressedDepth settings the writer uses by default: the codec's, with PNG level 1.
inline replay::CompressedDepthOptions FastDepthCodec() {
  replay::CompressedDepthOptions options;
  options.png_level = 1;
  return options;
}

/// How images are written.
struct BagWriterOptions {
  /// False: raw 32FC1 depth and bgra8 colour. True: compressedDepth depth and jpeg colour.
  bool compressed = false;
  int jpeg_quality = 90;                      ///< JPEG quality in compressed mode, 1..100.
  /// The compressedDepth encoder's settings. PNG level 1, not the codec's 9: on `comparison`
  /// the whole run was about 4x faster, for a bag 1.3 % larger; the decoder does not care.
  replay::CompressedDepthOptions depth_codec = FastDepthCodec();
};

/// A transform between two named frames.
struct NamedTransform {
  std::string parent_frame;
  std::string child_frame;
  Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();  ///< Child in parent.
};

/// A ground-truth solid for /sim/objects.
struct GroundTruthSolid {
  bool is_cylinder = false;
  std::string type;        ///< Marker ns, e.g. "box", "table", "pedestrian".
  std::string name;        ///< Marker text.
  int id = 0;              ///< Marker id, unique within `type`.
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  ///< Centre of the solid in W.
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();        ///< Edge lengths (cylinder: 2r, 2r, h).
  std::uint8_t rgb[3] = {128, 128, 128};
};

/// Ground truth of one pedestrian for /sim/pedestrians.
struct PedestrianTruth {
  std::string name;
  TimeNs stamp_ns = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< Body centre in W.
  double yaw_rad = 0.0;
  double speed_mps = 0.0;                                ///< Along its heading.
};

/// Writes one bag. The file is created by the constructor and complete after Close() (or
/// destruction, which closes it but cannot report a failure: call Close() to know).
class BagWriter {
 public:
  /// @throws pccbf::Error (kOutput) naming the path if it cannot be created; (kConfig) for
  ///   bad options. Every write and Close() throw kOutput naming the path when the disk is full.
  BagWriter(const std::string& path, const BagWriterOptions& options);
  ~BagWriter();
  BagWriter(BagWriter&&) noexcept;
  BagWriter& operator=(BagWriter&&) noexcept;

  /// Depth (raw or compressedDepth by the options); the frame's stamp and frame_id go into
  /// the header.
  void WriteDepth(const DepthFrame& frame, TimeNs receive_ns);
  /// Colour (bgra8 or jpeg by the options).
  void WriteColor(const ColorFrame& frame, TimeNs receive_ns);
  /// camera_info of the depth (`depth` true) or colour stream.
  void WriteCameraInfo(bool depth, const CameraIntrinsics& intrinsics, const std::string& frame_id,
                       TimeNs stamp_ns, TimeNs receive_ns);
  /// Odometry on P`odom` (frame odom, child base_link) and the same pose on P`pose`.
  void WriteOdometry(const OdometrySample& odometry, TimeNs receive_ns);
  /// A TFMessage on /tf or (is_static) /tf_static, all transforms stamped stamp_ns.
  void WriteTransforms(bool is_static, const std::vector<NamedTransform>& transforms,
                       TimeNs stamp_ns, TimeNs receive_ns);
  /// A Twist on /cmd_vel (the command's stamp is not written: a Twist has no header).
  void WriteCmdVel(const VelocityCommand& command, TimeNs receive_ns);
  /// A Path on /path_predict in frame odom.
  void WritePath(const PlannedPath& path, TimeNs receive_ns);
  /// A PointCloud2 on /risk_points in frame odom, one point per risk point.
  void WriteRiskPoints(const std::vector<pipeline::RiskPoint>& points, TimeNs stamp_ns, TimeNs receive_ns);
  /// A Detection2DArray on /yolo_detector/detected_bounding_boxes.
  void WriteDetections(const Detections2D& detections, const std::string& frame_id,
                       TimeNs receive_ns);
  /// One Odometry on /sim/pedestrians.
  void WritePedestrianTruth(const PedestrianTruth& truth, TimeNs receive_ns);
  /// A MarkerArray on /sim/objects.
  void WriteObjects(const std::vector<GroundTruthSolid>& solids, TimeNs stamp_ns,
                    TimeNs receive_ns);
  /// A MarkerArray with one sphere on /sim/collisions.
  void WriteCollision(const Eigen::Vector3d& position_m, const std::string& what, TimeNs stamp_ns,
                      TimeNs receive_ns);

  /// Every topic a field run writes with `options` (risk points and collisions included), with
  /// its type, sorted by name: what a bag reader will list once the run is written.
  static std::vector<replay::BagTopicType> TopicsWritten(const BagWriterOptions& options);

  /// Hands every message written from now on to `tap` too: the topic, the receive time, the
  /// type (datatype, MD5, definition) and the serialized bytes, exactly as the bag stores them.
  void SetTap(std::function<void(replay::RawMessage message)> tap);

  /// Number of messages written so far.
  std::int64_t num_messages() const;

  /// Writes the index and closes the file. Idempotent.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::samples
