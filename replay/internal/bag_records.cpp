#include "replay/internal/bag_records.hpp"

#include <bzlib.h>
#include <fcntl.h>
#include <lz4frame.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <vector>

namespace pccbf::replay::internal {
namespace {

// No real record header comes near this; a larger length is read as corruption rather than
// allocated.
constexpr std::uint32_t kMaxHeaderLen = 64u << 20;

// rosbag closes a chunk past 768 KB, so a chunk is that or one large message (a 2208x1242 bgra8
// image is 11 MB); a chunk header that says more than this is taken as damage, not allocated.
constexpr std::uint32_t kMaxChunkBytes = 1u << 30;

// An LZ4 frame cannot expand its data more than 255 times (a match grows by at most 255 bytes
// per input byte); the frame and block headers add a little.
constexpr std::uint64_t kMaxLz4Ratio = 255;
constexpr std::uint64_t kLz4FrameSlackBytes = 64;

// Decompresses a bz2 chunk, growing the output as it decompresses rather than allocating the
// size its header claims before a byte is known to be there. False with `why` when the data is
// corrupt or does not decompress to exactly `size` bytes.
bool DecompressBz2(std::string_view data, std::uint32_t size, ChunkBytes* chunk, std::string* why) {
  bz_stream stream{};
  if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) {
    *why = "a bz2 chunk: no decompression context";
    return false;
  }
  std::vector<char> out(std::min<std::size_t>(size, std::max<std::size_t>(1u << 20, 8 * data.size())) + 1);
  stream.next_in = const_cast<char*>(data.data());
  stream.avail_in = static_cast<unsigned int>(data.size());
  int result = BZ_OK;
  std::size_t written = 0;
  while (result == BZ_OK && written <= size) {
    if (written == out.size()) out.resize(std::min<std::size_t>(2 * out.size(), std::size_t{size} + 1));
    stream.next_out = out.data() + written;
    stream.avail_out = static_cast<unsigned int>(out.size() - written);
    result = BZ2_bzDecompress(&stream);
    written = out.size() - stream.avail_out;
    if (result == BZ_OK && stream.avail_in == 0 && stream.avail_out != 0) break;  // The data ended early.
  }
  BZ2_bzDecompressEnd(&stream);
  if (result != BZ_STREAM_END || written != size) {
    *why = "a bz2 chunk that does not decompress (" +
           (result == BZ_STREAM_END || result == BZ_OK
                ? std::to_string(written) + (written > size ? "+" : "") + " bytes where the chunk says " +
                      std::to_string(size)
                : "libbz2 error " + std::to_string(result)) +
           ")";
    return false;
  }
  std::copy(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(size), chunk->Allocate(size));
  return true;
}

std::uint32_t LoadU32(const char* bytes) {
  std::uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = (value << 8) | static_cast<unsigned char>(bytes[i]);
  return value;
}

std::uint64_t LoadU64(const char* bytes) {
  return static_cast<std::uint64_t>(LoadU32(bytes)) | (static_cast<std::uint64_t>(LoadU32(bytes + 4)) << 32);
}

// The largest block an LZ4 frame may hold, from its block descriptor (the byte after the flag
// byte); the largest the format allows when the header is too short to say.
std::size_t Lz4MaxBlockSize(std::string_view frame) {
  constexpr std::size_t kLargest = 4u << 20;
  if (frame.size() < 6) return kLargest;
  const int block_size_id = (static_cast<unsigned char>(frame[5]) >> 4) & 7;
  return block_size_id >= 4 ? std::size_t{1} << (8 + 2 * block_size_id) : kLargest;
}

// Decompresses one LZ4 frame (what roslz4 writes) into exactly `size` bytes of `chunk`, and
// checks the frame's content checksum with libxxhash: liblz4's own check ran at a twentieth of
// libxxhash's speed here and was 45 % of a replay.
bool DecompressLz4Frame(std::string_view data, std::size_t size, ChunkBytes* chunk, std::string* why) {
  // liblz4 decodes a block straight into the output only where a whole block still fits, and
  // otherwise into a buffer of its own that it then copies: room for one more block saves a
  // copy of every chunk (which is most often a single block).
  char* out = chunk->Allocate(size, Lz4MaxBlockSize(data));
  LZ4F_dctx* context = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION))) {
    *why = "an lz4 chunk: no decompression context";
    return false;
  }
  LZ4F_decompressOptions_t options{};
  options.skipChecksums = 1;
  const std::size_t room = size + Lz4MaxBlockSize(data);
  std::size_t written = 0;
  std::size_t consumed = 0;
  std::size_t hint = 1;
  while (hint != 0 && consumed < data.size()) {
    std::size_t out_size = room - written;
    std::size_t in_size = data.size() - consumed;
    hint = LZ4F_decompress(context, out + written, &out_size, data.data() + consumed, &in_size, &options);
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
  if (hint != 0 || written != size) {
    *why = "an lz4 chunk that ends early (" + std::to_string(written) + " of " + std::to_string(size) + " bytes)";
    return false;
  }
  // The frame's content checksum, when its flags say it has one: the last 4 bytes.
  constexpr unsigned char kContentChecksumFlag = 0x04;
  if (data.size() >= 11 && (static_cast<unsigned char>(data[4]) & kContentChecksumFlag) != 0 &&
      XXH32(out, size, 0) != LoadU32(data.data() + data.size() - 4)) {
    *why = "an lz4 chunk whose content checksum does not match its data (the chunk is damaged)";
    return false;
  }
  return true;
}

}  // namespace

