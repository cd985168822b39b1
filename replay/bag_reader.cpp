#include "replay/bag_reader.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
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
  std::vector<BagConnectionInfo> connections;
  std::vector<BagDamage> damage;  // The index's, then chunks found unreadable while streaming.
};

namespace {

using internal::BagChunk;
using internal::BagConnection;
using internal::BagIndexEntry;

// One step of a stream: its next message, unless it has ended, and the damage found on the way
// to that message (a chunk that does not decompress, a message record that cannot be read).
struct Step {
  bool has_message = false;
  RawMessage message;
  std::vector<BagDamage> damage;
};

// Makes the messages of the index in time order, on whichever thread calls it. The order is
// worked out at construction (cheap: the index alone); each chunk is decompressed when its
// first message is due and dropped after its last, so few are alive at a time.
class MessageProducer {
 public:
  // Borrows the file and the index, which must outlive it.
  MessageProducer(const internal::FileRecordSource& file, const internal::BagIndex& index,
                  const std::vector<std::string>& topics, TimeNs begin_ns, TimeNs end_ns)
      : file_(file), index_(index), chunks_(index.chunks.size()) {
    MergeOrder(topics, begin_ns, end_ns);
    for (const Pending& pending : order_) ++chunks_[pending.entry->chunk].remaining;
  }

  // Fills `step` with the next message (and any damage before it); false at the end, where
  // `step` may still hold damage found after the last message.
  bool Produce(Step* step) {
    while (next_ < order_.size()) {
      const Pending pending = order_[next_++];
      LiveChunk& chunk = chunks_[pending.entry->chunk];
      if (!chunk.decompressed) Decompress(pending.entry->chunk, &step->damage);
      const bool read = !chunk.failed && Read(pending, &step->damage, &step->message);
      if (--chunk.remaining == 0) Release(pending.entry->chunk);
      if (read) {
        step->has_message = true;
        return true;
      }
    }
    return false;
  }

 private:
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

  // A chunk from its first message to its last.
  struct LiveChunk {
    std::uint32_t remaining = 0;  // Its messages still to give.
    bool decompressed = false;    // Tried; `failed` says how it went.
    bool failed = false;          // It does not decompress, or one of its records is unreadable.
    // Shared with the messages read from it, which keep it alive after its last one is due.
    std::shared_ptr<internal::ChunkBytes> records;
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

  // The chunk's stored bytes are read rather than viewed through the mapping: that costs a
  // copy but no page faults, and leaves no file pages to drop after the chunk's last message.
  void Decompress(std::uint32_t number, std::vector<BagDamage>* damage) {
    const BagChunk& chunk = index_.chunks[number];
    LiveChunk& live = chunks_[number];
    live.decompressed = true;
    live.records = std::make_shared<internal::ChunkBytes>();
    internal::ChunkBytes stored;
    std::string why = "the chunk's data is cut";
    live.failed =
        !file_.ReadAt(chunk.data_offset, chunk.data_len, stored.Allocate(chunk.data_len)) ||
        !internal::DecompressChunk(chunk.compression, stored.view(), chunk.uncompressed_size, live.records.get(), &why);
    // An uncompressed chunk's records are the stored bytes themselves (borrowed until now).
    if (!live.failed && chunk.compression == "none") *live.records = std::move(stored);
    if (live.failed) damage->push_back({chunk.offset, chunk.start_ns, chunk.end_ns, why});
  }

  void Release(std::uint32_t number) { chunks_[number].records.reset(); }

  // The message, as a view into its decompressed chunk (no copy). A record the index points
  // at that is not a whole message record marks its chunk damaged: the rest of the chunk is
  // skipped too, since its bytes cannot be trusted.
  bool Read(const Pending& pending, std::vector<BagDamage>* damage, RawMessage* message) {
    const BagIndexEntry& entry = *pending.entry;
    LiveChunk& live = chunks_[entry.chunk];
    std::string_view data;
    if (!internal::ViewMessageData(internal::MemoryRecordSource(live.records->view()), entry.offset, &data)) {
      const BagChunk& chunk = index_.chunks[entry.chunk];
      damage->push_back({chunk.offset, chunk.start_ns, chunk.end_ns,
                         "no message record where the index points (byte " + std::to_string(entry.offset) +
                             " of the chunk's records)"});
      live.failed = true;
      return false;
    }
    message->topic = pending.connection->topic;
    message->receive_ns = entry.time_ns;
    message->type = pending.connection->type;
    message->bytes = MessageBytes(live.records, reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
    return true;
  }

  const internal::FileRecordSource& file_;
  const internal::BagIndex& index_;
  std::vector<Pending> order_;  // Every message to give, in order.
  std::size_t next_ = 0;
  std::vector<LiveChunk> chunks_;  // By chunk number.
};

// The producer's steps, made on the caller's thread or, with read-ahead, on a second thread
// that stays at most kReadAheadBytes of messages ahead (a bounded queue). Both give the same
// steps in the same order, since the producer alone decides them; damage enters the reader's
// list when the caller reaches the message it was found before.
class ProducerSource final : public MessageSource {
 public:
  static constexpr std::size_t kReadAheadBytes = 4u << 20;

