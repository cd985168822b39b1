#include "analysis/ticks_csv.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::analysis {
namespace {

// The ground-truth columns are the last four of a row; the names are quoted when they must be.
TEST(TicksCsv, GroundTruthColumnsAreEmptyWithoutItAndQuoteNamesThatNeedIt) {
  testing::TempDir dir;
  TicksCsvWriter writer(dir.path().string());
  const pipeline::PlanResult plan;
  PlannerTick without{1000, 0, false, "no perception output yet", nullptr, plan};
  writer.Write(without);
  TruthClearance truth;
  truth.static_m = 1.25;
  truth.static_name = "table 0";
  truth.pedestrian_m = 0.5;
  truth.pedestrian_name = "Smith, \"Jo\"";
  PlannerTick with{2000, 1, false, "no perception output yet", nullptr, plan};
  with.truth = &truth;
  writer.Write(with);
  TruthClearance nobody;  // No pedestrian in the bag: its two columns stay empty.
  nobody.static_m = 0.75;
  nobody.static_name = "box 1";
  with.truth = &nobody;
  writer.Write(with);
  writer.Close();

  const std::vector<std::string> lines = testing::SplitLines(testing::ReadBytes(dir.path() / "ticks.csv"));
  ASSERT_EQ(lines.size(), 4u);
  const std::string truth_header =
      "truth_static_clearance_m,truth_static,truth_pedestrian_clearance_m,truth_pedestrian";
  ASSERT_GT(lines[0].size(), truth_header.size());
  EXPECT_EQ(lines[0].substr(lines[0].size() - truth_header.size()), truth_header);
  // Without ground truth: as many fields as the header, the last four empty.
  EXPECT_EQ(std::count(lines[1].begin(), lines[1].end(), ','), std::count(lines[0].begin(), lines[0].end(), ','));
  const std::string first = "1000,0";
  ASSERT_EQ(lines[1].substr(lines[1].size() - 3), ",,,");
  // The columns between the tick's number and the truth, the same for the three ticks.
  const std::string middle = lines[1].substr(first.size(), lines[1].size() - first.size() - 3);
  EXPECT_EQ(lines[1], first + middle + ",,,");
  EXPECT_EQ(lines[2], "2000,1" + middle + "1.25,table 0,0.5,\"Smith, \"\"Jo\"\"\"");
  EXPECT_EQ(lines[3], "2000,1" + middle + "0.75,box 1,,");
}

}  // namespace
}  // namespace pccbf::analysis
