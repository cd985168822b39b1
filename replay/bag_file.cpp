#include "replay/bag_file.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <system_error>

#include "common/error.hpp"
#include "replay/internal/bag_records.hpp"

namespace pccbf::replay {
namespace {

namespace fs = std::filesystem;
using internal::BagOp;
using internal::BagRecordHeader;
using internal::FileRecordSource;
using internal::MemoryRecordSource;
using internal::ReadBagRecordHeader;
using internal::RecordRead;
using internal::RecordSource;

// A chunk that says it decompresses to more than this is read as corrupt, not allocated.
constexpr std::uint32_t kMaxChunkBytes = 1u << 30;

bool IsOp(const BagRecordHeader& header, BagOp op) { return header.op == static_cast<int>(op); }

std::string Plural(std::uint64_t count, const std::string& noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

std::string ReindexAdvice(const std::string& path) {
  return "`pccbf replay` reads them as they are; run `rosbag reindex " + path + "` for other tools";
}

// The checks that need no bag parsing: the path exists, is a regular file, is not empty.
Status CheckPath(const std::string& path, std::uint64_t* size_bytes) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) {
    return {StatusCode::kNotFound, path + ": no such file; check the path"};
  }
  if (fs::is_directory(status)) {
    return {StatusCode::kNotAFile, path + ": is a folder, not a bag file; give the path of a .bag file"};
  }
  if (!fs::is_regular_file(status)) {
    return {StatusCode::kNotAFile, path + ": is not a regular file; give the path of a .bag file"};
  }
  *size_bytes = fs::file_size(path, error);
  if (error) return {StatusCode::kNotFound, path + ": cannot be read (" + error.message() + ")"};
  if (*size_bytes == 0) {
    return {StatusCode::kEmpty,
            path + ": the file is empty (0 bytes) and holds no bag; copy the recording again"};
  }
  return Status::Ok();
}

// Reads the magic line and the bag header record that follows it.
Status ReadPreamble(const RecordSource& file, const std::string& path, std::string* version,
                    BagRecordHeader* bag_header) {
  std::string magic;
  const std::uint64_t magic_size = std::min<std::uint64_t>(internal::kBagMagicSize, file.size());
  if (!file.Read(0, magic_size, &magic)) {
    return {StatusCode::kNotFound, path + ": cannot be read; check its permissions"};
  }
  const std::string expected(internal::kBagMagic);
  const std::string prefix = "#ROSBAG V";
  if (magic.size() < expected.size() && expected.compare(0, magic.size(), magic) == 0) {
    return {StatusCode::kTruncated, path + ": truncated: the file ends inside the bag's first line (" +
                                        Plural(magic.size(), "byte") +
                                        "); it holds no messages, copy the recording again"};
  }
  if (magic.compare(0, prefix.size(), prefix) == 0 && magic != expected) {
    std::string found = magic.substr(prefix.size());
    const std::size_t newline = found.find('\n');
    if (newline != std::string::npos) found.resize(newline);
    *version = found;
    return {StatusCode::kUnsupported,
            path + ": ROS bag version " + found + " is not supported (only 2.0); convert it with "
                   "`rosbag fix` or rewrite it with `rosbag filter " + path + " OUT.bag True`"};
  }
  if (magic != expected) {
    return {StatusCode::kNotABag, path + ": not a ROS bag (it does not start with \"#ROSBAG V2.0\"); "
                                         "give a ROS 1 bag file"};
  }
  *version = "2.0";
  std::string why;
  const RecordRead read = ReadBagRecordHeader(file, internal::kBagMagicSize, bag_header, &why);
  if (read == RecordRead::kEnd || read == RecordRead::kTruncated) {
    return {StatusCode::kTruncated, path + ": truncated: the file ends inside the bag header (" +
                                        Plural(file.size(), "byte") +
                                        "); it holds no messages, copy the recording again"};
  }
  std::uint64_t index_pos = 0;
  std::uint32_t count = 0;
  if (read == RecordRead::kCorrupt || !IsOp(*bag_header, BagOp::kBagHeader) ||
      !bag_header->GetU64("index_pos", &index_pos) || !bag_header->GetU32("conn_count", &count) ||
      !bag_header->GetU32("chunk_count", &count)) {
    return {StatusCode::kCorrupt,
            path + ": corrupt: the bag header after the first line cannot be parsed; the file "
                   "is damaged, copy the recording again"};
  }
  return Status::Ok();
}

// Counts the connection and message records inside one decompressed chunk; false with `why`
// when a record inside it is cut or malformed.
bool CountChunkRecords(std::string_view bytes, std::set<std::uint32_t>* connections,
                       std::uint64_t* num_messages, std::string* why) {
  const MemoryRecordSource chunk(bytes);
  std::uint64_t offset = 0;
  BagRecordHeader record;
  while (true) {
    const RecordRead read = ReadBagRecordHeader(chunk, offset, &record, why);
    if (read == RecordRead::kEnd) return true;
    if (read != RecordRead::kOk) return false;
    std::uint32_t id = 0;
    if (IsOp(record, BagOp::kConnection) && record.GetU32("conn", &id)) connections->insert(id);
    if (IsOp(record, BagOp::kMessageData)) ++*num_messages;
    offset = record.end();
  }
}

// Reads a chunk record's data and decompresses it into `bytes`.
bool ReadChunk(const RecordSource& file, const BagRecordHeader& chunk, internal::ChunkBytes* bytes,
               std::string* why) {
  std::uint32_t size = 0;
  if (!chunk.GetU32("size", &size) || !chunk.has("compression") || size > kMaxChunkBytes) {
    *why = "a chunk header without a valid size or compression at byte " + std::to_string(chunk.offset);
    return false;
  }
  std::string_view stored;
  if (!file.View(chunk.data_offset, chunk.data_len, &stored)) {
    *why = "the file ends inside the chunk at byte " + std::to_string(chunk.offset);
    return false;
  }
  return internal::DecompressChunk(chunk.GetString("compression"), stored, size, bytes, why);
}

BagRecordScan WalkRecords(const RecordSource& file, std::uint64_t offset) {
  BagRecordScan scan;
  std::set<std::uint32_t> connections;
  BagRecordHeader record;
  internal::ChunkBytes bytes;
  while (true) {
    scan.end_offset_bytes = offset;
    const RecordRead read = ReadBagRecordHeader(file, offset, &record, &scan.stop_reason);
    if (read == RecordRead::kEnd) {
      scan.reached_end = true;
      break;
    }
    if (read != RecordRead::kOk) break;
    std::uint32_t id = 0;
    if (IsOp(record, BagOp::kChunk)) {
      if (record.data_len == 0) {
        scan.stop_reason = "an unterminated chunk at byte " + std::to_string(offset) +
                           " (the recording stopped inside it)";
        break;
      }
      std::uint64_t num_messages = 0;
      if (!ReadChunk(file, record, &bytes, &scan.stop_reason) ||
          !CountChunkRecords(bytes.view(), &connections, &num_messages, &scan.stop_reason)) {
        break;
      }
      scan.num_messages += num_messages;
      ++scan.num_chunks;
    } else if (IsOp(record, BagOp::kConnection) && record.GetU32("conn", &id)) {
      connections.insert(id);
    }
    offset = record.end();
  }
  if (scan.reached_end) scan.stop_reason.clear();
  scan.num_connections = connections.size();
  return scan;
}

// The one-line message for a bag whose index cannot be used, with what a walk still reads.
Status NoIndexStatus(StatusCode code, const std::string& path, const std::string& what,
                     const BagRecordScan& scan) {
  const std::string readable = Plural(scan.num_messages, "message") + " (in " +
                               Plural(scan.num_chunks, "complete chunk") + ")" +
                               (scan.num_messages == 1 ? " is" : " are") + " still readable";
  return {code, path + ": " + what + "; " + readable + "; " + ReindexAdvice(path)};
}

// A connection record whose data is a well-formed header with the type and MD5 rosbag reads.
bool IsValidConnection(const RecordSource& file, const BagRecordHeader& record) {
  std::uint32_t id = 0;
  std::string data;
  std::map<std::string, std::string> fields;
  return record.GetU32("conn", &id) && record.has("topic") &&
         file.Read(record.data_offset, record.data_len, &data) && internal::ParseHeaderFields(data, &fields) &&
         fields.count("type") != 0 && fields.count("md5sum") != 0;
}

// A chunk info record: version 1, its times, and `count` (connection, count) pairs as data.
bool IsValidChunkInfo(const BagRecordHeader& record, std::uint64_t* chunk_pos, std::uint32_t* num_indexes) {
  std::uint32_t version = 0;
  std::int64_t time_ns = 0;
  return record.GetU32("ver", &version) && version == 1 && record.GetU64("chunk_pos", chunk_pos) &&
         record.GetTimeNs("start_time", &time_ns) && record.GetTimeNs("end_time", &time_ns) &&
         record.GetU32("count", num_indexes) && record.data_len == std::uint64_t{*num_indexes} * 8;
}

// The chunk at `chunk_pos` and the `num_indexes` index data records after it, all before the
// index section, as rosbag reads them when it opens the bag.
bool IsValidChunk(const RecordSource& file, std::uint64_t chunk_pos, std::uint32_t num_indexes,
                  std::uint64_t index_pos, BagChunkSummary* summary) {
  BagRecordHeader record;
  std::string why;
  std::uint32_t size = 0;
  if (chunk_pos >= index_pos || ReadBagRecordHeader(file, chunk_pos, &record, &why) != RecordRead::kOk ||
      !IsOp(record, BagOp::kChunk) || record.end() > index_pos || !record.GetU32("size", &size) ||
      !record.has("compression")) {
    return false;
  }
  *summary = {chunk_pos, record.GetString("compression"), size, record.data_len};
  std::uint64_t offset = record.end();
  for (std::uint32_t i = 0; i < num_indexes; ++i) {
    std::uint32_t version = 0, id = 0, count = 0;
    if (ReadBagRecordHeader(file, offset, &record, &why) != RecordRead::kOk ||
        !IsOp(record, BagOp::kIndexData) || record.end() > index_pos || !record.GetU32("ver", &version) ||
        version != 1 || !record.GetU32("conn", &id) || !record.GetU32("count", &count) ||
        record.data_len != std::uint64_t{count} * 12) {
      return false;
    }
    offset = record.end();
  }
  return true;
}

// Walks the index section at `index_pos`: connection and chunk info records to the end of the
// file, then each chunk's header and index data. Fills check->chunks; a Status on the first
// problem, so that rosbag only ever opens a bag whose index it can read.
Status ReadIndex(const RecordSource& file, BagFileCheck* check) {
  const std::string cut = "truncated: the file ends inside its index";
  std::uint64_t offset = check->index_pos_bytes;
  std::uint32_t num_connections = 0;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> chunk_infos;  // Position, index records.
  BagRecordHeader record;
  std::string why;
  while (true) {
    const RecordRead read = ReadBagRecordHeader(file, offset, &record, &why);
    if (read == RecordRead::kEnd) break;
    if (read == RecordRead::kTruncated) return {StatusCode::kTruncated, cut};
    std::uint64_t chunk_pos = 0;
    std::uint32_t num_indexes = 0;
    if (read == RecordRead::kOk && IsOp(record, BagOp::kConnection) && IsValidConnection(file, record)) {
      ++num_connections;
    } else if (read == RecordRead::kOk && IsOp(record, BagOp::kChunkInfo) &&
               IsValidChunkInfo(record, &chunk_pos, &num_indexes)) {
      chunk_infos.emplace_back(chunk_pos, num_indexes);
    } else {
      return {StatusCode::kCorrupt, "corrupt: the record in its index at byte " + std::to_string(offset) +
                                        " is not a valid connection or chunk info"};
    }
    offset = record.end();
  }
  if (num_connections < check->num_connections || chunk_infos.size() < check->num_chunks) {
    return {StatusCode::kTruncated, cut};
  }
  for (const auto& [chunk_pos, num_indexes] : chunk_infos) {
    BagChunkSummary summary;
    if (!IsValidChunk(file, chunk_pos, num_indexes, check->index_pos_bytes, &summary)) {
      return {StatusCode::kCorrupt, "corrupt: the chunk its index points at (byte " + std::to_string(chunk_pos) +
                                        ") or that chunk's index data is damaged"};
    }
    check->chunks.push_back(summary);
  }
  return Status::Ok();
}

// CheckPath, then opens the file and reads the magic line and the bag header.
Status OpenBagFile(const std::string& path, std::uint64_t* size_bytes, std::unique_ptr<FileRecordSource>* file,
                   std::string* version, BagRecordHeader* bag_header) {
  const Status status = CheckPath(path, size_bytes);
  if (!status.ok()) return status;
  *file = std::make_unique<FileRecordSource>(path);
  if (!(*file)->is_open()) return {StatusCode::kNotFound, path + ": cannot be opened; check its permissions"};
  return ReadPreamble(**file, path, version, bag_header);
}

}  // namespace

