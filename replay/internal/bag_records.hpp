#pragma once

// The ROS bag 2.0 record format, parsed by hand so that a broken file can be checked and
// scanned before (or instead of) the rosbag library touching it.
//
// A bag is the 13-byte magic "#ROSBAG V2.0\n" followed by records. A record is
//   uint32 header_len, header (fields), uint32 data_len, data
// with all integers little-endian. A header is a run of fields, each
//   uint32 field_len, "name=value"
// where the value is raw bytes. The field "op" (one byte) says what the record is. Every read
// here is bounds-checked against the source's size, so a cut or corrupt file ends a walk with
// a result instead of a crash or a hang; each record advances the walk by at least 8 bytes.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>

namespace pccbf::replay::internal {

/// The bag 2.0 magic line.
inline constexpr char kBagMagic[] = "#ROSBAG V2.0\n";
inline constexpr std::uint64_t kBagMagicSize = 13;

/// Record op codes of the 2.0 format.
enum class BagOp : int {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07,
};

// Random-access bytes in memory: a mapped file, or a decompressed chunk.
class RecordSource {
 public:
  explicit RecordSource(std::string_view bytes = {}) : bytes_(bytes) {}
  virtual ~RecordSource() = default;
  std::uint64_t size() const { return bytes_.size(); }
  // The `length` bytes at `offset`, without a copy; false when they are not all there.
  bool View(std::uint64_t offset, std::uint64_t length, std::string_view* view) const;
  // The same bytes copied into `bytes`.
  bool Read(std::uint64_t offset, std::uint64_t length, std::string* bytes) const;
  // Lets go of what reading [offset, offset + length) kept resident, where that costs memory
  // (a mapped file); views stay valid. Nothing for bytes held in memory.
  virtual void Forget(std::uint64_t /*offset*/, std::uint64_t /*length*/) const {}

 protected:
  std::string_view bytes_;
};

// A file mapped read-only; is_open() is false when it cannot be opened or mapped. The views it
// gives stay valid until it is destroyed.
class FileRecordSource final : public RecordSource {
 public:
  explicit FileRecordSource(const std::string& path);
  ~FileRecordSource() override;
  FileRecordSource(const FileRecordSource&) = delete;
  FileRecordSource& operator=(const FileRecordSource&) = delete;

  bool is_open() const { return open_; }
  // Lets the kernel drop the resident pages wholly inside [offset, offset + length), so that a
  // long replay's memory does not grow with the file; later views re-read them.
  void Forget(std::uint64_t offset, std::uint64_t length) const override;
  // Copies the `length` bytes at `offset` into `out` with a read, not through the mapping: no
  // page faults, and nothing stays mapped to forget afterwards. False when they are not all
  // there or the read fails. Safe to call from several threads.
  bool ReadAt(std::uint64_t offset, std::uint64_t length, char* out) const;

 private:
  bool open_ = false;
  int fd_ = -1;
  void* mapping_ = nullptr;
};

// Bytes held elsewhere in memory (a decompressed chunk), which must outlive it.
using MemoryRecordSource = RecordSource;

// The records of one chunk after decompression: bytes of its own, or for an uncompressed
// chunk a view of the mapped file (which must outlive it).
class ChunkBytes {
 public:
  std::string_view view() const { return view_; }
  void Borrow(std::string_view bytes) {
    owned_.reset();
    view_ = bytes;
  }
  // `size` bytes of its own, not initialised (the decompressor fills them), followed by
  // `spare` bytes that a decompressor may use as room to write into but that are no part of
  // the view.
  char* Allocate(std::size_t size, std::size_t spare = 0) {
    owned_.reset(new char[size + spare]);
    view_ = std::string_view(owned_.get(), size);
    return owned_.get();
  }

 private:
  std::unique_ptr<char[]> owned_;
  std::string_view view_;
};

// One record's header fields and where its data lies.
struct BagRecordHeader {
  std::uint64_t offset = 0;  // Where the record starts.
  int op = -1;               // The "op" field, or -1 when absent.
  std::map<std::string, std::string> fields;
  std::uint64_t data_offset = 0;  // Where its data starts.
  std::uint32_t data_len = 0;

  std::uint64_t end() const { return data_offset + data_len; }
  bool has(const std::string& name) const { return fields.count(name) != 0; }
  // The field as an unsigned little-endian integer of 4 or 8 bytes; false when absent or of
  // another width.
  bool GetU32(const std::string& name, std::uint32_t* value) const;
  bool GetU64(const std::string& name, std::uint64_t* value) const;
  // A ROS time field (uint32 sec, uint32 nsec) in nanoseconds.
  bool GetTimeNs(const std::string& name, std::int64_t* value_ns) const;
  // A text field ("" when absent).
  std::string GetString(const std::string& name) const;
};

// How reading one record went.
enum class RecordRead {
  kOk,
  kEnd,        // `offset` is exactly the end of the source: no record there.
  kTruncated,  // The source ends inside the record.
  kCorrupt,    // The bytes cannot be a record (a field without '=', a field past the header).
};

// Reads the record header at `offset`. With kTruncated or kCorrupt, `why` says what was wrong.
// The data is not read; a record whose data runs past the end is kTruncated.
RecordRead ReadBagRecordHeader(const RecordSource& source, std::uint64_t offset, BagRecordHeader* header,
                               std::string* why);

// The data of the message data record (op 0x02) at `offset`, without parsing its header into
// fields: what a reader that knows from the index where every message lies needs per message.
// False when no whole message data record starts there.
bool ViewMessageData(const RecordSource& source, std::uint64_t offset, std::string_view* data);

// Parses a block in header format (a connection record's data is one) into fields; false when
// it is malformed.
bool ParseHeaderFields(std::string_view block, std::map<std::string, std::string>* fields);

// Decompresses one chunk's data ("none", "lz4" or "bz2") into `out` of exactly
// `uncompressed_size` bytes ("none" borrows `data`). False with `why` when the compression is
// unknown or the data is corrupt, an lz4 frame's content checksum included.
bool DecompressChunk(const std::string& compression, std::string_view data, std::uint32_t uncompressed_size,
                     ChunkBytes* out, std::string* why);

}  // namespace pccbf::replay::internal
