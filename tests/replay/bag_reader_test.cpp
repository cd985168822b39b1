// Our bag reader against rosbag::View, the reference: the same messages, byte for byte, in the
// same order, on the real fixture bags and on sample bags; and what it still reads from bags
// that are cut, unindexed or hold a damaged chunk.

#include "replay/bag_reader.hpp"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "common/error.hpp"
#include "replay/bag_file.hpp"
#include "replay/internal/bag_index.hpp"
#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

namespace fs = std::filesystem;
using pccbf::testing::CopyPrefix;
using pccbf::testing::FixtureBag;
using pccbf::testing::ReadBytes;
using pccbf::testing::RunPccbf;
using pccbf::testing::TempDir;
using pccbf::testing::WithoutIndexPos;
using pccbf::testing::WriteBytes;

// One message as both readers give it, in one comparable line plus its bytes.
struct Seen {
  std::string what;  // topic, time, type, md5 and the definition's size.
  std::string bytes;
  bool operator==(const Seen& other) const { return what == other.what && bytes == other.bytes; }
};

std::string Describe(const std::string& topic, TimeNs time_ns, const std::string& datatype, const std::string& md5,
                     std::size_t definition_size) {
  return topic + " " + std::to_string(time_ns) + " " + datatype + " " + md5 + " " + std::to_string(definition_size);
}

std::vector<Seen> ReadWithRosbag(const std::string& path, const std::vector<std::string>& topics = {}) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  const rosbag::View view = topics.empty() ? rosbag::View(bag) : rosbag::View(bag, rosbag::TopicQuery(topics));
  std::vector<Seen> seen;
  for (const rosbag::MessageInstance& instance : const_cast<rosbag::View&>(view)) {
    std::string bytes(instance.size(), '\0');
    ros::serialization::OStream stream(reinterpret_cast<std::uint8_t*>(bytes.data()),
                                       static_cast<std::uint32_t>(bytes.size()));
    instance.write(stream);
    seen.push_back({Describe(instance.getTopic(), static_cast<TimeNs>(instance.getTime().toNSec()),
                             instance.getDataType(), instance.getMD5Sum(), instance.getMessageDefinition().size()),
                    bytes});
  }
  return seen;
}

std::vector<Seen> ReadWithOurs(const BagReader& reader, const std::vector<std::string>& topics = {}) {
  std::vector<Seen> seen;
  auto source = reader.Messages(topics);
  for (RawMessage message; source->Next(&message);) {
    seen.push_back({Describe(message.topic, message.receive_ns, message.type->datatype, message.type->md5sum,
                             message.type->definition.size()),
                    std::string(message.bytes.begin(), message.bytes.end())});
  }
  return seen;
}

void ExpectSameAsRosbag(const std::string& path) {
  SCOPED_TRACE(path);
  const BagReader reader(path);
  EXPECT_TRUE(reader.indexed());
  EXPECT_TRUE(reader.damage().empty());
  const std::vector<Seen> expected = ReadWithRosbag(path);
  const std::vector<Seen> ours = ReadWithOurs(reader);
  ASSERT_EQ(ours.size(), expected.size());
  for (std::size_t i = 0; i < ours.size(); ++i) ASSERT_EQ(ours[i], expected[i]) << "message " << i;
}

// `pccbf sample comparison` for `seconds` with compressed images into dir/name; "" on failure.
std::string SampleComparisonBag(const TempDir& dir, const std::string& name, const std::string& seconds) {
  const std::string path = (dir / name).string();
  const testing::ProcessResult sampled =
      RunPccbf({"sample", "comparison", "--seconds", seconds, "--out", path, "--compressed", "--quiet"}, 300);
  EXPECT_EQ(sampled.exit_code, 0) << sampled.err;
  return sampled.exit_code == 0 ? path : "";
}

TEST(BagReader, GivesRosbagsMessagesInRosbagsOrderOnEveryFixtureBag) {
  for (const char* name :
       {"example.bag", "example-lz4.bag", "example-bz2.bag", "example-unsorted-chunks.bag", "no-messages.bag"}) {
    ExpectSameAsRosbag(FixtureBag(name));
  }
  // A topic query keeps rosbag's order too.
  const std::string path = FixtureBag("example.bag");
  const std::vector<std::string> topics{"/rosout", "/turtle1/cmd_vel"};
  EXPECT_EQ(ReadWithOurs(BagReader(path), topics), ReadWithRosbag(path, topics));
}

