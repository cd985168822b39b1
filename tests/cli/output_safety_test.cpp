// Outputs that appear whole or not at all, as a binary: a folder holding another run's outputs
// is refused unless --force; a full disk, a file over `ulimit -f` and an unwritable folder end
// the run with exit code 3 and one line naming the file and the system's reason, and leave no
// hidden temporary behind.

#include <gtest/gtest.h>
#include <sys/mount.h>

#include <string>
#include <vector>

#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {
namespace {

namespace fs = std::filesystem;

// The names in `dir` (recursively) that are hidden temporaries of an unfinished output.
std::vector<std::string> PartialFilesIn(const fs::path& dir) {
  std::vector<std::string> partial;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename().string().find(".partial") != std::string::npos) {
      partial.push_back(entry.path().string());
    }
  }
  return partial;
}

// pccbf with `args` in a shell that first sets `ulimit -f blocks` (1 KiB blocks in bash).
ProcessResult RunPccbfWithFileSizeLimit(int blocks, const std::vector<std::string>& args) {
  std::string command = "ulimit -f " + std::to_string(blocks) + " && exec '" + PccbfBinary().string() + "'";
  for (const std::string& arg : args) command += " '" + arg + "'";
  return RunProcess({"/bin/bash", "-c", command}, 120);
}

class OutputSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    bag_ = (dir_ / "field.bag").string();
    ZedBagOptions options;
    options.num_frames = 12;
    options.cmd_vel = true;
    WriteZedBag(bag_, options);
  }
  void TearDown() override {
    if (!mounted_.empty()) ::umount(mounted_.c_str());
  }

  // A tmpfs of `size_kib` at `dir_/name`, read-only when asked; false where this process may
  // not mount (not root, or in a container without the right), and the test is skipped.
  bool MountTmpfs(const std::string& name, int size_kib, bool read_only = false) {
    const fs::path where = dir_ / name;
    fs::create_directories(where);
    const std::string data = "size=" + std::to_string(size_kib) + "k";
    if (::mount("tmpfs", where.c_str(), "tmpfs", read_only ? MS_RDONLY : 0, data.c_str()) != 0) return false;
    mounted_ = where.string();
    return true;
  }

  TempDir dir_;
  std::string bag_;
  std::string mounted_;
};

