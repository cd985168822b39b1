#include "replay/bag_info.hpp"

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <algorithm>
#include <map>
#include <memory>
#include <tuple>

#include "common/error.hpp"
#include "common/image_codec.hpp"
#include "replay/bag_file.hpp"
#include "replay/bag_reader.hpp"
#include "replay/internal/image_checks.hpp"
#include "replay/internal/ros_decode.hpp"

namespace pccbf::replay {
namespace {

// The compressedDepth codec puts a 12-byte config header before the PNG.
constexpr std::size_t kCompressedDepthHeaderBytes = 12;

// Fills encoding and size from a compressed image's format and bytes.
void DescribeCompressed(const sensor_msgs::CompressedImage& image, TopicInfo* topic) {
  topic->encoding = image.format;
  const std::size_t skip =
      image.format.find("compressedDepth") != std::string::npos ? kCompressedDepthHeaderBytes : 0;
  if (image.data.size() <= skip) return;
  Image decoded;
  std::string why;
  if (!DecodeImage(image.data.data() + skip, image.data.size() - skip, ImageLayout::kAsStored, internal::kCompressedImageLimit,
                   &decoded, &why)) {
    return;
  }
  topic->width_px = decoded.width_px;
  topic->height_px = decoded.height_px;
}

// Reads the first message of an image or camera_info topic for its encoding and size; a
// message that does not decode leaves them empty.
void DescribeFirstMessage(const RawMessage& message, TopicInfo* topic) {
  const std::string& type = message.type->datatype;
  if (type == "sensor_msgs/Image") {
    const auto image = internal::DeserializeRos<sensor_msgs::Image>(message);
    if (!image.ok()) return;
    topic->encoding = image.value().encoding;
    topic->width_px = static_cast<int>(image.value().width);
    topic->height_px = static_cast<int>(image.value().height);
  } else if (type == "sensor_msgs/CompressedImage") {
    const auto image = internal::DeserializeRos<sensor_msgs::CompressedImage>(message);
    if (image.ok()) DescribeCompressed(image.value(), topic);
  } else if (type == "sensor_msgs/CameraInfo") {
    const auto info = internal::DeserializeRos<sensor_msgs::CameraInfo>(message);
    if (!info.ok()) return;
    topic->encoding = info.value().distortion_model;
    topic->width_px = static_cast<int>(info.value().width);
    topic->height_px = static_cast<int>(info.value().height);
  }
}

bool IsDescribedType(const std::string& type) {
  return type == "sensor_msgs/Image" || type == "sensor_msgs/CompressedImage" ||
         type == "sensor_msgs/CameraInfo";
}

// The rate and the first-message description of one topic whose counts and times are in.
void DescribeTopic(const BagReader& bag, TopicInfo* topic) {
  if (topic->num_messages == 0) return;
  if (topic->num_messages > 1 && topic->last_ns > topic->first_ns) {
    topic->rate_hz = static_cast<double>(topic->num_messages - 1) /
                     (static_cast<double>(topic->last_ns - topic->first_ns) * 1e-9);
  }
  if (!IsDescribedType(topic->datatype)) return;
  const std::unique_ptr<MessageSource> source = bag.Messages({topic->name}, 0, 0, /*read_ahead=*/false);
  RawMessage first;
  if (source->Next(&first)) DescribeFirstMessage(first, topic);
}

void FillCompressions(const BagFileCheck& check, BagInfo* info) {
  std::map<std::string, CompressionInfo> by_name;
  for (const BagChunkSummary& chunk : check.chunks) {
    CompressionInfo& entry = by_name[chunk.compression];
    entry.name = chunk.compression;
    ++entry.num_chunks;
    entry.uncompressed_bytes += chunk.uncompressed_bytes;
    entry.compressed_bytes += chunk.compressed_bytes;
    info->uncompressed_bytes += chunk.uncompressed_bytes;
    info->compressed_bytes += chunk.compressed_bytes;
  }
  for (const auto& entry : by_name) info->compressions.push_back(entry.second);
  std::sort(info->compressions.begin(), info->compressions.end(),
            [](const CompressionInfo& a, const CompressionInfo& b) {
              return std::tie(a.num_chunks, a.name) > std::tie(b.num_chunks, b.name);
            });
  info->num_chunks = check.chunks.size();
  if (!info->compressions.empty()) info->compression = info->compressions.front().name;
}

// Everything that comes from the index, through our reader. May throw pccbf::Error.
void ReadIndexed(const std::string& path, BagInfo* info) {
  const BagReader bag(path);
  std::map<std::string, TopicInfo> topics;
  std::map<std::string, TypeInfo> types;
  for (const BagConnectionInfo& connection : bag.connections()) {
    TopicInfo& topic = topics[connection.topic];
    if (topic.num_connections++ == 0) {
      topic.name = connection.topic;
      topic.datatype = connection.datatype;
    }
    if (connection.num_messages > 0) {
      const bool first = topic.num_messages == 0;
      topic.first_ns = first ? connection.first_ns : std::min(topic.first_ns, connection.first_ns);
      topic.last_ns = first ? connection.last_ns : std::max(topic.last_ns, connection.last_ns);
      topic.num_messages += connection.num_messages;
    }
    types.emplace(connection.datatype, TypeInfo{connection.datatype, connection.md5sum});
  }
  for (auto& entry : types) info->types.push_back(entry.second);
  bool any = false;
  for (auto& entry : topics) {
    TopicInfo& topic = entry.second;
    DescribeTopic(bag, &topic);
    info->num_messages += topic.num_messages;
    if (topic.num_messages > 0) {
      info->start_ns = any ? std::min(info->start_ns, topic.first_ns) : topic.first_ns;
      info->end_ns = any ? std::max(info->end_ns, topic.last_ns) : topic.last_ns;
      any = true;
    }
    info->topics.push_back(topic);
  }
  info->duration_s = static_cast<double>(info->end_ns - info->start_ns) * 1e-9;
}

}  // namespace

std::vector<BagTopicType> BagInfo::topic_types() const {
  std::vector<BagTopicType> result;
  for (const TopicInfo& t : topics) result.push_back({t.name, t.datatype});
  return result;
}

const TopicInfo* BagInfo::topic(const std::string& name) const {
  for (const TopicInfo& t : topics) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

Status ReadBagInfo(const std::string& path, BagInfo* info) {
  *info = BagInfo();
  info->path = path;
  BagFileCheck check;
  const Status status = CheckBagFile(path, &check);
  if (!status.ok()) return status;
  info->version = check.version;
  info->size_bytes = check.size_bytes;
  info->has_records = !check.chunks.empty() || check.num_connections > 0;
  FillCompressions(check, info);
  // The file passed CheckBagFile: its index is complete, and what the reader still refuses is
  // damage inside the records (its message names the file).
  try {
    ReadIndexed(path, info);
  } catch (const Error& e) {
    return {StatusCode::kCorrupt, e.what()};
  }
  return Status::Ok();
}

}  // namespace pccbf::replay
