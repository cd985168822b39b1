#include "replay/internal/bag_records.hpp"

#include <rosbag/chunked_file.h>
#include <rosbag/constants.h>

#include <exception>
#include <vector>

namespace pccbf::replay::internal {
namespace {

// No real record header comes near this; a larger length is read as corruption rather than
// allocated.
constexpr std::uint32_t kMaxHeaderLen = 64u << 20;

std::uint32_t LoadU32(const char* bytes) {
  std::uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = (value << 8) | static_cast<unsigned char>(bytes[i]);
  return value;
}

std::uint64_t LoadU64(const char* bytes) {
  return static_cast<std::uint64_t>(LoadU32(bytes)) |
         (static_cast<std::uint64_t>(LoadU32(bytes + 4)) << 32);
}

}  // namespace

FileRecordSource::FileRecordSource(const std::string& path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) return;
  if (fseeko(file_, 0, SEEK_END) != 0) {
    std::fclose(file_);
    file_ = nullptr;
    return;
  }
  size_ = static_cast<std::uint64_t>(ftello(file_));
}

FileRecordSource::~FileRecordSource() {
  if (file_ != nullptr) std::fclose(file_);
}

bool FileRecordSource::Read(std::uint64_t offset, std::uint64_t length, std::string* bytes) const {
  if (offset > size_ || length > size_ - offset) return false;
  bytes->resize(length);
  if (length == 0) return true;
  if (fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0) return false;
  return std::fread(bytes->data(), 1, length, file_) == length;
}

bool MemoryRecordSource::Read(std::uint64_t offset, std::uint64_t length,
                              std::string* bytes) const {
  if (offset > bytes_.size() || length > bytes_.size() - offset) return false;
  bytes->assign(bytes_, offset, length);
  return true;
}

bool BagRecordHeader::GetU32(const std::string& name, std::uint32_t* value) const {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != 4) return false;
  *value = LoadU32(it->second.data());
  return true;
}

bool BagRecordHeader::GetU64(const std::string& name, std::uint64_t* value) const {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != 8) return false;
  *value = LoadU64(it->second.data());
  return true;
}

bool BagRecordHeader::GetTimeNs(const std::string& name, std::int64_t* value_ns) const {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != 8) return false;
  const std::int64_t sec = LoadU32(it->second.data());
  const std::int64_t nsec = LoadU32(it->second.data() + 4);
  *value_ns = sec * 1000000000 + nsec;
  return true;
}

std::string BagRecordHeader::GetString(const std::string& name) const {
  const auto it = fields.find(name);
  return it == fields.end() ? std::string() : it->second;
}

bool ParseHeaderFields(const std::string& block, std::map<std::string, std::string>* fields) {
  fields->clear();
  std::size_t pos = 0;
  while (pos < block.size()) {
    if (block.size() - pos < 4) return false;
    const std::uint32_t length = LoadU32(block.data() + pos);
    pos += 4;
    if (length > block.size() - pos) return false;
    const std::size_t equals = block.find('=', pos);
    if (equals == std::string::npos || equals >= pos + length) return false;
    (*fields)[block.substr(pos, equals - pos)] = block.substr(equals + 1, pos + length - equals - 1);
    pos += length;
  }
  return true;
}

RecordRead ReadBagRecordHeader(const RecordSource& source, std::uint64_t offset,
                               BagRecordHeader* header, std::string* why) {
  *header = BagRecordHeader();
  header->offset = offset;
  if (offset == source.size()) return RecordRead::kEnd;
  std::string word;
  if (!source.Read(offset, 4, &word)) {
    *why = "the file ends inside the record at byte " + std::to_string(offset);
    return RecordRead::kTruncated;
  }
  const std::uint32_t header_len = LoadU32(word.data());
  if (header_len > kMaxHeaderLen) {
    *why = "a record header length of " + std::to_string(header_len) + " bytes at byte " +
           std::to_string(offset);
    return RecordRead::kCorrupt;
  }
  std::string block;
  if (!source.Read(offset + 4, header_len, &block) ||
      !source.Read(offset + 4 + header_len, 4, &word)) {
    *why = "the file ends inside the record header at byte " + std::to_string(offset);
    return RecordRead::kTruncated;
  }
  if (!ParseHeaderFields(block, &header->fields)) {
    *why = "a malformed record header at byte " + std::to_string(offset);
    return RecordRead::kCorrupt;
  }
  const auto op = header->fields.find("op");
  if (op != header->fields.end() && op->second.size() == 1) {
    header->op = static_cast<unsigned char>(op->second[0]);
  }
  header->data_offset = offset + 8 + header_len;
  header->data_len = LoadU32(word.data());
  if (header->data_len > source.size() - header->data_offset) {
    *why = "the file ends inside the record data at byte " + std::to_string(offset);
    return RecordRead::kTruncated;
  }
  return RecordRead::kOk;
}

bool DecompressChunk(const std::string& compression, const std::string& data,
                     std::uint32_t uncompressed_size, std::string* out, std::string* why) {
  if (compression == rosbag::COMPRESSION_NONE) {
    if (data.size() != uncompressed_size) {
      *why = "an uncompressed chunk of " + std::to_string(data.size()) + " bytes that says " +
             std::to_string(uncompressed_size);
      return false;
    }
    *out = data;
    return true;
  }
  rosbag::CompressionType type = rosbag::compression::Uncompressed;
  if (compression == rosbag::COMPRESSION_LZ4) {
    type = rosbag::compression::LZ4;
  } else if (compression == rosbag::COMPRESSION_BZ2) {
    type = rosbag::compression::BZ2;
  } else {
    *why = "an unknown chunk compression '" + compression + "'";
    return false;
  }
  out->assign(uncompressed_size, '\0');
  std::vector<std::uint8_t> source(data.begin(), data.end());
  // rosbag's codecs throw on corrupt data; that is expected here and becomes a false return.
  try {
    rosbag::ChunkedFile codec;
    codec.decompress(type, reinterpret_cast<std::uint8_t*>(out->data()), uncompressed_size,
                     source.data(), static_cast<unsigned int>(source.size()));
  } catch (const std::exception& e) {
    *why = "a " + compression + " chunk that does not decompress (" + e.what() + ")";
    return false;
  }
  return true;
}

}  // namespace pccbf::replay::internal
