#pragma once

// What the fuzz targets share: a fuzzer's bytes as a message of a given type, and splitting
// one input into parts. Every target takes any bytes; pccbf::Error is the expected answer to
// bad input and is caught, while anything else (a crash, a sanitizer report, another
// exception, an allocation over libFuzzer's -malloc_limit_mb) is a finding.

#include <ros/message_traits.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "replay/raw_message.hpp"

namespace pccbf::fuzz {

// The fuzzer's bytes as one message on "/fuzz" of connection type `type`: the same object for
// every input, as a bag's connection is, so that decoders which parse a stored definition once
// per connection do so once.
inline replay::RawMessage MessageOf(const std::uint8_t* data, std::size_t size,
                                    const std::shared_ptr<const replay::ConnectionType>& type) {
  replay::RawMessage message;
  message.topic = "/fuzz";
  message.receive_ns = 1700000000000000000;
  message.type = type;
  std::uint8_t* bytes = message.bytes.Allocate(size);
  for (std::size_t i = 0; i < size; ++i) bytes[i] = data[i];
  return message;
}

// The connection type of a compiled ROS message.
template <typename M>
std::shared_ptr<const replay::ConnectionType> TypeOf() {
  namespace traits = ros::message_traits;
  static const auto type = std::make_shared<const replay::ConnectionType>(
      replay::ConnectionType{traits::datatype<M>(), traits::md5sum<M>(), traits::definition<M>()});
  return type;
}

// The bytes after the first as a sensor_msgs/Image or, when the first byte is odd, a
// sensor_msgs/CompressedImage: what an image topic carries. `size` must be at least 1.
inline replay::RawMessage ImageMessageOf(const std::uint8_t* data, std::size_t size) {
  if ((data[0] & 1) != 0) return MessageOf(data + 1, size - 1, TypeOf<sensor_msgs::CompressedImage>());
  return MessageOf(data + 1, size - 1, TypeOf<sensor_msgs::Image>());
}

// Splits `input` at the first occurrence of `separator`: the part before it (all of `input`
// when it is absent) and the part after it.
inline std::pair<std::string_view, std::string_view> SplitAt(std::string_view input, std::string_view separator) {
  const std::size_t at = input.find(separator);
  if (at == std::string_view::npos) return {input, {}};
  return {input.substr(0, at), input.substr(at + separator.size())};
}

}  // namespace pccbf::fuzz