FileRecordSource::FileRecordSource(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  fd_ = fd;
  struct stat status {};
  if (fstat(fd, &status) == 0 && S_ISREG(status.st_mode)) {
    const auto size = static_cast<std::size_t>(status.st_size);
    open_ = true;
    if (size > 0) {
      void* mapping = mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
      if (mapping == MAP_FAILED) {
        open_ = false;
      } else {
        madvise(mapping, size, MADV_SEQUENTIAL);
        mapping_ = mapping;
        bytes_ = std::string_view(static_cast<const char*>(mapping), size);
      }
    }
  }
}

FileRecordSource::~FileRecordSource() {
  if (mapping_ != nullptr) munmap(mapping_, bytes_.size());
  if (fd_ >= 0) close(fd_);
}

bool FileRecordSource::ReadAt(std::uint64_t offset, std::uint64_t length, char* out) const {
  if (offset > bytes_.size() || length > bytes_.size() - offset) return false;
  while (length > 0) {
    const ssize_t read = pread(fd_, out, length, static_cast<off_t>(offset));
    if (read <= 0) return false;
    out += read;
    offset += static_cast<std::uint64_t>(read);
    length -= static_cast<std::uint64_t>(read);
  }
  return true;
}

void FileRecordSource::Forget(std::uint64_t offset, std::uint64_t length) const {
  if (mapping_ == nullptr || offset >= bytes_.size()) return;
  const auto page = static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  const std::uint64_t first = (offset + page - 1) / page * page;
  const std::uint64_t end = std::min<std::uint64_t>(offset + length, bytes_.size()) / page * page;
  if (end > first) madvise(static_cast<char*>(mapping_) + first, end - first, MADV_DONTNEED);
}

bool RecordSource::View(std::uint64_t offset, std::uint64_t length, std::string_view* view) const {
  if (offset > bytes_.size() || length > bytes_.size() - offset) return false;
  *view = bytes_.substr(offset, length);
  return true;
}

