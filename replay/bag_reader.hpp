#pragma once

/// @file
/// Reads the messages of a ROS 1 bag in receive-time order, as RawMessages.
///
/// The reader opens the bag with the rosbag C++ API (no roscore, no ROS environment). Chunks
/// out of time order are fine: rosbag's index orders the messages. Messages with equal receive
/// times come in the bag index's order; the scheduler then orders them by topic.

#include <memory>
#include <string>
#include <vector>

#include "replay/raw_message.hpp"
#include "replay/scheduler.hpp"
#include "replay/topic_profile.hpp"  // BagTopicType

namespace pccbf::replay {

/// An open bag. Move-only; the file stays open until destruction.
class BagReader {
 public:
  /// Opens `path` for reading.
  /// @throws pccbf::Error (kInput) naming the file when it cannot be opened as an indexed bag,
  ///   in the words of RequireSoundBag (bag_file.hpp), as `pccbf info` reports it.
  explicit BagReader(const std::string& path);
  ~BagReader();
  BagReader(BagReader&&) noexcept;
  BagReader& operator=(BagReader&&) noexcept;

  const std::string& path() const;
  TimeNs begin_ns() const;   ///< Receive time of the first message (0 for an empty bag).
  TimeNs end_ns() const;     ///< Receive time of the last message.
  const std::vector<BagTopicType>& topics() const;   ///< The bag's topics and types, sorted by name.

  /// A source of the messages on `topics` (all topics if empty) with receive times in
  /// [begin_ns, end_ns] (end_ns == 0: to the end). The source borrows this reader, which must
  /// outlive it.
  std::unique_ptr<MessageSource> Messages(const std::vector<std::string>& topics, TimeNs begin_ns = 0,
                                          TimeNs end_ns = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::replay
