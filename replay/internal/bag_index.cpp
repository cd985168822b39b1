#include "replay/internal/bag_index.hpp"

#include <algorithm>
#include <cstring>

#include "replay/decode_result.hpp"

namespace pccbf::replay::internal {
namespace {

// The pages a fault on a mapped file maps around the faulting address (Linux's
// fault_around_bytes, 64 KiB by default).
constexpr std::uint64_t kFaultAroundBytes = 64 * 1024;

std::uint32_t LoadU32(const char* bytes) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes, 4);  // The format is little-endian, as is every target we build for.
  return value;
}

TimeNs LoadTimeNs(const char* bytes) { return static_cast<TimeNs>(LoadU32(bytes)) * 1000000000 + LoadU32(bytes + 4); }

// Adds the connection record `header` (its data read from `source`); false when malformed.
bool AddConnection(const RecordSource& source, const BagRecordHeader& header, BagIndex* index) {
  std::uint32_t id = 0;
  std::string_view data;
  std::map<std::string, std::string> fields;
  if (!header.GetU32("conn", &id) || !source.View(header.data_offset, header.data_len, &data) ||
      !ParseHeaderFields(data, &fields)) {
    return false;
  }
  if (index->connections.count(id) != 0) return true;  // Repeated in every chunk that uses it.
  BagConnection connection;
  connection.id = id;
  connection.topic = header.GetString("topic");
  connection.type = std::make_shared<const ConnectionType>(
      ConnectionType{fields["type"], fields["md5sum"], fields["message_definition"]});
  index->connections.emplace(id, std::move(connection));
  return true;
}

// Reads the index data records that follow a chunk (one per connection in it) into the
// entries; false when one is missing or malformed.
bool ReadChunkIndexRecords(const RecordSource& file, std::uint64_t offset, std::size_t num_records, std::uint32_t chunk,
                           BagIndex* index) {
  std::string why;
  std::string_view data;
  for (std::size_t i = 0; i < num_records; ++i) {
    BagRecordHeader header;
    if (ReadBagRecordHeader(file, offset, &header, &why) != RecordRead::kOk ||
        header.op != static_cast<int>(BagOp::kIndexData)) {
      return false;
    }
    std::uint32_t connection = 0;
    std::uint32_t count = 0;
    if (!header.GetU32("conn", &connection) || !header.GetU32("count", &count) ||
        header.data_len != static_cast<std::uint64_t>(count) * 12 ||
        !file.View(header.data_offset, header.data_len, &data)) {
      return false;
    }
    std::vector<BagIndexEntry>& entries = index->entries[connection];
    for (std::uint32_t k = 0; k < count; ++k) {
      const char* entry = data.data() + 12 * k;
      entries.push_back({LoadTimeNs(entry), chunk, LoadU32(entry + 8)});
    }
    offset = header.end();
  }
  return true;
}

// The chunk record at `offset` (header only); false when it is not a whole chunk record.
bool ReadChunkHeader(const RecordSource& file, std::uint64_t offset, BagChunk* chunk, BagRecordHeader* header) {
  std::string why;
  if (ReadBagRecordHeader(file, offset, header, &why) != RecordRead::kOk ||
      header->op != static_cast<int>(BagOp::kChunk) || !header->GetU32("size", &chunk->uncompressed_size)) {
    return false;
  }
  chunk->offset = offset;
  chunk->compression = header->GetString("compression");
  chunk->data_offset = header->data_offset;
  chunk->data_len = header->data_len;
  return true;
}

// Drops the entries of chunk `number`, the last chunk read: its index records were not whole.
void DropEntriesOfChunk(std::uint32_t number, BagIndex* index) {
  for (auto& [connection, entries] : index->entries) {
    while (!entries.empty() && entries.back().chunk == number) entries.pop_back();
  }
}

