#include "common/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf {
namespace {

namespace fs = std::filesystem;
using pccbf::testing::TempDir;

std::string Read(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(AtomicFile, TheTargetAppearsOnlyOnCommit) {
  TempDir dir;
  const fs::path target = dir / "timeline.csv";
  {
    AtomicFile file(target.string());
    file.stream() << "a,b\n";
    EXPECT_FALSE(fs::exists(target));
    file.Commit();
  }
  EXPECT_EQ(Read(target), "a,b\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(AtomicFile, AnUncommittedWriteLeavesTheOldFileAndNoLeftovers) {
  TempDir dir;
  const fs::path target = dir / "report.json";
  WriteFileAtomically(target.string(), "old");
  {
    AtomicFile file(target.string());
    file.stream() << "half of a new";
  }
  EXPECT_EQ(Read(target), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(AtomicFile, AMissingFolderIsAnOutputErrorNamingThePath) {
  TempDir dir;
  const std::string target = (dir / "no-such-folder" / "x.csv").string();
  try {
    AtomicFile file(target);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kOutput);
    EXPECT_EQ(std::string(e.what()), target + ": cannot create the file (No such file or directory)");
  }
}

}  // namespace
}  // namespace pccbf
