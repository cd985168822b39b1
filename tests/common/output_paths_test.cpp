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

TEST(PrepareOutputFolder, RemovesOnlyPccbfsOwnOutputsOfAnEarlierRun) {
  testing::TempDir dir;
  const fs::path out = dir / "a" / "b";
  PrepareOutputFolder("--out", out.string(), {"timeline.csv", "frames"});
  ASSERT_TRUE(fs::is_directory(out));
  std::ofstream(out / "timeline.csv") << "old";
  std::ofstream(out / ".timeline.csv.partial-4242") << "killed run";
  fs::create_directories(out / "frames" / "sub");
  std::ofstream(out / "notes.txt") << "the user's";
  std::ofstream(out / "timeline.csv.bak") << "the user's too";
  PrepareOutputFolder("--out", out.string(), {"timeline.csv", "frames"});
  EXPECT_FALSE(fs::exists(out / "timeline.csv"));
  EXPECT_FALSE(fs::exists(out / ".timeline.csv.partial-4242"));
  EXPECT_FALSE(fs::exists(out / "frames"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "timeline.csv.bak"));
  EXPECT_EQ(ConfigError([&] { PrepareOutputFolder("--out", (out / "notes.txt").string(), {}); }),
            "--out " + (out / "notes.txt").string() + ": is a file, not a folder");
}

}  // namespace
}  // namespace pccbf
