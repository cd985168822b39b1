#pragma once

// vision_msgs/Detection2DArray of ROS 1 Noetic (vision_msgs 1.x), which Debian does not
// package: its definition text as a bag stores it, its MD5 as genmsg computes it, and a
// serializer for rosbag::Bag::write. The MD5 was computed with Debian's python3-genmsg
// (genmsg.compute_md5) from the definitions below; Header and sensor_msgs/Image give their
// known MD5s the same way.

#include <ros/message_traits.h>
#include <ros/serialization.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "pipeline/inputs.hpp"

namespace pccbf::samples::internal {

inline constexpr char kDetection2DArrayType[] = "vision_msgs/Detection2DArray";
inline constexpr char kDetection2DArrayMd5[] = "402071f61477de256df9f1aa45e6e4c8";

// The full definition, as `gendeps --cat` writes it: the root, then each nested type once.
const std::string& Detection2DArrayDefinition();

// One Detection2DArray, already serialized into `bytes`.
struct Detection2DArrayMessage {
  std::vector<std::uint8_t> bytes;
};

// Serializes an array with the header (stamp, frame_id) and one Detection2D per box: the
// same header, one hypothesis {id = class_id, score, zero pose and covariance}, bbox.center at
// the box centre (the vision_msgs meaning), size_x/size_y the width and height, and an empty
// source_img.
Detection2DArrayMessage SerializeDetections(const Detections2D& detections,
                                           const std::string& frame_id, std::uint32_t seq);

}  // namespace pccbf::samples::internal

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<pccbf::samples::internal::Detection2DArrayMessage> {
  static const char* value() { return pccbf::samples::internal::kDetection2DArrayMd5; }
  static const char* value(const pccbf::samples::internal::Detection2DArrayMessage&) { return value(); }
};
template <>
struct DataType<pccbf::samples::internal::Detection2DArrayMessage> {
  static const char* value() { return pccbf::samples::internal::kDetection2DArrayType; }
  static const char* value(const pccbf::samples::internal::Detection2DArrayMessage&) { return value(); }
};
template <>
struct Definition<pccbf::samples::internal::Detection2DArrayMessage> {
  static const char* value() {
    return pccbf::samples::internal::Detection2DArrayDefinition().c_str();
  }
  static const char* value(const pccbf::samples::internal::Detection2DArrayMessage&) { return value(); }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<pccbf::samples::internal::Detection2DArrayMessage> {
  template <typename Stream>
  inline static void write(Stream& stream, const pccbf::samples::internal::Detection2DArrayMessage& m) {
    if (!m.bytes.empty()) std::memcpy(stream.advance(m.bytes.size()), m.bytes.data(), m.bytes.size());
  }
  inline static uint32_t serializedLength(const pccbf::samples::internal::Detection2DArrayMessage& m) {
    return static_cast<uint32_t>(m.bytes.size());
  }
};
}  // namespace serialization
}  // namespace ros