TEST(BagReader, BreaksTiesBetweenConnectionsAsRosbagDoes) {
  // Many connections with equal receive times across several chunks: the merge order of ties
  // is where a reader most easily departs from rosbag's.
  TempDir dir;
  const std::string path = (dir / "ties.bag").string();
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.setCompression(rosbag::compression::LZ4);
    bag.setChunkThreshold(2048);
    for (int k = 0; k < 200; ++k) {
      ros::Time time(100 + k / 7, 0);
      std_msgs::String text;
      text.data = std::string(40 + k % 13, static_cast<char>('a' + k % 26));
      bag.write("/topic_" + std::to_string((k * 5) % 11), time, text);
    }
  }
  ExpectSameAsRosbag(path);
}

TEST(BagReader, GivesRosbagsMessagesOnRawAndCompressedSampleBags) {
  TempDir dir;
  for (const bool compressed : {false, true}) {
    const std::string path = (dir / (compressed ? "lz4.bag" : "raw.bag")).string();
    std::vector<std::string> args{"sample", "crossing", "--seconds", "1", "--out", path, "--quiet"};
    if (compressed) args.push_back("--compressed");
    const testing::ProcessResult sampled = RunPccbf(args, 300);
    ASSERT_EQ(sampled.exit_code, 0) << sampled.err;
    ExpectSameAsRosbag(path);
  }
}

TEST(BagReader, ReadingAheadOnASecondThreadGivesTheSameMessages) {
  TempDir dir;
  const std::string path = SampleComparisonBag(dir, "run.bag", "2");
  ASSERT_FALSE(path.empty());
  const BagReader reader(path);
  std::vector<Seen> alone;
  auto source = reader.Messages({}, 0, 0, /*read_ahead=*/false);
  for (RawMessage message; source->Next(&message);) {
    alone.push_back({message.topic + " " + std::to_string(message.receive_ns),
                     std::string(message.bytes.begin(), message.bytes.end())});
  }
  // Several runs, since a race would show only now and then.
  for (int run = 0; run < 3; ++run) {
    std::vector<Seen> ahead;
    auto threaded = reader.Messages({}, 0, 0, /*read_ahead=*/true);
    for (RawMessage message; threaded->Next(&message);) {
      ahead.push_back({message.topic + " " + std::to_string(message.receive_ns),
                       std::string(message.bytes.begin(), message.bytes.end())});
    }
    EXPECT_EQ(ahead, alone);
  }
  EXPECT_GT(alone.size(), 100u);
}

// What a test's preparer makes: the message's size and a claimed memory footprint.
class Measured final : public replay::PreparedMessage {
 public:
  explicit Measured(std::size_t bytes) : bytes_(bytes) {}
  std::size_t size_bytes() const override { return 1u << 20; }  // 1 MB each: a decoded frame.
  std::size_t bytes() const { return bytes_; }

 private:
  std::size_t bytes_;
};

TEST(BagReader, APreparerRunsOnEveryMessageWhereItIsReadAndItsResultRidesAlong) {
  TempDir dir;
  const std::string path = SampleComparisonBag(dir, "run.bag", "1");
  ASSERT_FALSE(path.empty());
  const BagReader reader(path);
  for (const bool read_ahead : {false, true}) {
    std::atomic<int> on_caller{0}, elsewhere{0};
    const std::thread::id caller = std::this_thread::get_id();
    const replay::MessagePreparer prepare = [&](const RawMessage& message) -> std::shared_ptr<replay::PreparedMessage> {
      ++(std::this_thread::get_id() == caller ? on_caller : elsewhere);
      if (message.topic.find("depth") == std::string::npos) return nullptr;
      return std::make_shared<Measured>(message.bytes.size());
    };
    auto source = reader.Messages({}, 0, 0, read_ahead, prepare);
    int messages = 0, prepared = 0;
    for (RawMessage message; source->Next(&message); ++messages) {
      if (message.topic.find("depth") == std::string::npos) {
        EXPECT_EQ(message.prepared, nullptr);
        continue;
      }
      const auto* measured = dynamic_cast<const Measured*>(message.prepared.get());
      ASSERT_NE(measured, nullptr) << message.topic;
      EXPECT_EQ(measured->bytes(), message.bytes.size());
      ++prepared;
    }
    EXPECT_EQ(on_caller + elsewhere, messages);
    EXPECT_EQ(read_ahead ? elsewhere.load() : on_caller.load(), messages);
    EXPECT_GT(prepared, 10);
  }
}

TEST(BagReader, ReadsAnUnindexedBagByWalkingItsRecords) {
  TempDir dir;
  const fs::path unindexed = dir / "crashed.bag";
  WriteBytes(unindexed, WithoutIndexPos(ReadBytes(FixtureBag("example-lz4.bag"))));
  const BagReader reader(unindexed.string());
  EXPECT_FALSE(reader.indexed());
  EXPECT_EQ(ReadWithOurs(reader), ReadWithRosbag(FixtureBag("example-lz4.bag")));
}