bool RecordSource::Read(std::uint64_t offset, std::uint64_t length, std::string* bytes) const {
  std::string_view view;
  if (!View(offset, length, &view)) return false;
  bytes->assign(view);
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

bool ViewMessageData(const RecordSource& source, std::uint64_t offset, std::string_view* data) {
  std::string_view word;
  if (!source.View(offset, 4, &word)) return false;
  const std::uint32_t header_len = LoadU32(word.data());
  std::string_view block;
  if (header_len > kMaxHeaderLen || !source.View(offset + 4, header_len, &block) ||
      !source.View(offset + 4 + header_len, 4, &word)) {
    return false;
  }
  // The header's fields, looked at in place for op alone.
  bool is_message = false;
  for (std::size_t pos = 0; pos < block.size();) {
    if (block.size() - pos < 4) return false;
    const std::uint32_t length = LoadU32(block.data() + pos);
    pos += 4;
    if (length > block.size() - pos) return false;
    const std::string_view field = block.substr(pos, length);
    if (field.size() == 4 && field.compare(0, 3, "op=") == 0) {
      is_message = static_cast<unsigned char>(field[3]) == static_cast<int>(BagOp::kMessageData);
    }
    pos += length;
  }
  return is_message && source.View(offset + 8 + header_len, LoadU32(word.data()), data);
}

bool ParseHeaderFields(std::string_view block, std::map<std::string, std::string>* fields) {
  fields->clear();
  std::size_t pos = 0;
  while (pos < block.size()) {
    if (block.size() - pos < 4) return false;
    const std::uint32_t length = LoadU32(block.data() + pos);
    pos += 4;
    if (length > block.size() - pos) return false;
    const std::size_t equals = block.substr(pos, length).find('=');
    if (equals == std::string_view::npos) return false;
    (*fields)[std::string(block.substr(pos, equals))] =
        std::string(block.substr(pos + equals + 1, length - equals - 1));
    pos += length;
  }
  return true;
}

RecordRead ReadBagRecordHeader(const RecordSource& source, std::uint64_t offset, BagRecordHeader* header,
                               std::string* why) {
  *header = BagRecordHeader();
  header->offset = offset;
  if (offset == source.size()) return RecordRead::kEnd;
  std::string_view word;
  if (!source.View(offset, 4, &word)) {
    *why = "the file ends inside the record at byte " + std::to_string(offset);
    return RecordRead::kTruncated;
  }
  const std::uint32_t header_len = LoadU32(word.data());
  if (header_len > kMaxHeaderLen) {
    *why = "a record header length of " + std::to_string(header_len) + " bytes at byte " + std::to_string(offset);
    return RecordRead::kCorrupt;
  }
  std::string_view block;
  if (!source.View(offset + 4, header_len, &block) || !source.View(offset + 4 + header_len, 4, &word)) {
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

bool DecompressChunk(const std::string& compression, std::string_view data, std::uint32_t uncompressed_size,
                     ChunkBytes* out, std::string* why) {
  if (compression == "none") {
    if (data.size() != uncompressed_size) {
      *why = "an uncompressed chunk of " + std::to_string(data.size()) + " bytes that says " +
             std::to_string(uncompressed_size);
      return false;
    }
    out->Borrow(data);
    return true;
  }
  if (uncompressed_size > kMaxChunkBytes) {
    *why = "a chunk that says it holds " + std::to_string(uncompressed_size) + " bytes, over the limit of " +
           std::to_string(kMaxChunkBytes) + " bytes";
    return false;
  }
  if (compression == "lz4") {
    if (uncompressed_size > kMaxLz4Ratio * data.size() + kLz4FrameSlackBytes) {
      *why = "an lz4 chunk of " + std::to_string(data.size()) + " bytes that says it holds " +
             std::to_string(uncompressed_size) + ", more than lz4 can expand to";
      return false;
    }
    return DecompressLz4Frame(data, uncompressed_size, out, why);
  }
  if (compression == "bz2") return DecompressBz2(data, uncompressed_size, out, why);
  *why = "an unknown chunk compression '" + compression + "'";
  return false;
}

}  // namespace pccbf::replay::internal