TEST_F(OutputSafety, AFolderWithAnotherRunsOutputsIsRefusedUnlessForce) {
  const std::string out = (dir_ / "run").string();
  const ProcessResult first = RunPccbf({"replay", bag_, "--out", out, "--quiet"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string report = ReadBytes(fs::path(out) / "report.json");
  ASSERT_FALSE(report.empty());
  WriteBytes(fs::path(out) / "notes.txt", "the user's");

  const ProcessResult again = RunPccbf({"replay", bag_, "--out", out, "--quiet", "--set", "cbf.gamma=0.5"});
  EXPECT_EQ(again.exit_code, 2) << again.err;
  EXPECT_EQ(again.err, "pccbf: error: --out " + out +
                           ": holds the outputs of an earlier run (timeline.csv, ticks.csv, risk_points.csv, "
                           "cbf_rows.csv, plans.csv, solve_times.csv, report.html, report.json); pass --force to "
                           "replace them, or choose another folder\n");
  EXPECT_EQ(ReadBytes(fs::path(out) / "report.json"), report) << "a refused run touches nothing";

  const ProcessResult forced = RunPccbf({"replay", bag_, "--out", out, "--quiet", "--force"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(ReadBytes(fs::path(out) / "report.json"), report) << "the same run gives the same report";
  EXPECT_EQ(ReadBytes(fs::path(out) / "notes.txt"), "the user's");

  // whatif owns its folder the same way.
  const std::string whatif = (dir_ / "whatif").string();
  ASSERT_EQ(RunPccbf({"whatif", bag_, "--out", whatif, "--set", "cbf.gamma=0.5", "--quiet"}).exit_code, 0);
  const ProcessResult whatif_again = RunPccbf({"whatif", bag_, "--out", whatif, "--set", "cbf.gamma=0.5", "--quiet"});
  EXPECT_EQ(whatif_again.exit_code, 2) << whatif_again.err;
  EXPECT_NE(whatif_again.err.find("holds the outputs of an earlier run (whatif.json, whatif.html, runs)"),
            std::string::npos)
      << whatif_again.err;
}

TEST_F(OutputSafety, AFileOverTheSizeLimitEndsTheRunNamingItAndLeavesNoPartialFile) {
  const std::string out = (dir_ / "limited").string();
  // 4 KiB: the small CSVs fit, plans.csv (some 20 KB here) does not.
  const ProcessResult run = RunPccbfWithFileSizeLimit(4, {"replay", bag_, "--out", out, "--quiet"});
  EXPECT_EQ(run.signal, 0) << "SIGXFSZ must not end the process";
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_NE(run.err.find("pccbf: error: " + out + "/"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(": cannot write the file (File too large)"), std::string::npos) << run.err;
  EXPECT_EQ(PartialFilesIn(out), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(fs::path(out) / "report.json")) << "the report is written last, only by a whole run";

  // A bag written by `pccbf sample` over the limit: no bag, no partial bag.
  const std::string sample = (dir_ / "sample.bag").string();
  const ProcessResult sampled =
      RunPccbfWithFileSizeLimit(64, {"sample", "comparison", "--seconds", "1", "--out", sample, "--quiet"});
  EXPECT_EQ(sampled.signal, 0);
  EXPECT_EQ(sampled.exit_code, 3) << sampled.err;
  EXPECT_EQ(sampled.err.rfind("pccbf: error: " + sample + ": cannot write the bag (", 0), 0u) << sampled.err;
  EXPECT_FALSE(fs::exists(sample));
  EXPECT_EQ(PartialFilesIn(dir_.path()), std::vector<std::string>{});
}

TEST_F(OutputSafety, AFullDiskEndsEachOutputKindCleanly) {
  if (!MountTmpfs("small", 96)) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const fs::path disk = mounted_;
  // The CSVs and reports of this bag fit in 96 KiB; frames, a video or a results bag do not.
  for (const std::vector<std::string>& extra :
       std::vector<std::vector<std::string>>{{"--frames"}, {"--video"}, {"--results-bag"}}) {
    SCOPED_TRACE(extra.front());
    const std::string out = (disk / ("run" + extra.front())).string();
    std::vector<std::string> args = {"replay", bag_, "--out", out, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult run = RunPccbf(args);
    EXPECT_EQ(run.signal, 0);
    EXPECT_EQ(run.exit_code, 3) << run.err;
    EXPECT_EQ(run.err.rfind("pccbf: error: ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find(out), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("No space left on device"), std::string::npos) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_EQ(PartialFilesIn(disk), std::vector<std::string>{});
    fs::remove_all(out);
  }
}

TEST_F(OutputSafety, AReadOnlyFolderIsAUsageErrorBeforeAnyWork) {
  if (!MountTmpfs("read-only", 64, true)) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const std::string sample = (fs::path(mounted_) / "x.bag").string();
  const ProcessResult sampled = RunPccbf({"sample", "comparison", "--seconds", "1", "--out", sample, "--quiet"});
  EXPECT_EQ(sampled.exit_code, 2) << sampled.err;
  EXPECT_EQ(sampled.err,
            "pccbf: error: --out " + sample + ": cannot write in " + mounted_ + " (Read-only file system)\n");
  const std::string out = (fs::path(mounted_) / "run").string();
  const ProcessResult replayed = RunPccbf({"replay", bag_, "--out", out, "--quiet"});
  EXPECT_EQ(replayed.exit_code, 2) << replayed.err;
  EXPECT_EQ(replayed.err, "pccbf: error: --out " + out + ": cannot create the folder (Read-only file system)\n");
}

}  // namespace
}  // namespace pccbf::testing
