// `pccbf bench perception`, run as a binary on a short bag that `pccbf sample` wrote.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace pccbf::cli {
namespace {

using nlohmann::json;
using pccbf::testing::ProcessResult;
using pccbf::testing::RunPccbf;
using pccbf::testing::TempDir;

std::string SampleBag(const TempDir& dir) {
  const std::string bag = (dir / "crossing.bag").string();
  const ProcessResult sample = RunPccbf({"sample", "crossing", "--seconds", "2", "--out", bag, "--quiet"});
  EXPECT_EQ(sample.exit_code, 0) << sample.err;
  return bag;
}

TEST(BenchCommand, JsonHasOneRunPerDefaultProfileWithEveryFigure) {
  TempDir dir;
  const std::string bag = SampleBag(dir);
  const ProcessResult run = RunPccbf({"bench", "perception", bag, "--json", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const json document = json::parse(run.out);
  EXPECT_EQ(document.at("bag"), bag);
  const json& runs = document.at("runs");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].at("label"), "paper");
  EXPECT_EQ(runs[1].at("label"), "upstream");
  for (const json& r : runs) {
    EXPECT_GT(r.at("perception_ticks").get<int>(), 20);  // 15 Hz for 2 s.
    EXPECT_EQ(r.at("frame_px"), json::array({640, 360}));
    EXPECT_EQ(r.at("tracking").at("pedestrians"), 1);
    EXPECT_EQ(r.at("tracking").at("per_pedestrian")[0].at("name"), "crosser");
    // The table's surface is in view from the start.
    EXPECT_GT(r.at("static_map").at("surface_voxels_seen").get<int>(), 0);
    const double recall = r.at("static_map").at("recall");
    EXPECT_GE(recall, 0.0);
    EXPECT_LE(recall, 1.0);
    EXPECT_GT(r.at("wall_time_ms").at("total").at("median").get<double>(), 0.0);
    ASSERT_EQ(r.at("goals").size(), 8u);
    EXPECT_EQ(r.at("goals")[0].at("name"), "position error median");
    EXPECT_EQ(r.at("goals")[3].at("goal"), ">= 90");
  }
}

TEST(BenchCommand, TableNamesEachGoalForTheChosenProfile) {
  TempDir dir;
  const std::string bag = SampleBag(dir);
  const ProcessResult run =
      RunPccbf({"bench", "perception", bag, "--profile", "paper", "--set", "map.voxel_filter_min_points=3", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = testing::SplitLines(run.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0].rfind("profile paper --set map.voxel_filter_min_points=3: 2.0 s replayed", 0), 0u) << lines[0];
  EXPECT_NE(run.out.find("static recall"), std::string::npos);
  EXPECT_NE(run.out.find("goal >= 90"), std::string::npos);
  EXPECT_EQ(run.out.find("profile upstream"), std::string::npos);
}

// --profile layers as in replay; each --compare P is a run of its own over those layers.
TEST(BenchCommand, ProfilesLayerAndEachCompareIsARun) {
  TempDir dir;
  const std::string bag = SampleBag(dir);
  const ProcessResult layered =
      RunPccbf({"bench", "perception", bag, "--profile", "upstream", "--profile", "turtlebot4", "--json", "--quiet"});
  ASSERT_EQ(layered.exit_code, 0) << layered.err;
  const json one = json::parse(layered.out).at("runs");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].at("label"), "upstream+turtlebot4");
  EXPECT_EQ(one[0].at("profiles"), json::array({"upstream", "turtlebot4"}));

  const ProcessResult compared = RunPccbf(
      {"bench", "perception", bag, "--profile", "turtlebot4", "--compare", "paper", "--compare", "upstream", "--json",
       "--quiet"});
  ASSERT_EQ(compared.exit_code, 0) << compared.err;
  const json two = json::parse(compared.out).at("runs");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].at("profiles"), json::array({"turtlebot4", "paper"}));
  EXPECT_EQ(two[1].at("profiles"), json::array({"turtlebot4", "upstream"}));
}

TEST(BenchCommand, MissingBagAndBadKeysAreErrors) {
  TempDir dir;
  const std::string bag = SampleBag(dir);
  ProcessResult run = RunPccbf({"bench", "perception", bag, "--set", "map.voxel_filter_min=3", "--quiet"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.rfind("pccbf: error: --set map.voxel_filter_min=3: unknown key", 0), 0u) << run.err;
  run = RunPccbf({"bench", "perception", (dir / "missing.bag").string(), "--quiet"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.out, "");
  run = RunPccbf({"bench"});
  EXPECT_EQ(run.exit_code, 2);
  run = RunPccbf({"bench", "perception", bag, "--camera-ns", "/robot2/zed2i/zed_node", "--quiet"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "pccbf: error: --camera-ns /robot2/zed2i/zed_node: the bag has no camera topics under "
            "/robot2/zed2i/zed_node/; did you mean --camera-ns /zed2i/zed_node?\n");
}

TEST(BenchPlanner, JsonHasAWarmAndAColdRunWithEveryFigure) {
  TempDir dir;
  const std::string bag = SampleBag(dir);
  const ProcessResult run = RunPccbf({"bench", "planner", bag, "--profile", "turtlebot4", "--set", "mpc.goal_x_m=6",
                                      "--json", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const json document = json::parse(run.out);
  const json& runs = document.at("runs");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_TRUE(runs[0].at("warm_start").get<bool>());
  EXPECT_FALSE(runs[1].at("warm_start").get<bool>());
  for (const json& r : runs) {
    EXPECT_EQ(r.at("horizon"), 30);
    // 2 s at 0.1 s from the first depth frame.
    EXPECT_GE(r.at("ticks").get<int>(), 19);
    EXPECT_EQ(r.at("solve_ms").at("count"), r.at("planned"));
    const json& solve = r.at("solve_ms");
    EXPECT_GT(solve.at("median").get<double>(), 0.0);
    EXPECT_LE(solve.at("median").get<double>(), solve.at("p95").get<double>());
    EXPECT_LE(solve.at("p95").get<double>(), solve.at("p99").get<double>());
    EXPECT_LE(solve.at("p99").get<double>(), solve.at("max").get<double>());
    EXPECT_GE(r.at("iterations").at("median").get<double>(), 1.0);
    // MUMPS factorises and solves in every iteration: a real share of the time, never all of it.
    EXPECT_GT(r.at("linear_solver_share").get<double>(), 0.0);
    EXPECT_LT(r.at("linear_solver_share").get<double>(), 1.0);
    EXPECT_EQ(r.at("goals")[0].at("name"), "solve median");
  }
  // Iterations are deterministic; a cold start from zeros needs more of them than the warm start.
  EXPECT_GT(runs[1].at("iterations").at("median").get<double>(), runs[0].at("iterations").at("median").get<double>());
}

}  // namespace
}  // namespace pccbf::cli