  ProducerSource(std::unique_ptr<MessageProducer> producer, std::vector<BagDamage>* damage, bool read_ahead,
                 MessagePreparer prepare)
      : producer_(std::move(producer)), damage_(*damage), prepare_(std::move(prepare)) {
    if (read_ahead) worker_ = std::thread([this] { ReadAhead(); });
  }

  ~ProducerSource() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

  bool Next(RawMessage* message) override {
    if (ended_) return false;
    Step step;
    if (worker_.joinable()) {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return !queue_.empty(); });
      step = std::move(queue_.front());
      queue_.pop_front();
      queued_bytes_ -= SizeOf(step);
      changed_.notify_all();
    } else {
      ProduceAndPrepare(&step);
    }
    damage_.insert(damage_.end(), step.damage.begin(), step.damage.end());
    ended_ = !step.has_message;
    if (!ended_) *message = std::move(step.message);
    return !ended_;
  }

 private:
  // One step of the producer, with its message prepared.
  bool ProduceAndPrepare(Step* step) {
    const bool more = producer_->Produce(step);
    if (more && prepare_) step->message.prepared = prepare_(step->message);
    return more;
  }

  static std::size_t SizeOf(const Step& step) {
    return step.message.bytes.size() + (step.message.prepared ? step.message.prepared->size_bytes() : 0);
  }

  void ReadAhead() {
    for (bool more = true; more;) {
      Step step;
      more = ProduceAndPrepare(&step);
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || queued_bytes_ < kReadAheadBytes; });
      if (stop_) return;
      queued_bytes_ += SizeOf(step);
      queue_.push_back(std::move(step));
      changed_.notify_all();
    }
  }

  std::unique_ptr<MessageProducer> producer_;  // Used by the worker alone while there is one.
  std::vector<BagDamage>& damage_;
  const MessagePreparer prepare_;  // Called where the producer runs.
  bool ended_ = false;

  std::mutex mutex_;  // Guards queue_, queued_bytes_ and stop_.
  std::condition_variable changed_;
  std::deque<Step> queue_;  // Ends with a step without a message.
  std::size_t queued_bytes_ = 0;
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

  // One pass over the connections gives each one's counts and times, the topics that have
  // messages and the bag's time range.
  std::map<std::string, std::string> type_by_topic;
  bool any = false;
  for (const auto& [id, connection] : impl_->index.connections) {
    BagConnectionInfo info{id, connection.topic, connection.type->datatype, connection.type->md5sum};
    const auto entries = impl_->index.entries.find(id);
    if (entries != impl_->index.entries.end() && !entries->second.empty()) {
      info.num_messages = entries->second.size();
      info.first_ns = entries->second.front().time_ns;
      info.last_ns = entries->second.back().time_ns;
      type_by_topic[connection.topic] = connection.type->datatype;
      impl_->begin_ns = any ? std::min(impl_->begin_ns, info.first_ns) : info.first_ns;
      impl_->end_ns = any ? std::max(impl_->end_ns, info.last_ns) : info.last_ns;
      any = true;
    }
    impl_->connections.push_back(std::move(info));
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
const std::vector<BagConnectionInfo>& BagReader::connections() const { return impl_->connections; }
bool BagReader::indexed() const { return impl_->index.from_index_section; }
const std::vector<BagDamage>& BagReader::damage() const { return impl_->damage; }

std::unique_ptr<MessageSource> BagReader::Messages(const std::vector<std::string>& topics, TimeNs begin_ns,
                                                   TimeNs end_ns, bool read_ahead, MessagePreparer prepare) const {
  return std::make_unique<ProducerSource>(
      std::make_unique<MessageProducer>(*impl_->file, impl_->index, topics, begin_ns, end_ns), &impl_->damage,
      read_ahead, std::move(prepare));
}

}  // namespace pccbf::replay
