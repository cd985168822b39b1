#pragma once

/// @file
/// One serialized ROS 1 message as read from a bag, before decoding. The bag reader yields
/// these in receive-time order; the decoders in replay/ turn them into the pipeline's plain
/// input types (pipeline/inputs.hpp). Keeping the serialized bytes here lets a decoder be
/// tested on bytes written by the real rosbag library without any ROS type in this header.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/inputs.hpp"

namespace pccbf::replay {

/// What a bag's connection record says about a topic's type.
struct ConnectionType {
  std::string datatype;    ///< e.g. "sensor_msgs/Image".
  std::string md5sum;      ///< The type's MD5 as recorded.
  std::string definition;  ///< The full message definition text stored in the bag.
};

/// The serialized bytes of one message, read-only once made: a buffer of their own (what a
/// writer fills through Allocate), or a view into a buffer shared with other messages (the
/// decompressed chunk a bag reader read them from), which the view keeps alive for as long as
/// it, or a copy of it, lives. Copies of a view share its bytes; copies of an own buffer copy it.
class MessageBytes {
 public:
  MessageBytes() = default;
  /// `size` bytes at `data`, which lie inside the buffer that `keep_alive` owns.
  MessageBytes(std::shared_ptr<const void> keep_alive, const std::uint8_t* data, std::size_t size)
      : keep_alive_(std::move(keep_alive)), view_(data), view_size_(size) {}
  /// Replaces the bytes by `size` zero bytes of their own and returns them, for a writer to fill.
  std::uint8_t* Allocate(std::size_t size) {
    keep_alive_.reset();
    owned_.assign(size, 0);
    return owned_.data();
  }
  const std::uint8_t* data() const { return keep_alive_ ? view_ : owned_.data(); }
  std::size_t size() const { return keep_alive_ ? view_size_ : owned_.size(); }
  bool empty() const { return size() == 0; }
  const std::uint8_t* begin() const { return data(); }
  const std::uint8_t* end() const { return data() + size(); }

 private:
  std::vector<std::uint8_t> owned_;         // The bytes, unless they are a view.
  std::shared_ptr<const void> keep_alive_;  // Set for a view: the buffer it lies in.
  const std::uint8_t* view_ = nullptr;
  std::size_t view_size_ = 0;
};

/// Work done on a message before its turn, on the bag reader's second thread (its decoding),
/// that travels with it to its consumer, which defines it and may take its contents.
class PreparedMessage {
 public:
  virtual ~PreparedMessage() = default;
  /// Memory it holds, bytes: it counts against the reader's read-ahead budget.
  virtual std::size_t size_bytes() const = 0;
};

/// One message, serialized as on the wire.
struct RawMessage {
  std::string topic;
  TimeNs receive_ns = 0;                       ///< Bag (receive) time.
  std::shared_ptr<const ConnectionType> type;  ///< Shared by all messages of a connection; never null.
  MessageBytes bytes;                          ///< The ROS 1 serialization of the message.
  std::shared_ptr<PreparedMessage> prepared;   ///< Null unless a MessagePreparer made it.
};

/// Makes a message's PreparedMessage, or null for none. Runs on whichever thread reads the bag,
/// so it must not touch state the pipeline's thread uses; its result must depend on the
/// message alone, so that reading ahead changes no output.
using MessagePreparer = std::function<std::shared_ptr<PreparedMessage>(const RawMessage&)>;

}  // namespace pccbf::replay
