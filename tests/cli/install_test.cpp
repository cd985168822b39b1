// The shipped FastestDet model found without --set detector.model_path, from the build tree and
// from an installed prefix (`cmake --install`), with the working directory anywhere.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace pccbf::cli {
namespace {

namespace fs = std::filesystem;
using pccbf::testing::BuildDir;
using pccbf::testing::PccbfBinary;
using pccbf::testing::ProcessResult;
using pccbf::testing::RunProcessIn;
using pccbf::testing::TempDir;

// `config show --json`'s entry for detector.model_path, run by `binary` in `working_dir`.
nlohmann::json ModelPathEntry(const fs::path& binary, const fs::path& working_dir) {
  const ProcessResult shown = RunProcessIn(working_dir, {binary.string(), "config", "show", "--json"});
  EXPECT_EQ(shown.exit_code, 0) << shown.err;
  return nlohmann::json::parse(shown.out).at("detector.model_path");
}

// Samples a 1 s bag and replays it with FastestDet as the person source, all from `working_dir`.
void ExpectFastestDetReplayRuns(const fs::path& binary, const fs::path& working_dir, const TempDir& dir) {
  const std::string bag = (dir / "run.bag").string();
  const ProcessResult sampled = RunProcessIn(
      working_dir, {binary.string(), "sample", "comparison", "--seconds", "1", "--out", bag, "--quiet"}, 300);
  ASSERT_EQ(sampled.exit_code, 0) << sampled.err;
  const ProcessResult replayed = RunProcessIn(
      working_dir, {binary.string(), "replay", bag, "--out", (dir / "replay").string(), "--set",
                    "detector.person_source=fastestdet", "--quiet"}, 300);
  EXPECT_EQ(replayed.exit_code, 0) << replayed.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "replay" / "timeline.csv"));
}

TEST(Install, BuildTreeBinaryFindsTheShippedModel) {
  const nlohmann::json entry = ModelPathEntry(PccbfBinary(), "/");
  const fs::path expected = BuildDir() / "share/pccbf/models/fastestdet/FastestDet.onnx";
  EXPECT_EQ(entry.at("value"), expected.string());
  EXPECT_EQ(entry.at("source"), "shipped");
  EXPECT_TRUE(fs::is_regular_file(expected));
  TempDir dir;
  ExpectFastestDetReplayRuns(PccbfBinary(), dir.path(), dir);
}

TEST(Install, InstalledBinaryRunsFromAnyFolderWithItsOwnModel) {
  TempDir dir;
  const fs::path prefix = dir / "prefix";
  const ProcessResult installed = RunProcessIn(
      "/", {"/usr/bin/cmake", "--install", BuildDir().string(), "--prefix", prefix.string()}, 300);
  ASSERT_EQ(installed.exit_code, 0) << installed.out << installed.err;
  const fs::path model = prefix / "share/pccbf/models/fastestdet/FastestDet.onnx";
  ASSERT_TRUE(fs::is_regular_file(model));
  EXPECT_TRUE(fs::is_regular_file(prefix / "share/pccbf/models/fastestdet/LICENSE.md"));
  // The report's chart library, with its licence.
  EXPECT_TRUE(fs::is_regular_file(prefix / "share/pccbf/uplot/uPlot.iife.min.js"));
  EXPECT_TRUE(fs::is_regular_file(prefix / "share/pccbf/uplot/LICENSE"));

  const fs::path binary = prefix / "bin" / "pccbf";
  const nlohmann::json entry = ModelPathEntry(binary, "/");
  EXPECT_EQ(entry.at("value"), model.string());
  EXPECT_EQ(entry.at("source"), "shipped");
  ExpectFastestDetReplayRuns(binary, "/", dir);

  // A user override still wins, and a missing model is named.
  const ProcessResult missing = RunProcessIn(
      dir.path(), {binary.string(), "replay", (dir / "run.bag").string(), "--out", (dir / "again").string(),
                   "--set", "detector.person_source=fastestdet", "--set", "detector.model_path=/nowhere/fd.onnx",
                   "--quiet"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/nowhere/fd.onnx"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace pccbf::cli
