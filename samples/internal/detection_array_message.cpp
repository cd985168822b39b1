#include "samples/internal/detection_array_message.hpp"

namespace pccbf::samples::internal {
namespace {

constexpr char kSeparator[] =
    "================================================================================\n";

// Little-endian ROS 1 wire encoding.
class Wire {
 public:
  template <typename T>
  Wire& Put(T value) {
    const auto* raw = reinterpret_cast<const std::uint8_t*>(&value);
    bytes.insert(bytes.end(), raw, raw + sizeof(T));
    return *this;
  }
  Wire& Str(const std::string& text) {
    Put(static_cast<std::uint32_t>(text.size()));
    bytes.insert(bytes.end(), text.begin(), text.end());
    return *this;
  }
  Wire& Header(std::uint32_t seq, TimeNs stamp_ns, const std::string& frame_id) {
    Put(seq);
    Put(static_cast<std::uint32_t>(stamp_ns / 1000000000));
    Put(static_cast<std::uint32_t>(stamp_ns % 1000000000));
    return Str(frame_id);
  }
  std::vector<std::uint8_t> bytes;
};

}  // namespace

const std::string& Detection2DArrayDefinition() {
  static const std::string definition =
      std::string(
          "# A list of 2D detections, for a multi-object 2D detector.\n"
          "\n"
          "Header header\n"
          "\n"
          "# A list of the detected proposals. A multi-proposal detector might generate\n"
          "#   this list with many candidate detections generated from a single input.\n"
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
  return definition;
}

Detection2DArrayMessage SerializeDetections(const Detections2D& detections,
                                           const std::string& frame_id, std::uint32_t seq) {
  Wire w;
  w.Header(seq, detections.stamp_ns, frame_id);
  w.Put(static_cast<std::uint32_t>(detections.boxes.size()));
  for (const Detection2D& box : detections.boxes) {
    w.Header(seq, detections.stamp_ns, frame_id);
    w.Put(std::uint32_t{1});  // One hypothesis.
    w.Put(static_cast<std::int64_t>(box.class_id)).Put(box.score);
    for (int i = 0; i < 6; ++i) w.Put(0.0);  // Position, orientation x y z.
    w.Put(1.0);                               // Orientation w.
    for (int i = 0; i < 36; ++i) w.Put(0.0);  // Covariance.
    w.Put(box.x_min_px + 0.5 * box.width_px).Put(box.y_min_px + 0.5 * box.height_px).Put(0.0);
    w.Put(box.width_px).Put(box.height_px);
    // An empty source_img.
    w.Header(0, 0, "").Put(std::uint32_t{0}).Put(std::uint32_t{0}).Str("");
    w.Put(std::uint8_t{0}).Put(std::uint32_t{0}).Put(std::uint32_t{0});
  }
  return Detection2DArrayMessage{std::move(w.bytes)};
}

}  // namespace pccbf::samples::internal
