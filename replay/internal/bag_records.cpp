#include "replay/internal/bag_records.hpp"

#include <bzlib.h>
#include <lz4frame.h>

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

// Decompresses one LZ4 frame (what roslz4 writes) into `out`, which has exactly the expected
// size; liblz4 checks the frame's content checksum (XXH32) on the way, which is cheap there.
bool DecompressLz4Frame(const std::string& data, std::string* out, std::string* why) {
  LZ4F_dctx* context = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION))) {
    *why = "an lz4 chunk: no decompression context";
    return false;
  }
  std::size_t written = 0;
  std::size_t consumed = 0;
  std::size_t hint = 1;
  while (hint != 0 && consumed < data.size()) {
    std::size_t out_size = out->size() - written;
    std::size_t in_size = data.size() - consumed;
    hint = LZ4F_decompress(context, out->data() + written, &out_size, data.data() + consumed, &in_size, nullptr);
    if (LZ4F_isError(hint)) {
      *why = std::string("an lz4 chunk that does not decompress (") + LZ4F_getErrorName(hint) + ")";
      LZ4F_freeDecompressionContext(context);
      return false;
    }
    written += out_size;
    consumed += in_size;
    if (out_size == 0 && in_size == 0) break;
  }
  LZ4F_freeDecompressionContext(context);
  if (hint != 0 || written != out->size()) {
    *why = "an lz4 chunk that ends early (" + std::to_string(written) + " of " + std::to_string(out->size()) +
           " bytes)";
    return false;
  }
  return true;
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
  if (compression == "none") {
    if (data.size() != uncompressed_size) {
      *why = "an uncompressed chunk of " + std::to_string(data.size()) + " bytes that says " +
             std::to_string(uncompressed_size);
      return false;
    }
    *out = data;
    return true;
  }
  out->resize(uncompressed_size);
  if (compression == "lz4") return DecompressLz4Frame(data, out, why);
  if (compression == "bz2") {
    unsigned int size = uncompressed_size;
    const int result = BZ2_bzBuffToBuffDecompress(out->data(), &size, const_cast<char*>(data.data()),
                                                  static_cast<unsigned int>(data.size()), 0, 0);
    if (result == BZ_OK && size == uncompressed_size) return true;
    *why = "a bz2 chunk that does not decompress (" +
           (result == BZ_OK ? std::to_string(size) + " bytes where the chunk says " + std::to_string(uncompressed_size)
                            : "libbz2 error " + std::to_string(result)) + ")";
    return false;
  }
  *why = "an unknown chunk compression '" + compression + "'";
  return false;
}

}  // namespace pccbf::replay::internal
