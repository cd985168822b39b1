#include "replay/bag_reader.hpp"

#include <algorithm>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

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

// A chunk's decompressed records, made by the read-ahead thread (or on demand).
struct ChunkSlot {
  std::uint32_t chunk = 0;
  internal::ChunkBytes records;
  bool ready = false;
  bool failed = false;
  bool reported = false;  // Touched by the reader only.
  std::string why;
};

// Streams the messages of the index in time order. The order is worked out at construction
// (cheap: the index alone); chunks are then decompressed in the order the messages first need
// them, by a second thread that stays at most kReadAhead chunks ahead, and dropped after their
// last message. Which bytes come out depends only on the file, never on the thread's timing.
class IndexSource final : public MessageSource {
 public:
  static constexpr std::size_t kReadAhead = 4;

  // Borrows the file and the index; appends chunks that do not decompress to `damage`.
  IndexSource(const internal::FileRecordSource& file, const internal::BagIndex& index,
              std::vector<BagDamage>* damage, const std::vector<std::string>& topics, TimeNs begin_ns,
              TimeNs end_ns, bool read_ahead)
      : file_(file), index_(index), damage_(*damage), remaining_(index.chunks.size(), 0),
        slot_of_chunk_(index.chunks.size(), kNoSlot) {
    MergeOrder(topics, begin_ns, end_ns);
    for (const Pending& pending : order_) {
      ++remaining_[pending.entry->chunk];
      if (slot_of_chunk_[pending.entry->chunk] == kNoSlot) {
        slot_of_chunk_[pending.entry->chunk] = slots_.size();
        slots_.emplace_back();
        slots_.back().chunk = pending.entry->chunk;
      }
    }
    if (read_ahead && slots_.size() > 1) worker_ = std::thread([this] { ReadAhead(); });
  }

  ~IndexSource() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

  bool Next(RawMessage* message) override {
    while (next_ < order_.size()) {
      const Pending pending = order_[next_++];
      const std::size_t slot = slot_of_chunk_[pending.entry->chunk];
      const bool read = Read(*pending.entry, *pending.connection, Await(slot), message);
      if (--remaining_[pending.entry->chunk] == 0) Release(slot);
      if (read) return true;
    }
    return false;
  }

 private:
  static constexpr std::size_t kNoSlot = std::numeric_limits<std::size_t>::max();

  struct Pending {
    const BagIndexEntry* entry;
    const BagConnection* connection;
  };

  // One connection's entries still to come, as rosbag::View's ViewIterHelper.
  struct Cursor {
    const BagIndexEntry* next;
    const BagIndexEntry* end;
    const BagConnection* connection;
  };

  // rosbag::View's order: cursors sorted by their next time, latest first, the earliest taken
  // from the back and the vector re-sorted with std::sort after each message. Ties between
  // connections therefore fall exactly as they do in rosbag, which the tests compare against.
  static bool LaterFirst(const Cursor& a, const Cursor& b) { return a.next->time_ns > b.next->time_ns; }

  void MergeOrder(const std::vector<std::string>& topics, TimeNs begin_ns, TimeNs end_ns) {
    const TimeNs last = end_ns == 0 ? std::numeric_limits<TimeNs>::max() : end_ns;
    const auto earlier = [](const BagIndexEntry& entry, TimeNs time) { return entry.time_ns < time; };
    const auto later = [](TimeNs time, const BagIndexEntry& entry) { return time < entry.time_ns; };
    std::vector<Cursor> cursors;
    std::size_t count = 0;
    for (const auto& [id, connection] : index_.connections) {
      if (!topics.empty() && std::find(topics.begin(), topics.end(), connection.topic) == topics.end()) continue;
      const auto found = index_.entries.find(id);
      if (found == index_.entries.end()) continue;
      const std::vector<BagIndexEntry>& entries = found->second;
      const BagIndexEntry* first =
          entries.data() + (std::lower_bound(entries.begin(), entries.end(), begin_ns, earlier) - entries.begin());
      const BagIndexEntry* stop =
          entries.data() + (std::upper_bound(entries.begin(), entries.end(), last, later) - entries.begin());
      if (first >= stop) continue;
      count += static_cast<std::size_t>(stop - first);
      cursors.push_back({first, stop, &connection});
    }
    order_.reserve(count);
    std::sort(cursors.begin(), cursors.end(), LaterFirst);
    while (!cursors.empty()) {
      Cursor& cursor = cursors.back();
      order_.push_back({cursor.next, cursor.connection});
      if (++cursor.next == cursor.end) cursors.pop_back();
      std::sort(cursors.begin(), cursors.end(), LaterFirst);
    }
  }

