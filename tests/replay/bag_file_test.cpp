#include "replay/bag_file.hpp"

#include <gtest/gtest.h>

#include <string>

#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::replay {
namespace {

using pccbf::testing::CopyPrefix;
using pccbf::testing::ReadBytes;
using pccbf::testing::FixtureBag;
using pccbf::testing::TempDir;
using pccbf::testing::WithoutIndexPos;
using pccbf::testing::WriteBytes;

// Messages in example.bag (and its lz4 and bz2 copies), as `rosbag info` counts them.
constexpr std::uint64_t kExampleMessages = 8647;

TEST(CheckBagFile, CompleteBagsAreIndexedWithTheirChunks) {
  BagFileCheck check;
  ASSERT_TRUE(CheckBagFile(FixtureBag("example.bag"), &check).ok());
  EXPECT_TRUE(check.indexed);
  EXPECT_EQ(check.version, "2.0");
  EXPECT_EQ(check.size_bytes, 868400u);
  EXPECT_EQ(check.num_connections, 12u);
  ASSERT_EQ(check.chunks.size(), 1u);
  EXPECT_EQ(check.chunks[0].compression, "none");
  EXPECT_FALSE(check.scanned);

  // `rosbag info --yaml example-lz4.bag` says uncompressed 743449, compressed 216940.
  ASSERT_TRUE(CheckBagFile(FixtureBag("example-lz4.bag"), &check).ok());
  ASSERT_EQ(check.chunks.size(), 1u);
  EXPECT_EQ(check.chunks[0].compression, "lz4");
  EXPECT_EQ(check.chunks[0].uncompressed_bytes, 743449u);
  EXPECT_EQ(check.chunks[0].compressed_bytes, 216940u);

  ASSERT_TRUE(CheckBagFile(FixtureBag("example-unsorted-chunks.bag"), &check).ok());
  EXPECT_EQ(check.chunks.size(), 3u);
  ASSERT_TRUE(CheckBagFile(FixtureBag("no-messages.bag"), &check).ok());
  EXPECT_TRUE(check.indexed);
  EXPECT_TRUE(check.chunks.empty());
}

TEST(CheckBagFile, PathsThatAreNotBagsSayWhatTheyAre) {
  TempDir dir;
  BagFileCheck check;
  Status status = CheckBagFile((dir / "absent.bag").string(), &check);
  EXPECT_EQ(status.code(), StatusCode::kNotFound);
  EXPECT_EQ(status.message(), (dir / "absent.bag").string() + ": no such file; check the path");

  status = CheckBagFile(dir.path().string(), &check);
  EXPECT_EQ(status.code(), StatusCode::kNotAFile);
  EXPECT_EQ(status.message(), dir.path().string() + ": is a folder, not a bag file; give the path of a .bag file");

  status = CheckBagFile(FixtureBag("empty-file.bag"), &check);
  EXPECT_EQ(status.code(), StatusCode::kEmpty);
  EXPECT_NE(status.message().find("empty-file.bag: the file is empty (0 bytes)"), std::string::npos);

  status = CheckBagFile(FixtureBag("asci-file.txt"), &check);
  EXPECT_EQ(status.code(), StatusCode::kNotABag);
  EXPECT_NE(status.message().find("asci-file.txt: not a ROS bag"), std::string::npos);

  WriteBytes(dir / "old.bag", "#ROSBAG V1.2\n" + std::string(100, '\0'));
  status = CheckBagFile((dir / "old.bag").string(), &check);
  EXPECT_EQ(status.code(), StatusCode::kUnsupported);
  EXPECT_NE(status.message().find("ROS bag version 1.2 is not supported"), std::string::npos);
  EXPECT_EQ(check.version, "1.2");
}

TEST(CheckBagFile, CutsInsideTheHeaderHoldNoMessages) {
  TempDir dir;
  for (const std::size_t size : {5u, 13u, 100u, 4096u}) {
    const auto cut = dir / ("cut" + std::to_string(size) + ".bag");
    CopyPrefix(FixtureBag("example.bag"), cut, size);
    BagFileCheck check;
    const Status status = CheckBagFile(cut.string(), &check);
    EXPECT_EQ(status.code(), StatusCode::kTruncated) << size;
    EXPECT_EQ(status.message().find(cut.string() + ": truncated: the file ends inside the bag"), 0u)
        << status.message();
    EXPECT_FALSE(check.scanned);
  }
}

TEST(CheckBagFile, CutsAfterTheHeaderCountWhatIsStillReadable) {
  TempDir dir;
  const std::string whole = ReadBytes(FixtureBag("example.bag"));
  BagFileCheck original;
  ASSERT_TRUE(CheckBagFile(FixtureBag("example.bag"), &original).ok());

  // Half way through the only chunk: nothing complete is left.
  CopyPrefix(FixtureBag("example.bag"), dir / "half.bag", whole.size() / 2);
  BagFileCheck check;
  Status status = CheckBagFile((dir / "half.bag").string(), &check);
  EXPECT_EQ(status.code(), StatusCode::kTruncated);
  ASSERT_TRUE(check.scanned);
  EXPECT_EQ(check.scan.num_messages, 0u);
  EXPECT_FALSE(check.scan.reached_end);

  // One byte short: the chunk is complete, the index is not.
  CopyPrefix(FixtureBag("example.bag"), dir / "short.bag", whole.size() - 1);
  status = CheckBagFile((dir / "short.bag").string(), &check);
  EXPECT_EQ(status.code(), StatusCode::kTruncated);
  EXPECT_EQ(check.scan.num_messages, kExampleMessages);
  EXPECT_EQ(check.scan.num_chunks, 1u);
  EXPECT_NE(status.message().find("8647 messages (in 1 complete chunk) are still readable; `pccbf replay` reads "
                                  "them as they are; run `rosbag reindex " + (dir / "short.bag").string() + "`"),
            std::string::npos)
      << status.message();
}

TEST(CheckBagFile, ACrashedRecordingIsUnindexedAndFullyCounted) {
  TempDir dir;
  BagFileCheck original;
  ASSERT_TRUE(CheckBagFile(FixtureBag("example.bag"), &original).ok());
  // A recording that never closed: index_pos still 0 and nothing after the chunk's index data.
  const std::string bytes = ReadBytes(FixtureBag("example.bag")).substr(0, original.index_pos_bytes);
  WriteBytes(dir / "crashed.bag", WithoutIndexPos(bytes));
  BagFileCheck check;
  const Status status = CheckBagFile((dir / "crashed.bag").string(), &check);
  EXPECT_EQ(status.code(), StatusCode::kUnindexed);
  EXPECT_EQ(status.message(), (dir / "crashed.bag").string() +
                                  ": unindexed bag (its index was never written: the recording did not "
                                  "close); 8647 messages (in 1 complete chunk) are still readable; `pccbf "
                                  "replay` reads them as they are; run `rosbag reindex " +
                                  (dir / "crashed.bag").string() + "` for other tools");
  EXPECT_TRUE(check.scan.reached_end);
  EXPECT_EQ(check.scan.num_connections, 12u);
}

// A recorder that crashes leaves its open chunk with sizes 0 and its records after it; the walk
// stops there, keeping the chunks before it, as `rosbag reindex` does.
TEST(CheckBagFile, AnUnterminatedChunkEndsTheCount) {
  TempDir dir;
  const auto path = dir / "chunky.bag";
  pccbf::testing::WriteChunkyBag(path, 200, rosbag::compression::Uncompressed);
  BagFileCheck original;
  ASSERT_TRUE(CheckBagFile(path.string(), &original).ok());
  ASSERT_GT(original.chunks.size(), 6u);
  const std::size_t open_chunk = original.chunks[5].offset_bytes;
  WriteBytes(dir / "crashed.bag",
             pccbf::testing::CrashedInsideChunk(ReadBytes(path), open_chunk, original.chunks[6].offset_bytes));

  BagFileCheck check;
  EXPECT_EQ(CheckBagFile((dir / "crashed.bag").string(), &check).code(), StatusCode::kUnindexed);
  EXPECT_EQ(check.scan.num_chunks, 5u);
  EXPECT_EQ(check.scan.stop_reason, "an unterminated chunk at byte " + std::to_string(open_chunk) +
                                        " (the recording stopped inside it)");
  BagRecordScan first_five;
  WriteBytes(dir / "five.bag", WithoutIndexPos(ReadBytes(path).substr(0, open_chunk)));
  ASSERT_TRUE(ScanBagRecords((dir / "five.bag").string(), &first_five).ok());
  EXPECT_TRUE(first_five.reached_end);
  EXPECT_EQ(check.scan.num_messages, first_five.num_messages);
  EXPECT_GT(first_five.num_messages, 0u);
}

TEST(ScanBagRecords, DecompressesLz4AndBz2Chunks) {
  for (const char* name : {"example.bag", "example-lz4.bag", "example-bz2.bag"}) {
    BagRecordScan scan;
    ASSERT_TRUE(ScanBagRecords(FixtureBag(name), &scan).ok()) << name;
    EXPECT_TRUE(scan.reached_end) << name << ": " << scan.stop_reason;
    EXPECT_EQ(scan.num_messages, kExampleMessages) << name;
  }
  BagRecordScan scan;
  EXPECT_EQ(ScanBagRecords(FixtureBag("asci-file.txt"), &scan).code(), StatusCode::kNotABag);
}

// Many small chunks: every cut keeps exactly the messages of the chunks before it, and the
// count never goes down as the cut moves later.
TEST(ScanBagRecords, CountsGrowChunkByChunkAsTheCutMovesLater) {
  TempDir dir;
  for (const auto compression : {rosbag::compression::Uncompressed, rosbag::compression::LZ4}) {
    const auto path = dir / "chunky.bag";
    pccbf::testing::WriteChunkyBag(path, 300, compression);
    BagFileCheck original;
    ASSERT_TRUE(CheckBagFile(path.string(), &original).ok());
    ASSERT_GT(original.chunks.size(), 10u);
    const std::string bytes = ReadBytes(path);
    std::uint64_t previous = 0;
    for (std::size_t size = 4200; size < original.index_pos_bytes; size += 997) {
      WriteBytes(dir / "cut.bag", bytes.substr(0, size));
      BagFileCheck check;
      EXPECT_EQ(CheckBagFile((dir / "cut.bag").string(), &check).code(), StatusCode::kTruncated);
      EXPECT_GE(check.scan.num_messages, previous);
      EXPECT_LT(check.scan.num_messages, 300u);
      previous = check.scan.num_messages;
    }
    EXPECT_GT(previous, 200u);
    BagRecordScan scan;
    ASSERT_TRUE(ScanBagRecords(path.string(), &scan).ok());
    EXPECT_EQ(scan.num_messages, 300u);
    EXPECT_EQ(scan.num_chunks, original.chunks.size());
  }
}

// Every prefix of a small bag, and a bag with a flipped length: a Status every time, never a
// crash, a hang or an exception.
TEST(CheckBagFile, EveryPrefixOfABagIsRejectedCleanly) {
  TempDir dir;
  const std::string bytes = ReadBytes(FixtureBag("example-unsorted-chunks.bag"));
  WriteBytes(dir / "cut.bag", bytes);
  for (std::size_t size = bytes.size() - 1; size > 0; --size) {
    std::filesystem::resize_file(dir / "cut.bag", size);
    BagFileCheck check;
    const Status status = CheckBagFile((dir / "cut.bag").string(), &check);
    ASSERT_FALSE(status.ok()) << size;
    ASSERT_EQ(status.message().find((dir / "cut.bag").string() + ": "), 0u) << size;
    ASSERT_EQ(status.message().find('\n'), std::string::npos) << size;
  }
  std::string damaged = bytes;
  damaged[4117] = '\xff';  // The first chunk's header length.
  damaged[4118] = '\xff';
  WriteBytes(dir / "damaged.bag", damaged);
  BagFileCheck check;
  EXPECT_EQ(CheckBagFile((dir / "damaged.bag").string(), &check).code(), StatusCode::kCorrupt);
}

}  // namespace
}  // namespace pccbf::replay
