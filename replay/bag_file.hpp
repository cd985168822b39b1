#pragma once

/// @file
/// Checks a path before the rosbag library touches it, and counts what is still readable in a
/// bag that lost its index.
///
/// rosbag's C++ API can throw, crash or read garbage on a broken file (an empty file, a text
/// file, a bag cut off by a full disk, a recording that crashed before writing its index).
/// CheckBagFile reads only the bag header, the index section and the chunk headers, with every
/// read bounds-checked, and says in one line what is wrong and what to do. Only a bag it
/// passes is safe to open with rosbag::Bag.
///
/// Usage:
/// @code
///   BagFileCheck check;
///   const Status status = CheckBagFile(path, &check);
///   if (!status.ok()) ThrowInputError(status.message());   // "FILE: what is wrong; what to do"
/// @endcode
///
/// Only ROS bag format 2.0 is read (what ROS 1 has written since 2010).

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.hpp"

namespace pccbf::replay {

/// One chunk as its record header describes it.
struct BagChunkSummary {
  std::uint64_t offset_bytes = 0;        ///< Where the chunk record starts in the file.
  std::string compression;               ///< "none", "lz4" or "bz2".
  std::uint64_t uncompressed_bytes = 0;  ///< The chunk's records before compression.
  std::uint64_t compressed_bytes = 0;    ///< The chunk's data as stored in the file.
};

/// What a sequential walk over the records, from the bag header to the end of the file, found.
/// It is how a bag without a usable index is counted (rosbag reindex walks the same way).
/// A chunk counts when it is complete and decodes; the walk stops at an unterminated chunk (the
/// one a crashed recorder left open, with sizes 0), as `rosbag reindex` does.
struct BagRecordScan {
  std::uint64_t num_messages = 0;     ///< Messages in complete, decodable chunks.
  std::uint64_t num_chunks = 0;       ///< Complete, decodable chunks.
  std::uint64_t num_connections = 0;  ///< Distinct connection ids seen.
  std::uint64_t end_offset_bytes = 0; ///< Where the walk stopped.
  bool reached_end = false;           ///< True when the records ran cleanly to the end of file.
  std::string stop_reason;            ///< Why the walk stopped early ("" when reached_end).
};

/// What CheckBagFile learnt about a file; fields stay at their defaults past the point where
/// the check stopped.
struct BagFileCheck {
  std::string path;
  std::uint64_t size_bytes = 0;
  std::string version;                ///< "2.0" once the magic line is read, else "" or e.g. "1.2".
  bool indexed = false;               ///< The header points at a complete index: rosbag can open it.
  std::uint64_t index_pos_bytes = 0;  ///< Where the bag header says the index starts (0: never written).
  std::uint32_t num_connections = 0;  ///< Connections the bag header declares.
  std::uint32_t num_chunks = 0;       ///< Chunks the bag header declares.
  std::vector<BagChunkSummary> chunks;  ///< Indexed bags: every chunk, in the index's order.
  bool scanned = false;               ///< True when `scan` was filled (a bag without a usable index).
  BagRecordScan scan;                 ///< The sequential walk, when `scanned`.
};

/// Checks that `path` is a complete, indexed ROS bag 2.0 and fills `check`.
///
/// Returns Ok, or a Status whose message is one line "PATH: what is wrong; what to do":
/// kNotFound (no such path, or unreadable), kNotAFile (a folder or a device), kEmpty (0 bytes),
/// kNotABag (no "#ROSBAG V2.0" magic), kUnsupported (another bag version), kTruncated (the file
/// ends inside the bag header, the chunks or the index), kUnindexed (the header's index
/// position is 0: a recording that never closed), kCorrupt (a record that cannot be parsed).
/// For kTruncated and kUnindexed past the bag header the records are walked with
/// ScanBagRecords, and the message says how many messages are still readable and how to
/// reindex. Never throws on any file content; never reads past the end of the file.
Status CheckBagFile(const std::string& path, BagFileCheck* check);

/// Throws the message of CheckBagFile unless `path` is a bag that BagReader can read: an
/// indexed one, or one whose records could be walked (cut, unindexed, a damaged index), so that
/// every command reports a broken file in the same words (`pccbf info` prints the same line).
/// @throws pccbf::Error (kInput) "PATH: what is wrong; what to do".
void RequireReadableBag(const std::string& path);

/// Walks the records of the bag at `path` from the end of its bag header, decompressing each
/// chunk (lz4, bz2) and counting its connection and message records, until the end of the file
/// or the first truncated or corrupt record. Returns Ok with `scan` filled when the file has a
/// readable bag header (reached_end and stop_reason tell how the walk ended), else the Status
/// CheckBagFile would give for the header. Reads each chunk into memory once.
Status ScanBagRecords(const std::string& path, BagRecordScan* scan);

}  // namespace pccbf::replay
