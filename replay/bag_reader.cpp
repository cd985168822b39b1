#include "replay/bag_reader.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>

#include "common/error.hpp"
#include "replay/bag_file.hpp"
#include "replay/internal/bag_index.hpp"

namespace pccbf::replay {

struct BagReader::Impl {
  std::string path;
  std::unique_ptr<internal::FileRecordSource> file;
  internal::BagIndex index;
  TimeNs begin_ns = 0;
  TimeNs end_ns = 0;
  std::vector<BagTopicType> topics;
  std::vector<BagDamage> damage;  // The index's, then chunks found unreadable while streaming.
};

namespace {

using internal::BagChunk;
using internal::BagConnection;
using internal::BagIndexEntry;

// One connection's entries still to come, as rosbag::View's ViewIterHelper.
struct Cursor {
  const BagIndexEntry* next;
  const BagIndexEntry* end;
  const BagConnection* connection;
};

// rosbag::View's order: cursors sorted by their next time, latest first, the earliest taken
// from the back and the vector re-sorted with std::sort after each message. Ties between
// connections therefore fall exactly as they do in rosbag, which the tests compare against.
bool LaterFirst(const Cursor& a, const Cursor& b) { return a.next->time_ns > b.next->time_ns; }

// Streams the messages of the index in time order, decompressing each chunk once and
// dropping it when the last message it holds has been read.
class IndexSource final : public MessageSource {
 public:
  // Borrows the file and the index; appends chunks that do not decompress to `damage`.
  IndexSource(const internal::FileRecordSource& file, const internal::BagIndex& index,
              std::vector<BagDamage>* damage, const std::vector<std::string>& topics, TimeNs begin_ns,
              TimeNs end_ns)
      : file_(file), index_(index), damage_(*damage), remaining_(index.chunks.size(), 0) {
    const TimeNs last = end_ns == 0 ? std::numeric_limits<TimeNs>::max() : end_ns;
    const auto earlier = [](const BagIndexEntry& entry, TimeNs time) { return entry.time_ns < time; };
    const auto later = [](TimeNs time, const BagIndexEntry& entry) { return time < entry.time_ns; };
    for (const auto& [id, connection] : index.connections) {
      if (!topics.empty() && std::find(topics.begin(), topics.end(), connection.topic) == topics.end()) continue;
      const auto found = index.entries.find(id);
      if (found == index.entries.end()) continue;
      const std::vector<BagIndexEntry>& entries = found->second;
      const BagIndexEntry* first =
          entries.data() + (std::lower_bound(entries.begin(), entries.end(), begin_ns, earlier) - entries.begin());
      const BagIndexEntry* stop =
          entries.data() + (std::upper_bound(entries.begin(), entries.end(), last, later) - entries.begin());
      if (first >= stop) continue;
      for (const BagIndexEntry* entry = first; entry != stop; ++entry) ++remaining_[entry->chunk];
      cursors_.push_back({first, stop, &connection});
    }
    std::sort(cursors_.begin(), cursors_.end(), LaterFirst);
  }

  bool Next(RawMessage* message) override {
    while (!cursors_.empty()) {
      Cursor& cursor = cursors_.back();
      const BagIndexEntry entry = *cursor.next;
      const BagConnection& connection = *cursor.connection;
      if (++cursor.next == cursor.end) cursors_.pop_back();
      std::sort(cursors_.begin(), cursors_.end(), LaterFirst);
      const bool read = Read(entry, connection, message);
      if (--remaining_[entry.chunk] == 0) chunks_.erase(entry.chunk);
      if (read) return true;
    }
    return false;
  }

