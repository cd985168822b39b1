#pragma once

/// @file
/// What `rosbag info` shows about a bag, plus what a replay wants to know per topic: measured
/// rates, and the encoding and size of image and camera_info streams.
///
/// ReadBagInfo first checks the file with CheckBagFile (bag_file.hpp), so a broken file gives a
/// one-line Status. Counts, types and times come from the bag's index through pccbf's own
/// reader (bag_reader.hpp), the first message of an image or camera_info topic through its
/// schema-checked decoding; compression figures come from the chunk headers, the way
/// `rosbag info` computes them.
///
/// Usage:
/// @code
///   BagInfo info;
///   const Status status = ReadBagInfo("run.bag", &info);
///   if (!status.ok()) ThrowInputError(status.message());
///   for (const TopicInfo& topic : info.topics) ...;
/// @endcode

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "pipeline/inputs.hpp"
#include "replay/topic_profile.hpp"

namespace pccbf::replay {

/// A message type and its MD5, as the bag's first connection of that type records it.
struct TypeInfo {
  std::string datatype;  ///< e.g. "sensor_msgs/Image".
  std::string md5sum;    ///< 32 hex digits.
};

/// One topic of a bag.
struct TopicInfo {
  std::string name;
  std::string datatype;            ///< The type of its first connection.
  std::uint64_t num_messages = 0;
  int num_connections = 0;         ///< Connections (publishers, recordings) on this topic, >= 1.
  TimeNs first_ns = 0;             ///< Receive time of the first message (0 when none).
  TimeNs last_ns = 0;              ///< Receive time of the last message (0 when none).
  /// Measured rate (num_messages - 1) / (last - first) in Hz; 0 with fewer than two messages or
  /// all at one time.
  double rate_hz = 0.0;
  /// From the first message, for sensor_msgs/Image (its encoding, e.g. "32FC1"),
  /// sensor_msgs/CompressedImage (its format, e.g. "jpeg" or "32FC1; compressedDepth png") and
  /// sensor_msgs/CameraInfo (its distortion model); "" for other types or when it does not decode.
  std::string encoding;
  int width_px = 0;   ///< Width of the first image or camera_info; 0 when unknown.
  int height_px = 0;  ///< Height of the first image or camera_info; 0 when unknown.
};

/// A kind of chunk compression and how much of the bag uses it.
struct CompressionInfo {
  std::string name;                      ///< "none", "lz4" or "bz2".
  std::uint64_t num_chunks = 0;
  std::uint64_t uncompressed_bytes = 0;  ///< Sum over its chunks.
  std::uint64_t compressed_bytes = 0;    ///< Sum over its chunks.
};

/// Everything `rosbag info` shows about a bag.
struct BagInfo {
  std::string path;                ///< As given.
  std::string version;             ///< "2.0".
  std::uint64_t size_bytes = 0;
  /// False when the bag holds neither connections nor chunks (`rosbag info` then shows only
  /// path, version and size); the times and counts below are then 0.
  bool has_records = false;
  TimeNs start_ns = 0;             ///< Earliest receive time over all messages.
  TimeNs end_ns = 0;               ///< Latest receive time over all messages.
  double duration_s = 0.0;         ///< (end_ns - start_ns) in seconds.
  std::uint64_t num_messages = 0;
  std::uint64_t num_chunks = 0;
  /// The compression of most chunks ("none" when the bag has no chunks), as `rosbag info` names
  /// the bag's compression.
  std::string compression = "none";
  /// Per compression, the most chunks first (ties: name descending, as `rosbag info` lists).
  std::vector<CompressionInfo> compressions;
  std::uint64_t uncompressed_bytes = 0;  ///< Sum over all chunks.
  std::uint64_t compressed_bytes = 0;    ///< Sum over all chunks.
  std::vector<TypeInfo> types;     ///< Sorted by datatype.
  std::vector<TopicInfo> topics;   ///< Sorted by name.

  /// The topics with their types, for ResolveTopicProfile.
  std::vector<BagTopicType> topic_types() const;
  /// The topic named `name`, or nullptr. The pointer is valid while this BagInfo lives.
  const TopicInfo* topic(const std::string& name) const;
};

/// Fills `info` for the bag at `path`. Returns CheckBagFile's Status for a file that is not a
/// complete indexed bag, kCorrupt (a line naming the file) when the reader still refuses it, and
/// Ok otherwise. Reads the index and one message per image or camera_info topic; cost grows with
/// the number of messages (index entries), not their size. Never throws on file content.
Status ReadBagInfo(const std::string& path, BagInfo* info);

}  // namespace pccbf::replay