TimeNs TimeOf(const Seen& message) { return std::stoll(message.what.substr(message.what.find(' ') + 1)); }

// The messages of `messages` received before `time_ns`.
std::vector<Seen> Before(const std::vector<Seen>& messages, TimeNs time_ns) {
  std::vector<Seen> before;
  for (const Seen& message : messages) {
    if (TimeOf(message) < time_ns) before.push_back(message);
  }
  return before;
}

// A sample bag with many chunks, cut at a fraction of its length: every message received before
// the first chunk the cut lost is read, identical to the intact bag's, and the cut is named.
TEST(BagReader, ACutBagGivesTheIntactBagsMessagesUpToTheCut) {
  TempDir dir;
  const std::string intact = SampleComparisonBag(dir, "intact.bag", "3");
  ASSERT_FALSE(intact.empty());
  const std::vector<Seen> whole = ReadWithOurs(BagReader(intact));
  const internal::FileRecordSource file(intact);
  const internal::BagIndex index = internal::BuildBagIndex(file);
  const std::size_t size = fs::file_size(intact);
  std::size_t previous = 0;
  for (const double fraction : {0.03, 0.17, 0.5, 0.83}) {
    SCOPED_TRACE(fraction);
    const std::size_t cut_size = static_cast<std::size_t>(fraction * static_cast<double>(size));
    const fs::path cut = dir / ("cut-" + std::to_string(fraction) + ".bag");
    CopyPrefix(intact, cut, cut_size);
    // Chunks overlap in receive time (images arrive later than odometry stamped after them), so
    // completeness ends where the first lost chunk's messages begin.
    TimeNs complete_until = std::numeric_limits<TimeNs>::max();
    for (const internal::BagChunk& chunk : index.chunks) {
      if (chunk.data_offset + chunk.data_len > cut_size) complete_until = std::min(complete_until, chunk.start_ns);
    }
    const BagReader reader(cut.string());
    EXPECT_FALSE(reader.indexed());
    ASSERT_EQ(reader.damage().size(), 1u);
    EXPECT_NE(reader.damage()[0].what.find("the rest of the file is unreadable"), std::string::npos)
        << reader.damage()[0].what;
    const std::vector<Seen> read = ReadWithOurs(reader);
    // From 17 % on, each later cut keeps more, and some of it is complete.
    const bool past_first_chunks = fraction > 0.1;
    EXPECT_TRUE(past_first_chunks ? read.size() > previous : read.size() >= previous);
    EXPECT_EQ(Before(read, complete_until), Before(whole, complete_until));
    EXPECT_FALSE(past_first_chunks && Before(whole, complete_until).empty());
    previous = read.size();
  }
}

// The messages received outside the chunk's time span.
std::vector<Seen> OutsideOf(const std::vector<Seen>& messages, const internal::BagChunk& chunk) {
  std::vector<Seen> kept;
  for (const Seen& message : messages) {
    if (TimeOf(message) < chunk.start_ns || TimeOf(message) > chunk.end_ns) kept.push_back(message);
  }
  return kept;
}

// A sample bag with 8 bytes overwritten in the middle of one chunk's lz4 data, or over the
// start of its record header.
struct DamagedBag {
  std::string intact;
  std::string damaged;
  internal::BagChunk chunk;  // The damaged one, as the intact bag's index has it.
};

DamagedBag DamageOneChunk(const TempDir& dir, bool in_header = false) {
  DamagedBag bag;
  bag.intact = (dir / "intact.bag").string();
  if (!fs::exists(bag.intact)) bag.intact = SampleComparisonBag(dir, "intact.bag", "2");
  if (bag.intact.empty()) return bag;
  const internal::FileRecordSource file(bag.intact);
  const internal::BagIndex index = internal::BuildBagIndex(file);
  EXPECT_GT(index.chunks.size(), 4u);
  bag.chunk = index.chunks[index.chunks.size() / 2];
  std::string bytes = ReadBytes(bag.intact);
  bytes.replace(in_header ? bag.chunk.offset : bag.chunk.data_offset + bag.chunk.data_len / 2, 8, "DAMAGED!");
  bag.damaged = (dir / "damaged.bag").string();
  WriteBytes(bag.damaged, bytes);
  return bag;
}

