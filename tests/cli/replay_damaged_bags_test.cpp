// `pccbf replay` on field bags that are cut or hold a damaged chunk, as a binary: it replays
// what is readable and exits 0, names what it skipped and marks the run incomplete, and its
// timeline up to the damage is the intact bag's, row for row.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "replay/decode_result.hpp"
#include "replay/internal/bag_index.hpp"
#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {
namespace {

namespace fs = std::filesystem;

// A 3 s `comparison` sample bag with raw images, as a ZED2i records them (24 MB in lz4 chunks of
// about 1 MB, so that even 3 % of it holds whole chunks), its chunks and its replay's timeline.
class DamagedBagReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    intact_ = (*dir_ / "intact.bag").string();
    const ProcessResult sampled =
        RunPccbf({"sample", "comparison", "--seconds", "3", "--out", intact_, "--quiet"}, 300);
    ASSERT_EQ(sampled.exit_code, 0) << sampled.err;
    const replay::internal::FileRecordSource file(intact_);
    chunks_ = replay::internal::BuildBagIndex(file).chunks;
    const ProcessResult whole = Replay(intact_, "intact", {"--no-stages"});
    ASSERT_EQ(whole.exit_code, 0) << whole.err;
    EXPECT_EQ(whole.err.find("incomplete"), std::string::npos) << whole.err;
    intact_rows_ = SplitLines(ReadBytes(*dir_ / "intact" / "timeline.csv"));
  }
  static void TearDownTestSuite() { delete dir_; }

  static ProcessResult Replay(const std::string& bag, const std::string& out, std::vector<std::string> options) {
    std::vector<std::string> args{"replay", bag, "--out", (*dir_ / out).string()};
    args.insert(args.end(), options.begin(), options.end());
    return RunPccbf(args, 300);
  }

  // The timeline rows (header included) of events before `time_ns`.
  static std::vector<std::string> RowsBefore(const std::vector<std::string>& rows, TimeNs time_ns) {
    std::vector<std::string> before;
    for (const std::string& row : rows) {
      if (before.empty() || std::stoll(row.substr(0, row.find(','))) < time_ns) before.push_back(row);
    }
    return before;
  }

  static TempDir* dir_;
  static std::string intact_;
  static std::vector<replay::internal::BagChunk> chunks_;
  static std::vector<std::string> intact_rows_;
};

TempDir* DamagedBagReplay::dir_ = nullptr;
std::string DamagedBagReplay::intact_;
std::vector<replay::internal::BagChunk> DamagedBagReplay::chunks_;
std::vector<std::string> DamagedBagReplay::intact_rows_;

// A recording cut by a crash or a full disk, at 3, 17, 50 and 83 % of its length.
TEST_F(DamagedBagReplay, ACutBagReplaysUpToTheCutAndSaysItIsIncomplete) {
  ASSERT_GT(chunks_.size(), 10u);
  const std::size_t size = fs::file_size(intact_);
  for (const double fraction : {0.03, 0.17, 0.5, 0.83}) {
    SCOPED_TRACE(fraction);
    const std::size_t cut_size = static_cast<std::size_t>(fraction * static_cast<double>(size));
    const std::string name = "cut-" + std::to_string(static_cast<int>(fraction * 100));
    const fs::path cut = *dir_ / (name + ".bag");
    CopyPrefix(intact_, cut, cut_size);
    const ProcessResult run = Replay(cut.string(), name, {"--no-stages"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.err.find("warning: " + cut.string() + ": unreadable from byte "), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("the rest of the file is unreadable"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("incomplete: 1 unreadable part(s) of the bag"), std::string::npos) << run.err;
    // Chunks overlap in receive time, so the timeline is whole up to the first message of the
    // first chunk the cut lost.
    TimeNs complete_until = std::numeric_limits<TimeNs>::max();
    for (const replay::internal::BagChunk& chunk : chunks_) {
      if (chunk.data_offset + chunk.data_len > cut_size) complete_until = std::min(complete_until, chunk.start_ns);
    }
    const std::vector<std::string> rows = SplitLines(ReadBytes(*dir_ / name / "timeline.csv"));
    ASSERT_LT(rows.size(), intact_rows_.size());
    EXPECT_EQ(RowsBefore(rows, complete_until), RowsBefore(intact_rows_, complete_until));
    // From 17 % on the comparison covers many rows.
    if (fraction > 0.1) {
      EXPECT_GT(RowsBefore(rows, complete_until).size(), 50u);
    }
  }
}

// 8 bytes overwritten inside one chunk: that chunk is skipped and named with its byte offset
// and time span, and the rest replays; with the stages, report.json says the run is incomplete.
TEST_F(DamagedBagReplay, ADamagedChunkIsSkippedNamedAndTheRunMarkedIncomplete) {
  ASSERT_GT(chunks_.size(), 10u);
  const replay::internal::BagChunk& chunk = chunks_[chunks_.size() / 2];
  std::string bytes = ReadBytes(intact_);
  bytes.replace(chunk.data_offset + chunk.data_len / 2, 8, "DAMAGED!");
  const fs::path damaged = *dir_ / "damaged.bag";
  WriteBytes(damaged, bytes);

  const ProcessResult run = Replay(damaged.string(), "damaged", {"--no-stages"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string named = "warning: " + damaged.string() + ": unreadable from byte " + std::to_string(chunk.offset) +
                            " (" + replay::FormatTimeS(chunk.start_ns) + " to " + replay::FormatTimeS(chunk.end_ns) +
                            " s): an lz4 chunk";
  EXPECT_NE(run.err.find(named), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("incomplete: 1 unreadable part(s) of the bag"), std::string::npos) << run.err;
  const std::vector<std::string> rows = SplitLines(ReadBytes(*dir_ / "damaged" / "timeline.csv"));
  ASSERT_LT(rows.size(), intact_rows_.size());
  EXPECT_GT(RowsBefore(rows, chunk.start_ns).size(), 50u);
  EXPECT_EQ(RowsBefore(rows, chunk.start_ns), RowsBefore(intact_rows_, chunk.start_ns));

  const ProcessResult staged = Replay(damaged.string(), "damaged-stages", {});
  ASSERT_EQ(staged.exit_code, 0) << staged.err;
  EXPECT_NE(ReadBytes(*dir_ / "damaged-stages" / "report.json").find("\"complete\": false"), std::string::npos);
  const ProcessResult whole = Replay(intact_, "intact-stages", {});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_NE(ReadBytes(*dir_ / "intact-stages" / "report.json").find("\"complete\": true"), std::string::npos);
}

}  // namespace
}  // namespace pccbf::testing