 private:
  bool Read(const BagIndexEntry& entry, const BagConnection& connection, RawMessage* message) {
    const std::string* records = ChunkRecords(entry.chunk);
    if (records == nullptr) return false;
    const internal::MemoryRecordSource source(*records);
    internal::BagRecordHeader header;
    std::string why;
    if (internal::ReadBagRecordHeader(source, entry.offset, &header, &why) != internal::RecordRead::kOk ||
        header.op != static_cast<int>(internal::BagOp::kMessageData)) {
      return false;
    }
    message->topic = connection.topic;
    message->receive_ns = entry.time_ns;
    message->type = connection.type;
    const auto data = records->begin() + static_cast<std::ptrdiff_t>(header.data_offset);
    message->bytes.assign(data, data + header.data_len);
    return true;
  }

  // The decompressed records of chunk `number`, or nullptr when it cannot be read (reported once).
  const std::string* ChunkRecords(std::uint32_t number) {
    const auto cached = chunks_.find(number);
    if (cached != chunks_.end()) return cached->second.empty() && failed_.count(number) ? nullptr : &cached->second;
    const BagChunk& chunk = index_.chunks[number];
    std::string data;
    std::string records;
    std::string why = "the chunk's data is cut";
    if (!file_.Read(chunk.data_offset, chunk.data_len, &data) ||
        !internal::DecompressChunk(chunk.compression, data, chunk.uncompressed_size, &records, &why)) {
      failed_.insert(number);
      chunks_.emplace(number, std::string());
      damage_.push_back({chunk.offset, chunk.start_ns, chunk.end_ns, why});
      return nullptr;
    }
    return &chunks_.emplace(number, std::move(records)).first->second;
  }

  const internal::FileRecordSource& file_;
  const internal::BagIndex& index_;
  std::vector<BagDamage>& damage_;
  std::vector<Cursor> cursors_;
  std::vector<std::uint32_t> remaining_;            // Messages still to read, per chunk.
  std::map<std::uint32_t, std::string> chunks_;     // Decompressed chunks in use.
  std::set<std::uint32_t> failed_;
};

}  // namespace

BagReader::BagReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // A bag whose index is cut, missing or damaged is read by walking its records.
  RequireReadableBag(path);
  impl_->file = std::make_unique<internal::FileRecordSource>(path);
  PCCBF_THROW_UNLESS(impl_->file->is_open(), kInput, path + ": cannot open the file for reading");
  impl_->index = internal::BuildBagIndex(*impl_->file);
  impl_->damage = impl_->index.damage;

  std::map<std::string, std::string> type_by_topic;
  bool any = false;
  for (const auto& [id, entries] : impl_->index.entries) {
    if (entries.empty()) continue;
    const BagConnection& connection = impl_->index.connections.at(id);
    type_by_topic[connection.topic] = connection.type->datatype;
    impl_->begin_ns = any ? std::min(impl_->begin_ns, entries.front().time_ns) : entries.front().time_ns;
    impl_->end_ns = any ? std::max(impl_->end_ns, entries.back().time_ns) : entries.back().time_ns;
    any = true;
  }
  for (const auto& [name, datatype] : type_by_topic) impl_->topics.push_back({name, datatype});
}

BagReader::~BagReader() = default;
BagReader::BagReader(BagReader&&) noexcept = default;
BagReader& BagReader::operator=(BagReader&&) noexcept = default;

const std::string& BagReader::path() const { return impl_->path; }
TimeNs BagReader::begin_ns() const { return impl_->begin_ns; }
TimeNs BagReader::end_ns() const { return impl_->end_ns; }
const std::vector<BagTopicType>& BagReader::topics() const { return impl_->topics; }
bool BagReader::indexed() const { return impl_->index.from_index_section; }
const std::vector<BagDamage>& BagReader::damage() const { return impl_->damage; }

std::unique_ptr<MessageSource> BagReader::Messages(const std::vector<std::string>& topics, TimeNs begin_ns,
                                                   TimeNs end_ns) const {
  return std::make_unique<IndexSource>(*impl_->file, impl_->index, &impl_->damage, topics, begin_ns, end_ns);
}

}  // namespace pccbf::replay