// 8 bytes overwritten in one chunk's data or over its record header; read through the index,
// and walked once the index is gone. The chunk is skipped and named, dated by its chunk info or
// its index records (a walk cannot date a chunk whose header it cannot read; it goes on at the
// next chunk record), and every other message is read in order, up to the intact bag's last.
TEST(BagReader, SkipsADamagedChunkAndNamesItsOffsetAndTimeSpan) {
  TempDir dir;
  for (const bool in_header : {false, true}) {
    SCOPED_TRACE(in_header ? "header" : "data");
    const DamagedBag bag = DamageOneChunk(dir, in_header);
    ASSERT_FALSE(bag.damaged.empty());
    const fs::path unindexed = dir / "damaged-unindexed.bag";
    WriteBytes(unindexed, WithoutIndexPos(ReadBytes(bag.damaged)));
    const std::vector<Seen> whole = ReadWithOurs(BagReader(bag.intact));
    for (const std::string& path : {bag.damaged, unindexed.string()}) {
      SCOPED_TRACE(path);
      const bool indexed = path == bag.damaged;
      const BagReader reader(path);
      EXPECT_EQ(reader.indexed(), indexed);
      const std::vector<Seen> read = ReadWithOurs(reader);
      ASSERT_EQ(reader.damage().size(), 1u);
      const BagDamage& damage = reader.damage()[0];
      const bool dated = indexed || !in_header;
      EXPECT_EQ(damage.offset_bytes, bag.chunk.offset);
      EXPECT_EQ(damage.start_ns, dated ? bag.chunk.start_ns : -1);
      EXPECT_EQ(damage.end_ns, dated ? bag.chunk.end_ns : -1);
      const char* what = !in_header ? "an lz4 chunk" : indexed ? "record header" : "bytes to the next chunk record";
      EXPECT_NE(damage.what.find(what), std::string::npos) << damage.what;
      ASSERT_LT(read.size(), whole.size());
      EXPECT_EQ(read.back(), whole.back());
      EXPECT_EQ(OutsideOf(read, bag.chunk), OutsideOf(whole, bag.chunk));
    }
  }
}

TEST(BagReader, ReadingAheadFindsTheSameDamageAtTheSameMessage) {
  TempDir dir;
  const DamagedBag bag = DamageOneChunk(dir);
  ASSERT_FALSE(bag.damaged.empty());
  // The damage is listed once the caller has read up to where it was found.
  const auto read = [&](bool read_ahead) {
    const BagReader reader(bag.damaged);
    std::vector<std::string> seen;
    auto source = reader.Messages({}, 0, 0, read_ahead);
    for (RawMessage message; source->Next(&message);) {
      seen.push_back(message.topic + " " + std::to_string(message.receive_ns) + " " +
                     std::to_string(reader.damage().size()) + " " + std::to_string(message.bytes.size()));
    }
    seen.push_back("damage " + std::to_string(reader.damage().size()));
    return seen;
  };
  const std::vector<std::string> alone = read(false);
  EXPECT_EQ(read(true), alone);
  EXPECT_EQ(alone.back(), "damage 1");
}

// A recorder that crashed inside a chunk: the chunks before it are read, and the unfinished
// one is named.
TEST(BagReader, ReadsTheWholeChunksBeforeAnUnfinishedOne) {
  TempDir dir;
  const fs::path path = dir / "chunky.bag";
  testing::WriteChunkyBag(path, 200, rosbag::compression::LZ4);
  const internal::FileRecordSource file(path.string());
  const internal::BagIndex index = internal::BuildBagIndex(file);
  ASSERT_GT(index.chunks.size(), 6u);
  const fs::path crashed = dir / "crashed.bag";
  WriteBytes(crashed, testing::CrashedInsideChunk(ReadBytes(path), index.chunks[5].offset, index.chunks[6].offset));
  const BagReader reader(crashed.string());
  EXPECT_FALSE(reader.indexed());
  ASSERT_EQ(reader.damage().size(), 1u);
  EXPECT_EQ(reader.damage()[0].offset_bytes, index.chunks[5].offset);
  EXPECT_NE(reader.damage()[0].what.find("an unfinished chunk"), std::string::npos) << reader.damage()[0].what;
  // The first five chunks' messages, as the intact bag gives them.
  std::vector<Seen> first_five;
  for (const Seen& message : ReadWithOurs(BagReader(path.string()))) {
    const TimeNs time_ns = TimeOf(message);
    for (std::size_t k = 0; k < 5; ++k) {
      if (time_ns >= index.chunks[k].start_ns && time_ns <= index.chunks[k].end_ns) {
        first_five.push_back(message);
        break;
      }
    }
  }
  EXPECT_FALSE(first_five.empty());
  EXPECT_EQ(ReadWithOurs(reader), first_five);
}

TEST(BagReader, FilesThatAreNoBagsGiveTheCheckersWords) {
  try {
    BagReader reader(FixtureBag("empty-file.bag"));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    BagFileCheck check;
    EXPECT_EQ(std::string(e.what()), CheckBagFile(FixtureBag("empty-file.bag"), &check).message());
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
  }
}

}  // namespace
}  // namespace pccbf::replay
