#include "analysis/table1.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::analysis {
namespace {

namespace fs = std::filesystem;

Table1Run Run(const std::string& method, int index, bool success, double clearance, double length, double smooth,
              double time, bool contact) {
  Table1Run run;
  run.method = method;
  run.index = index;
  run.dir = "runs/" + method + "/" + std::to_string(index);
  run.metrics.has_ground_truth = true;
  run.metrics.success = success;
  run.metrics.goal_reached = success;
  run.metrics.min_obstacle_distance_m = clearance;
  run.metrics.path_length_m = length;
  run.metrics.smoothness_per_m2 = smooth;
  run.metrics.time_to_goal_s = success ? time : std::nan("");
  run.outcome.min_centre_clearance_m = clearance + 0.3;
  if (contact) run.outcome.contacts.push_back({4.25, {2.3, -0.1}, "table 0"});
  run.outcome.path_m = {{0.0, 0.0}, {2.3, -0.1}};
  return run;
}

std::vector<Table1Run> Runs() {
  return {Run("pccbf", 0, true, 0.1, 15.0, 10.0, 14.0, false),
          Run("pccbf", 1, true, 0.3, 16.0, 30.0, 16.0, false),
          Run("dcbf_nmpc", 0, true, 0.5, 17.0, 40.0, 20.0, false),
          Run("dcbf_nmpc", 1, false, 0.0, 3.0, 1.0, 0.0, true),
          Run("depth_cbf_qp", 0, false, 0.0, 2.0, 1.0, 0.0, true),
          Run("depth_cbf_qp", 1, false, 0.2, 9.0, 1.0, 0.0, false)};
}

TEST(Table1, RowsAverageSuccessfulRunsAndAreRelativeToOurs) {
  const std::vector<Table1Row> rows = SummarizeTable1(Runs());
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].method.label, "Ours");
  EXPECT_DOUBLE_EQ(rows[0].success_rate, 1.0);
  EXPECT_DOUBLE_EQ(rows[0].mu_d_m, 0.2);
  EXPECT_DOUBLE_EQ(rows[0].mu_d_centre_m, 0.5);
  EXPECT_DOUBLE_EQ(rows[0].relative_path_length, 1.0);
  EXPECT_DOUBLE_EQ(rows[0].mu_t_s, 15.0);
  // DCBF-NMPC: one success of two, its figures from that run alone, over ours' means
  // (15.5 m, 20 1/m^2).
  EXPECT_DOUBLE_EQ(rows[1].success_rate, 0.5);
  EXPECT_DOUBLE_EQ(rows[1].mu_d_m, 0.5);
  EXPECT_DOUBLE_EQ(rows[1].relative_path_length, 17.0 / 15.5);
  EXPECT_DOUBLE_EQ(rows[1].relative_smoothness, 2.0);
  EXPECT_EQ(rows[1].contacts, 1);
  EXPECT_DOUBLE_EQ(rows[1].min_clearance_m, 0.0);
  // Depth-CBF-QP: no success, nothing to average.
  EXPECT_EQ(rows[2].successes, 0);
  EXPECT_EQ(rows[2].contacts, 1);
  EXPECT_EQ(rows[2].goal_not_reached, 1);
  EXPECT_TRUE(std::isnan(rows[2].mu_d_m));
  EXPECT_TRUE(std::isnan(rows[2].relative_path_length));
}

