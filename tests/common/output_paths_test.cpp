#include "common/output_paths.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf {
namespace {

namespace fs = std::filesystem;

// The message of the kConfig error `action` throws, or "" when it throws nothing.
template <typename Action>
std::string ConfigError(Action action) {
  try {
    action();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    return e.what();
  }
  return "";
}

TEST(CheckOutputFile, NamesTheUsersPathAndWhatIsWrong) {
  testing::TempDir dir;
  const std::string folder = dir.path().string();
  EXPECT_EQ(ConfigError([&] { CheckOutputFile("--out", folder); }),
            "--out " + folder + ": is a folder; give the path of the file to write");
  const std::string nested = (dir / "missing" / "run.bag").string();
  EXPECT_EQ(ConfigError([&] { CheckOutputFile("--out", nested); }),
            "--out " + nested + ": the folder " + (dir / "missing").string() + " does not exist; create it first");
  std::ofstream(dir / "file") << "x";
  const std::string under_file = (dir / "file" / "run.bag").string();
  EXPECT_EQ(ConfigError([&] { CheckOutputFile("--out", under_file); }),
            "--out " + under_file + ": " + (dir / "file").string() + " is not a folder");
  EXPECT_EQ(ConfigError([&] { CheckOutputFile("--out", (dir / "run.bag").string()); }), "");
}

TEST(PrepareOutputFolder, ReplacesOnlyPccbfsOwnOutputsOfAnEarlierRun) {
  testing::TempDir dir;
  const fs::path out = dir / "a" / "b";
  PrepareOutputFolder("--out", out.string(), {"timeline.csv", "frames"}, EarlierRun::kRefuse);
  ASSERT_TRUE(fs::is_directory(out));
  std::ofstream(out / "timeline.csv") << "old";
  std::ofstream(out / ".timeline.csv.partial-4242") << "killed run";
  fs::create_directories(out / "frames" / "sub");
  std::ofstream(out / "notes.txt") << "the user's";
  std::ofstream(out / "timeline.csv.bak") << "the user's too";
  PrepareOutputFolder("--out", out.string(), {"timeline.csv", "frames"}, EarlierRun::kReplace);
  EXPECT_FALSE(fs::exists(out / "timeline.csv"));
  EXPECT_FALSE(fs::exists(out / ".timeline.csv.partial-4242"));
  EXPECT_FALSE(fs::exists(out / "frames"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "timeline.csv.bak"));
  EXPECT_EQ(ConfigError([&] { PrepareOutputFolder("--out", (out / "notes.txt").string(), {}, EarlierRun::kRefuse); }),
            "--out " + (out / "notes.txt").string() + ": is a file, not a folder");
}

TEST(PrepareOutputFolder, RefusesAFolderHoldingAnEarlierRunsOutputsAndTouchesNothing) {
  testing::TempDir dir;
  const fs::path out = dir / "run";
  fs::create_directories(out / "frames");
  std::ofstream(out / "report.json") << "another run's";
  std::ofstream(out / ".report.json.partial-17") << "killed run";
  EXPECT_EQ(ConfigError([&] {
              PrepareOutputFolder("--out", out.string(), {"report.json", "ticks.csv", "frames"}, EarlierRun::kRefuse);
            }),
            "--out " + out.string() +
                ": holds the outputs of an earlier run (report.json, frames); pass --force to replace them, or "
                "choose another folder");
  EXPECT_TRUE(fs::exists(out / "report.json"));
  EXPECT_TRUE(fs::exists(out / "frames"));
  EXPECT_TRUE(fs::exists(out / ".report.json.partial-17"));
  // Only the temporaries of a killed run: no run's outputs, nothing to refuse.
  fs::remove(out / "report.json");
  fs::remove(out / "frames");
  PrepareOutputFolder("--out", out.string(), {"report.json", "ticks.csv", "frames"}, EarlierRun::kRefuse);
  EXPECT_FALSE(fs::exists(out / ".report.json.partial-17"));
}

}  // namespace
}  // namespace pccbf
