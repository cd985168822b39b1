#pragma once

// The message index of a ROS bag 2.0: its connections, its chunks and where every message
// lies, read from the bag's index section when it is whole, or by walking the records when
// it is not (a recording cut by a crash or a full disk, or one that never wrote its index).
//
// Within a connection the entries are in receive-time order, ties in file order: exactly the
// order of rosbag's per-connection index (a multiset keyed by time), so that the reader can
// merge connections the way rosbag::View does.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "replay/bag_damage.hpp"
#include "replay/internal/bag_records.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay::internal {

// One connection record: a topic and its type.
struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::shared_ptr<const ConnectionType> type;  // Never null.
};

// One chunk record and the span of its messages.
struct BagChunk {
  std::uint64_t offset = 0;       // Where the chunk record starts in the file.
  std::string compression;        // "none", "lz4" or "bz2".
  std::uint32_t uncompressed_size = 0;
  std::uint64_t data_offset = 0;  // Where its (compressed) data starts.
  std::uint32_t data_len = 0;
  TimeNs start_ns = 0;            // Receive times of its first and last message.
  TimeNs end_ns = 0;
};

// Where one message lies.
struct BagIndexEntry {
  TimeNs time_ns = 0;          // Receive time.
  std::uint32_t chunk = 0;     // Index into BagIndex::chunks.
  std::uint32_t offset = 0;    // Offset of its message record in the decompressed chunk.
};

struct BagIndex {
  std::map<std::uint32_t, BagConnection> connections;                // By connection id.
  std::vector<BagChunk> chunks;                                      // In file order.
  std::map<std::uint32_t, std::vector<BagIndexEntry>> entries;       // By connection id.
  bool from_index_section = false;  // False: built by walking the records.
  std::vector<BagDamage> damage;    // What the walk could not read (cut end, bad chunks).
};

// Builds the index of the bag in `file`, a file that passed the bag-header checks (magic and
// header record). Never throws on file content: what cannot be read goes into `damage`.
BagIndex BuildBagIndex(const RecordSource& file);

}  // namespace pccbf::replay::internal
