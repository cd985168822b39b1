#pragma once

/// @file
/// One serialized ROS 1 message as read from a bag, before decoding. The bag reader yields
/// these in receive-time order; the decoders in replay/ turn them into the pipeline's plain
/// input types (pipeline/inputs.hpp). Keeping the serialized bytes here lets a decoder be
/// tested on bytes written by the real rosbag library without any ROS type in this header.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/inputs.hpp"

namespace pccbf::replay {

/// What a bag's connection record says about a topic's type.
struct ConnectionType {
  std::string datatype;      ///< e.g. "sensor_msgs/Image".
  std::string md5sum;        ///< The type's MD5 as recorded.
  std::string definition;    ///< The full message definition text stored in the bag.
};

/// One message, serialized as on the wire.
struct RawMessage {
  std::string topic;
  TimeNs receive_ns = 0;                         ///< Bag (receive) time.
  std::shared_ptr<const ConnectionType> type;    ///< Shared by all messages of a connection; never null.
  std::vector<std::uint8_t> bytes;               ///< The ROS 1 serialization of the message.
};

}  // namespace pccbf::replay
