#pragma once

// Deserializes a RawMessage into a compiled ROS 1 message type after checking that the
// connection's datatype and MD5 are that type's and that the bytes have its layout (so that a
// corrupt length cannot make roscpp read past the end or allocate gigabytes). Only replay/
// .cpp files include this header.

#include <ros/message_traits.h>
#include <ros/serialization.h>

#include <initializer_list>
#include <string>

#include "replay/decode_result.hpp"
#include "replay/internal/image_checks.hpp"
#include "replay/internal/ros_message_schema.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay::internal {

/// Parses a compiled type's own definition; aborts if it does not parse (a bug of ours).
MessageSchema CompiledSchema(const char* datatype, const char* definition);

/// Empty when `message` has connection type `datatype` (or `alias`, when not null: an older
/// name of the same type) with MD5 `md5`, else the failure text.
std::string CheckConnectionType(const RawMessage& message, const char* datatype, const char* md5,
                                const char* alias);

/// Fails with "<topic> at <t> s: " + `what`.
template <typename T>
DecodeResult<T> FailAt(const RawMessage& message, DecodeFailure failure, const std::string& what) {
  return DecodeResult<T>::Failure(failure, DescribeMessage(message) + ": " + what);
}

/// A success (true) when `message` is a RosMsg whose bytes have its layout, else a kWrongType /
/// kMalformed failure. `alias`, when not null, is an older datatype name accepted for the same
/// layout and MD5 ("tf/tfMessage").
template <typename RosMsg>
DecodeResult<bool> CheckRosMessage(const RawMessage& message, const char* alias = nullptr) {
  using Traits = ros::message_traits::DataType<RosMsg>;
  const std::string wrong = CheckConnectionType(
      message, Traits::value(), ros::message_traits::MD5Sum<RosMsg>::value(), alias);
  if (!wrong.empty()) return FailAt<bool>(message, DecodeFailure::kWrongType, wrong);
  static const MessageSchema schema =
      CompiledSchema(Traits::value(), ros::message_traits::Definition<RosMsg>::value());
  Status layout = ReadWireMessage(schema, message.bytes.data(), message.bytes.size(), nullptr);
  if (!layout.ok()) return FailAt<bool>(message, DecodeFailure::kMalformed, layout.message());
  return DecodeResult<bool>::Success(true);
}

/// The message as a RosMsg, or CheckRosMessage's failure.
template <typename RosMsg>
DecodeResult<RosMsg> DeserializeRos(const RawMessage& message, const char* alias = nullptr) {
  const DecodeResult<bool> checked = CheckRosMessage<RosMsg>(message, alias);
  if (!checked.ok()) return DecodeResult<RosMsg>::FailureOf(checked);
  RosMsg decoded;
  // roscpp's stream takes a non-const pointer but only reads through it.
  ros::serialization::IStream stream(const_cast<std::uint8_t*>(message.bytes.data()),
                                     static_cast<std::uint32_t>(message.bytes.size()));
  ros::serialization::deserialize(stream, decoded);
  return DecodeResult<RosMsg>::Success(std::move(decoded));
}

/// One decoder of a message type, for DecodeByType.
template <typename T>
struct TypedDecoder {
  const char* datatype;
  DecodeResult<T> (*decode)(const RawMessage&);
};

/// Runs the decoder whose datatype is the message's; fails as kWrongType ("type X, expected A
/// or B") when there is none.
template <typename T>
DecodeResult<T> DecodeByType(const RawMessage& message,
                             std::initializer_list<TypedDecoder<T>> decoders) {
  PCCBF_DEMAND(message.type != nullptr);
  std::string expected;
  for (const TypedDecoder<T>& decoder : decoders) {
    if (message.type->datatype == decoder.datatype) return decoder.decode(message);
    expected += (expected.empty() ? "" : " or ") + std::string(decoder.datatype);
  }
  return FailAt<T>(message, DecodeFailure::kWrongType,
                   "type " + message.type->datatype + ", expected " + expected);
}

/// A ROS time as integer nanoseconds.
template <typename RosTime>
TimeNs ToTimeNs(const RosTime& time) {
  return static_cast<TimeNs>(time.sec) * 1000000000 + static_cast<TimeNs>(time.nsec);
}

/// Checks a raw sensor_msgs/Image's size, step and `data_size` for `bytes_per_pixel`, then
/// copies its stamp, frame_id and size into `frame` (a DepthFrame or ColorFrame). Returns the
/// failure text, or empty.
template <typename Frame, typename RosImage>
std::string StartFrameFromImage(const RosImage& image, std::size_t data_size, std::size_t bytes_per_pixel,
                                Frame* frame) {
  std::string error = CheckRawImageLayout(image.width, image.height, image.step, bytes_per_pixel, data_size);
  if (!error.empty()) return error;
  frame->stamp_ns = ToTimeNs(image.header.stamp);
  frame->frame_id = image.header.frame_id;
  frame->width_px = static_cast<int>(image.width);
  frame->height_px = static_cast<int>(image.height);
  return "";
}

}  // namespace pccbf::replay::internal
