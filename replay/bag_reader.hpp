#pragma once

/// @file
/// Reads the messages of a ROS 1 bag (format 2.0) in receive-time order, as RawMessages.
///
/// Our own reader of the format (replay/internal/bag_records.hpp), with liblz4 and libbz2:
/// - an indexed bag is read through its index section; a bag cut by a crash or a full disk,
///   or one that never wrote its index, is indexed by walking its records (no reindex step);
/// - chunks out of time order are fine: messages are merged across connections in exactly the
///   order rosbag::View gives (ties between connections included), and within a connection in
///   receive-time order, ties in file order; the scheduler then orders equal times by topic;
/// - each chunk is decompressed once, when its first message is due, and dropped after its
///   last, so memory does not grow with the bag's length;
/// - a chunk that does not decompress is skipped with its messages, and listed in damage()
///   with its byte offset and time span, as is the cut end of a truncated file.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "replay/bag_damage.hpp"
#include "replay/raw_message.hpp"
#include "replay/scheduler.hpp"
#include "replay/topic_profile.hpp"  // BagTopicType

namespace pccbf::replay {

/// One connection of a bag, as the index (read or rebuilt) holds it.
struct BagConnectionInfo {
  std::uint32_t id = 0;
  std::string topic;
  std::string datatype;
  std::string md5sum;
  std::uint64_t num_messages = 0;
  TimeNs first_ns = 0;  ///< Receive time of its first message (0 when it has none).
  TimeNs last_ns = 0;   ///< Receive time of its last message.
};

/// An open bag. Move-only; the file stays open until destruction.
class BagReader {
 public:
  /// Opens `path` for reading.
  /// @throws pccbf::Error (kInput) with CheckBagFile's one line (the words of `pccbf info`) when
  ///   the file is missing, empty, not a ROS bag 2.0, or has no readable bag header.
  explicit BagReader(const std::string& path);
  ~BagReader();
  BagReader(BagReader&&) noexcept;
  BagReader& operator=(BagReader&&) noexcept;

  const std::string& path() const;
  TimeNs begin_ns() const;                          ///< Receive time of the first message (0 for an empty bag).
  TimeNs end_ns() const;                            ///< Receive time of the last message.
  const std::vector<BagTopicType>& topics() const;  ///< The bag's topics and types, sorted by name.
  /// Every connection, by id.
  const std::vector<BagConnectionInfo>& connections() const;
  /// True when the bag's index section was read; false when its records were walked.
  bool indexed() const;
  /// What could not be read: found at open (a cut end, chunks that do not decompress while
  /// walking) and, for an indexed bag, while streaming. Grows as sources read.
  const std::vector<BagDamage>& damage() const;

  /// A source of the messages on `topics` (all topics if empty) with receive times in
  /// [begin_ns, end_ns] (end_ns == 0: to the end). With `read_ahead` a second thread
  /// decompresses the chunks and copies out their messages while the caller works, at most
  /// 4 MB of messages ahead; the messages, their order and damage() are the same either way.
  /// Only the chunks that hold messages on `topics` are decompressed, each once. `prepare`,
  /// when given, runs on each message where it is read (with read-ahead, the second thread)
  /// and its result rides in RawMessage::prepared; its memory counts against the 4 MB.
  /// The source borrows this reader, which must outlive it; one source at a time.
  std::unique_ptr<MessageSource> Messages(const std::vector<std::string>& topics, TimeNs begin_ns = 0,
                                          TimeNs end_ns = 0, bool read_ahead = true,
                                          MessagePreparer prepare = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::replay