  void Decompress(ChunkSlot* slot) const {
    const BagChunk& chunk = index_.chunks[slot->chunk];
    std::string_view data;
    slot->why = "the chunk's data is cut";
    slot->failed = !file_.View(chunk.data_offset, chunk.data_len, &data) ||
                   !internal::DecompressChunk(chunk.compression, data, chunk.uncompressed_size, &slot->records,
                                              &slot->why);
  }

  // The read-ahead thread: decompresses the slots in order, never more than kReadAhead alive
  // unless the reader already waits for the next one.
  void ReadAhead() {
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return stop_ || alive_ < kReadAhead || wanted_ >= i; });
        if (stop_) return;
        ++alive_;
      }
      ChunkSlot unlocked;
      unlocked.chunk = slots_[i].chunk;
      Decompress(&unlocked);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        slots_[i] = std::move(unlocked);
        slots_[i].ready = true;
      }
      changed_.notify_all();
    }
  }

  // The slot, decompressed; a failed chunk is reported at its first use, in the reader's order.
  const ChunkSlot& Await(std::size_t index) {
    ChunkSlot& slot = slots_[index];
    if (!worker_.joinable()) {
      if (!slot.ready) Decompress(&slot);
      slot.ready = true;
    } else {
      std::unique_lock<std::mutex> lock(mutex_);
      wanted_ = std::max(wanted_, index);
      changed_.notify_all();
      changed_.wait(lock, [&] { return slot.ready; });
    }
    if (!slot.reported && slot.failed) {
      const BagChunk& chunk = index_.chunks[slot.chunk];
      damage_.push_back({chunk.offset, chunk.start_ns, chunk.end_ns, slot.why});
    }
    slot.reported = true;
    return slot;
  }

  void Release(std::size_t index) {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_[index].records = internal::ChunkBytes();
    const BagChunk& chunk = index_.chunks[slots_[index].chunk];
    file_.Forget(chunk.data_offset, chunk.data_len);
    if (worker_.joinable()) --alive_;
    changed_.notify_all();
  }

  static bool Read(const BagIndexEntry& entry, const BagConnection& connection, const ChunkSlot& slot,
                   RawMessage* message) {
    if (slot.failed) return false;
    const internal::MemoryRecordSource source(slot.records.view());
    internal::BagRecordHeader header;
    std::string why;
    std::string_view data;
    if (internal::ReadBagRecordHeader(source, entry.offset, &header, &why) != internal::RecordRead::kOk ||
        header.op != static_cast<int>(internal::BagOp::kMessageData) ||
        !source.View(header.data_offset, header.data_len, &data)) {
      return false;
    }
    message->topic = connection.topic;
    message->receive_ns = entry.time_ns;
    message->type = connection.type;
    message->bytes.assign(data.begin(), data.end());
    return true;
  }

  const internal::FileRecordSource& file_;
  const internal::BagIndex& index_;
  std::vector<BagDamage>& damage_;
  std::vector<Pending> order_;              // Every message to give, in order.
  std::size_t next_ = 0;
  std::vector<std::uint32_t> remaining_;    // Messages still to give, per chunk.
  std::vector<std::size_t> slot_of_chunk_;  // Chunk -> its slot (kNoSlot: not needed).
  std::vector<ChunkSlot> slots_;            // In the order the messages first need them.

  std::mutex mutex_;                        // Guards the slots' contents, alive_, wanted_, stop_.
  std::condition_variable changed_;
  std::size_t alive_ = 0;                   // Decompressed and not yet released.
  std::size_t wanted_ = 0;                  // The slot the reader waits for.
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace

BagReader::BagReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // A bag whose index is cut, missing or damaged is read by walking its records.
  RequireReadableBag(path);
  impl_->file = std::make_unique<internal::FileRecordSource>(path);
  PCCBF_THROW_UNLESS(impl_->file->is_open(), kInput, path + ": cannot open the file for reading");
  impl_->index = internal::BuildBagIndex(*impl_->file);
  // Building the index touched a page or two per chunk across the whole file.
  impl_->file->Forget(0, impl_->file->size());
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
                                                   TimeNs end_ns, bool read_ahead) const {
  return std::make_unique<IndexSource>(*impl_->file, impl_->index, &impl_->damage, topics, begin_ns, end_ns,
                                       read_ahead);
}

}  // namespace pccbf::replay