// The index section: connection records, then chunk info records, each chunk's index records
// after its data. A chunk whose record header or index records are damaged is skipped and
// listed, dated by its chunk info; the rest of the index stands. False (and `index` to be
// discarded) when the section itself is missing or malformed.
bool ReadIndexSection(const RecordSource& file, const BagRecordHeader& bag_header, BagIndex* index) {
  std::uint64_t index_pos = 0;
  std::uint32_t num_connections = 0;
  std::uint32_t num_chunks = 0;
  if (!bag_header.GetU64("index_pos", &index_pos) || !bag_header.GetU32("conn_count", &num_connections) ||
      !bag_header.GetU32("chunk_count", &num_chunks) || index_pos == 0) {
    return false;
  }
  std::string why;
  std::uint64_t offset = index_pos;
  for (std::uint32_t i = 0; i < num_connections; ++i) {
    BagRecordHeader header;
    if (ReadBagRecordHeader(file, offset, &header, &why) != RecordRead::kOk ||
        header.op != static_cast<int>(BagOp::kConnection) || !AddConnection(file, header, index)) {
      return false;
    }
    offset = header.end();
  }
  for (std::uint32_t i = 0; i < num_chunks; ++i) {
    BagRecordHeader info;
    std::uint64_t chunk_pos = 0;
    std::uint32_t count = 0;
    BagChunk chunk;
    if (ReadBagRecordHeader(file, offset, &info, &why) != RecordRead::kOk ||
        info.op != static_cast<int>(BagOp::kChunkInfo) || !info.GetU64("chunk_pos", &chunk_pos) ||
        !info.GetTimeNs("start_time", &chunk.start_ns) || !info.GetTimeNs("end_time", &chunk.end_ns) ||
        !info.GetU32("count", &count)) {
      return false;
    }
    offset = info.end();
    chunk.start_ns = std::min(chunk.start_ns, chunk.end_ns);
    const auto number = static_cast<std::uint32_t>(index->chunks.size());
    BagRecordHeader chunk_header;
    const bool read = ReadChunkHeader(file, chunk_pos, &chunk, &chunk_header) &&
                      ReadChunkIndexRecords(file, chunk_header.end(), count, number, index);
    // Each of the two reads maps the pages around it (the kernel's fault-around); dropped now,
    // they would otherwise add up to some 128 KB per chunk, a resident size growing with the bag.
    // The index records follow the chunk: 12 bytes per message, a header per connection.
    const std::uint64_t index_end =
        std::max(chunk_header.end(), chunk_pos) + 12 * std::uint64_t{count} + 128 * std::uint64_t{num_connections};
    const std::uint64_t first = chunk_pos > kFaultAroundBytes ? chunk_pos - kFaultAroundBytes : 0;
    file.Forget(first, index_end + kFaultAroundBytes - first);
    if (!read) {
      DropEntriesOfChunk(number, index);
      index->damage.push_back(
          {chunk_pos, chunk.start_ns, chunk.end_ns, "a chunk whose record header or index records cannot be read"});
      continue;
    }
    index->chunks.push_back(chunk);
  }
  index->from_index_section = true;
  return true;
}

// Walks the records of one decompressed chunk, adding its connections and messages.
void WalkChunk(std::string_view records, std::uint32_t chunk_number, BagIndex* index) {
  const MemoryRecordSource source(records);
  BagChunk& chunk = index->chunks[chunk_number];
  chunk.start_ns = -1;
  std::uint64_t offset = 0;
  std::string why;
  while (true) {
    BagRecordHeader header;
    if (ReadBagRecordHeader(source, offset, &header, &why) != RecordRead::kOk) break;
    if (header.op == static_cast<int>(BagOp::kConnection)) {
      AddConnection(source, header, index);
    } else if (header.op == static_cast<int>(BagOp::kMessageData)) {
      std::uint32_t connection = 0;
      TimeNs time_ns = 0;
      if (header.GetU32("conn", &connection) && header.GetTimeNs("time", &time_ns)) {
        index->entries[connection].push_back({time_ns, chunk_number, static_cast<std::uint32_t>(offset)});
        chunk.start_ns = chunk.start_ns < 0 ? time_ns : std::min(chunk.start_ns, time_ns);
        chunk.end_ns = std::max(chunk.end_ns, time_ns);
      }
    }
    offset = header.end();
  }
  if (chunk.start_ns < 0) chunk.start_ns = 0;
}

// The receive-time span of the index data records from `offset` on (the ones a recorder writes
// after each chunk); false when there are none. It still dates a chunk that does not decompress.
bool IndexedTimeSpan(const RecordSource& file, std::uint64_t offset, TimeNs* start_ns, TimeNs* end_ns) {
  bool any = false;
  std::string why;
  std::string_view data;
  BagRecordHeader header;
  while (ReadBagRecordHeader(file, offset, &header, &why) == RecordRead::kOk &&
         header.op == static_cast<int>(BagOp::kIndexData) && header.data_len % 12 == 0 &&
         file.View(header.data_offset, header.data_len, &data)) {
    for (std::size_t k = 0; k < data.size(); k += 12) {
      const TimeNs time_ns = LoadTimeNs(data.data() + k);
      *start_ns = any ? std::min(*start_ns, time_ns) : time_ns;
      *end_ns = any ? std::max(*end_ns, time_ns) : time_ns;
      any = true;
    }
    offset = header.end();
  }
  return any;
}

// What a cut end leaves readable, for its damage line: where the whole chunks' messages end.
std::string WholeChunksEnd(const BagIndex& index) {
  TimeNs end_ns = -1;
  for (const auto& [connection, entries] : index.entries) {
    for (const BagIndexEntry& entry : entries) end_ns = std::max(end_ns, entry.time_ns);
  }
  return end_ns < 0 ? "; no whole chunk comes before it"
                    : "; the messages of the whole chunks before it end at " + FormatTimeS(end_ns) + " s";
}

