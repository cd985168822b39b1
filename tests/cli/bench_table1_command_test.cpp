// `pccbf bench table1`: a 3-run Table I of real closed-loop runs of the three planners in the
// comparison world, and the errors for bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/test_support.hpp"

namespace pccbf::cli {
namespace {

namespace fs = std::filesystem;
using testing::RunPccbf;
using testing::TempDir;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(BenchTable1Command, ThreeRunsPerMethodGiveTheTableItsJsonAndThePathsPlot) {
  TempDir dir;
  const fs::path out = dir / "table1";
  const testing::ProcessResult result =
      RunPccbf({"bench", "table1", "--out", out.string(), "--runs", "3", "--seed", "1", "--no-video"}, 900.0);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("bench table1: 9/9 runs done"), std::string::npos) << result.err;
  ASSERT_TRUE(fs::exists(out / "paths.png"));
  const nlohmann::json json = nlohmann::json::parse(ReadText(out / "table1.json"));
  ASSERT_EQ(json["methods"].size(), 3u);
  ASSERT_EQ(json["runs"].size(), 9u);
  EXPECT_EQ(json["scenario"], "comparison");
  EXPECT_EQ(json["methods"][0]["method"], "pccbf");
  // Ours reaches the goal without contact in every run of seed 1, so its figures are the
  // reference (1.000) of the relative ones.
  EXPECT_EQ(json["methods"][0]["successes"], 3);
  EXPECT_DOUBLE_EQ(json["methods"][0]["relative_path_length"].get<double>(), 1.0);
  for (const auto& run : json["runs"]) {
    EXPECT_TRUE(fs::exists(out / run["dir"].get<std::string>() / "report.json")) << run.dump();
    EXPECT_TRUE(fs::exists(out / run["dir"].get<std::string>() / "outcome.json")) << run.dump();
    EXPECT_FALSE(fs::exists(out / run["dir"].get<std::string>() / "run.bag")) << run.dump();
  }
  const std::string md = ReadText(out / "table1.md");
  EXPECT_NE(md.find("| Ours *paper* | 0.327 | 1.000 | 1.00 | 16.10 | 100% |"), std::string::npos) << md;
  EXPECT_NE(md.find("## What came out"), std::string::npos) << md;
}

TEST(BenchTable1Command, ABadScenarioFileIsAUsageErrorNamingTheFileAndField) {
  TempDir dir;
  const fs::path world = dir / "world.yaml";
  std::ofstream(world.string()) << "name: w\nrobot: {profile: jackal, goal_m: [15]}\n";
  const testing::ProcessResult result =
      RunPccbf({"bench", "table1", "--out", (dir / "out").string(), "--scenario", world.string()});
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find(world.string() + ":2: field 'robot.goal_m'"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(BenchTable1Command, ABadParameterIsAUsageErrorBeforeAnyRun) {
  TempDir dir;
  const testing::ProcessResult result =
      RunPccbf({"bench", "table1", "--out", (dir / "out").string(), "--set", "dcbf_nmpc.cluster_radius_m=-1"});
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("dcbf_nmpc.cluster_radius_m"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(BenchTable1Command, AnUnknownMethodIsRefused) {
  TempDir dir;
  const testing::ProcessResult result = RunPccbf({"bench", "table1-run", "--out", (dir / "r").string(), "--scenario",
                                                  "comparison", "--method", "rrt", "--index", "0"});
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("rrt"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace pccbf::cli