TEST(Table1, MarkdownHasThePapersLayoutAndSaysWhatCameOut) {
  const std::vector<Table1Run> runs = Runs();
  const std::string md = Table1Markdown({"comparison", 2, 5, 60.0}, SummarizeTable1(runs), runs);
  EXPECT_NE(md.find("| Algorithms | μ_d [m] ↓ | μ̂_l ↓ | μ̂_s ↓ | μ_t [s] ↓ | μ ↑ |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Ours | 0.200 | 1.000 | 1.00 | 15.00 | 100% | 0.500 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Ours *paper* | 0.327 | 1.000 | 1.00 | 16.10 | 100% | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Depth-CBF-QP | 0 (collided) | - | - | - | 0% |"), std::string::npos) << md;
  EXPECT_NE(md.find("run 001: contact with table 0 at t = 4.25 s, robot at (2.30, -0.10) m"), std::string::npos) << md;
  EXPECT_NE(md.find("- ours 100% success: **met** (100%)"), std::string::npos) << md;
  EXPECT_NE(md.find("- Depth-CBF-QP fails: **met** (2 of 2 runs failed)"), std::string::npos) << md;
}

TEST(Table1, JsonIsTheSameForTheSameRuns) {
  const std::vector<Table1Run> runs = Runs();
  const Table1Setup setup{"comparison", 2, 5, 60.0};
  const std::string a = Table1Json(setup, SummarizeTable1(runs), runs).dump();
  const std::string b = Table1Json(setup, SummarizeTable1(runs), runs).dump();
  EXPECT_EQ(a, b);
  const nlohmann::ordered_json json = nlohmann::ordered_json::parse(a);
  EXPECT_TRUE(json["methods"][2]["mu_d_m"].is_null());
  EXPECT_EQ(json["runs"][3]["outcome"], "contact");
  EXPECT_EQ(json["runs"][5]["outcome"], "timeout");
}

TEST(Table1, OutcomeAndReportReadBack) {
  testing::TempDir dir;
  const fs::path run_dir = dir / "runs" / "pccbf" / "000";
  fs::create_directories(run_dir);
  Table1Outcome outcome;
  outcome.seconds = 15.5;
  outcome.goal_time_s = 14.25;
  outcome.min_centre_clearance_m = 0.41;
  outcome.contacts.push_back({3.5, {1.0, -2.0}, "pedestrian actor2"});
  outcome.path_m = {{0.0, 0.0}, {1.0, 0.5}};
  WriteTable1Outcome(run_dir.string(), outcome);
  std::ofstream((run_dir / "report.json").string())
      << R"({"summary": {"metrics": {"ground_truth": true, "min_obstacle_distance_m": 0.07, "path_length_m": 15.2,
            "smoothness_per_m2": 17.5, "goal_reached": true, "time_to_goal_s": 14.2, "contacts": 0, "success": true}},
            "events": [{"min_clearance_m": 0.3, "causes": []},
                       {"min_clearance_m": 0.0, "causes": [{"code": "not_tracked", "evidence": "no track"}]}]})";
  const Table1Run run = ReadTable1Run(dir.path().string(), "runs/pccbf/000", "pccbf", 0);
  EXPECT_DOUBLE_EQ(run.metrics.min_obstacle_distance_m, 0.07);
  EXPECT_TRUE(run.metrics.success);
  EXPECT_DOUBLE_EQ(run.outcome.goal_time_s, 14.25);
  EXPECT_DOUBLE_EQ(run.outcome.min_centre_clearance_m, 0.41);
  ASSERT_EQ(run.outcome.contacts.size(), 1u);
  EXPECT_EQ(run.outcome.contacts[0].what, "pedestrian actor2");
  EXPECT_EQ(run.outcome.path_m.size(), 2u);
  EXPECT_EQ(run.worst_event_causes, std::vector<std::string>{"not_tracked: no track"});
}

TEST(Table1, AMissingKeyNamesTheFileAndTheKey) {
  testing::TempDir dir;
  const fs::path run_dir = dir / "r";
  fs::create_directories(run_dir);
  std::ofstream((run_dir / "report.json").string()) << R"({"summary": {"metrics": {"ground_truth": true}}, "events": []})";
  try {
    ReadTable1Run(dir.path().string(), "r", "pccbf", 0);
    FAIL() << "read a report without min_obstacle_distance_m";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (run_dir / "report.json").string() + ": key 'min_obstacle_distance_m' missing or not a number");
  }
}

}  // namespace
}  // namespace pccbf::analysis