// Where the first chunk record after `from` starts: a record header that holds the field
// op=0x05 and parses as a chunk's (a size and a compression). False when there is none.
bool FindNextChunk(const RecordSource& file, std::uint64_t from, std::uint64_t* found) {
  static const std::string kChunkOp("\x04\x00\x00\x00op=\x05", 8);
  // The op field may come anywhere in the header, so starts up to this far before it are tried.
  constexpr std::uint64_t kMaxFieldsBefore = 512;
  std::string_view bytes;
  if (!file.View(0, file.size(), &bytes)) return false;
  std::string why;
  BagRecordHeader header;
  for (std::size_t op = bytes.find(kChunkOp, from); op != std::string_view::npos; op = bytes.find(kChunkOp, op + 1)) {
    const std::uint64_t lowest = std::max<std::uint64_t>(from, op >= kMaxFieldsBefore ? op - kMaxFieldsBefore : 0);
    for (std::uint64_t start = op - 4; start + 1 > lowest && start < op; --start) {
      std::uint32_t size = 0;
      if (ReadBagRecordHeader(file, start, &header, &why) == RecordRead::kOk &&
          header.op == static_cast<int>(BagOp::kChunk) && header.data_offset > op && header.GetU32("size", &size) &&
          header.has("compression")) {
        *found = start;
        return true;
      }
    }
  }
  return false;
}

// Builds the index by walking every record from the end of the bag header, as `rosbag
// reindex` does: whole chunks are kept, a chunk that does not decompress is skipped, a record
// that cannot be parsed is skipped up to the next chunk record found after it, and the walk
// ends at the end of the file, a cut, or a chunk the recorder never finished.
void WalkRecords(const RecordSource& file, std::uint64_t offset, BagIndex* index) {
  std::string why;
  std::string_view data;
  ChunkBytes records;
  while (true) {
    BagRecordHeader header;
    const RecordRead read = ReadBagRecordHeader(file, offset, &header, &why);
    if (read == RecordRead::kEnd) return;
    std::uint64_t next_chunk = 0;
    if (read != RecordRead::kOk && FindNextChunk(file, offset + 1, &next_chunk)) {
      index->damage.push_back({offset, -1, -1,
                               why + "; skipped " + std::to_string(next_chunk - offset) +
                                   " bytes to the next chunk record, at byte " + std::to_string(next_chunk)});
      offset = next_chunk;
      continue;
    }
    if (read != RecordRead::kOk) {
      index->damage.push_back({offset, -1, -1, why + "; the rest of the file is unreadable" + WholeChunksEnd(*index)});
      return;
    }
    if (header.op == static_cast<int>(BagOp::kConnection)) {
      AddConnection(file, header, index);
    } else if (header.op == static_cast<int>(BagOp::kChunk)) {
      BagChunk chunk;
      ReadChunkHeader(file, offset, &chunk, &header);
      // A recorder that crashed inside a chunk leaves its sizes at 0: nothing more is whole.
      if (chunk.uncompressed_size == 0 && chunk.data_len == 0) {
        index->damage.push_back({offset, -1, -1,
                                 "an unfinished chunk (the recording stopped inside it); the rest of the file is "
                                 "unreadable" +
                                     WholeChunksEnd(*index)});
        return;
      }
      const std::uint32_t number = static_cast<std::uint32_t>(index->chunks.size());
      index->chunks.push_back(chunk);
      if (file.View(chunk.data_offset, chunk.data_len, &data) &&
          DecompressChunk(chunk.compression, data, chunk.uncompressed_size, &records, &why)) {
        WalkChunk(records.view(), number, index);
      } else {
        BagChunk& lost = index->chunks.back();
        const bool dated = IndexedTimeSpan(file, header.end(), &lost.start_ns, &lost.end_ns);
        index->damage.push_back({offset, dated ? lost.start_ns : -1, dated ? lost.end_ns : -1, why});
      }
    }
    offset = header.end();
  }
}

}  // namespace

BagIndex BuildBagIndex(const RecordSource& file) {
  BagIndex index;
  std::string why;
  BagRecordHeader bag_header;
  if (ReadBagRecordHeader(file, kBagMagicSize, &bag_header, &why) != RecordRead::kOk) {
    index.damage.push_back({kBagMagicSize, -1, -1, why});
    return index;
  }
  if (!ReadIndexSection(file, bag_header, &index)) {
    index = BagIndex();
    WalkRecords(file, bag_header.end(), &index);
  }
  for (auto& [connection, entries] : index.entries) {
    // Stable: ties keep file order, as rosbag's multiset keeps insertion order.
    std::stable_sort(entries.begin(), entries.end(),
                     [](const BagIndexEntry& a, const BagIndexEntry& b) { return a.time_ns < b.time_ns; });
  }
  // Entries of connections without a connection record cannot be typed; rosbag drops them too.
  for (auto it = index.entries.begin(); it != index.entries.end();) {
    it = index.connections.count(it->first) != 0 ? std::next(it) : index.entries.erase(it);
  }
  return index;
}

}  // namespace pccbf::replay::internal