void RequireReadableBag(const std::string& path) {
  // CheckBagFile fails without walking the records exactly when this fails; past the bag
  // header, every problem leaves records that BagReader walks.
  std::uint64_t size_bytes = 0;
  std::unique_ptr<FileRecordSource> file;
  std::string version;
  BagRecordHeader bag_header;
  const Status status = OpenBagFile(path, &size_bytes, &file, &version, &bag_header);
  if (!status.ok()) ThrowInputError(status.message());
}

Status ScanBagRecords(const std::string& path, BagRecordScan* scan) {
  *scan = BagRecordScan();
  std::uint64_t size_bytes = 0;
  std::unique_ptr<FileRecordSource> file;
  std::string version;
  BagRecordHeader bag_header;
  const Status status = OpenBagFile(path, &size_bytes, &file, &version, &bag_header);
  if (!status.ok()) return status;
  *scan = WalkRecords(*file, bag_header.end());
  return Status::Ok();
}

Status CheckBagFile(const std::string& path, BagFileCheck* check) {
  *check = BagFileCheck();
  check->path = path;
  std::unique_ptr<FileRecordSource> opened;
  BagRecordHeader bag_header;
  Status status = OpenBagFile(path, &check->size_bytes, &opened, &check->version, &bag_header);
  if (!status.ok()) return status;
  const FileRecordSource& file = *opened;
  (void)bag_header.GetU64("index_pos", &check->index_pos_bytes);
  (void)bag_header.GetU32("conn_count", &check->num_connections);
  (void)bag_header.GetU32("chunk_count", &check->num_chunks);

  const std::uint64_t index_pos = check->index_pos_bytes;
  const auto scan_and_report = [&](StatusCode code, const std::string& what) {
    check->scanned = true;
    check->scan = WalkRecords(file, bag_header.end());
    return NoIndexStatus(code, path, what, check->scan);
  };
  if (index_pos == 0) {
    return scan_and_report(StatusCode::kUnindexed,
                           "unindexed bag (its index was never written: the recording did not close)");
  }
  if (index_pos > file.size()) {
    return scan_and_report(StatusCode::kTruncated,
                           "truncated: the file ends at byte " + std::to_string(file.size()) +
                               ", before its index at byte " + std::to_string(index_pos));
  }
  if (index_pos < bag_header.end()) {
    return scan_and_report(StatusCode::kCorrupt, "corrupt: the bag header points at byte " +
                                                     std::to_string(index_pos) + " for its index");
  }
  status = ReadIndex(file, check);
  if (!status.ok()) {
    check->chunks.clear();
    return scan_and_report(status.code(), status.message());
  }
  check->indexed = true;
  return Status::Ok();
}

}  // namespace pccbf::replay
