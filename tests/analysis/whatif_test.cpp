#include "analysis/whatif.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.hpp"

namespace pccbf::analysis {
namespace {

using Assignments = std::vector<std::string>;

TEST(WhatIfPlan, SweepsGiveEveryCombinationTheFirstVaryingSlowestAndEachTakesTheSets) {
  const std::vector<WhatIfRun> runs =
      PlanWhatIfRuns({"mpc.horizon=20"}, {"cbf.gamma=0.3,0.5", "cbf.delta_d_m=0.4,0.5,0.6"}, "out");
  ASSERT_EQ(runs.size(), 7u);
  EXPECT_EQ(runs[0].name, "baseline");
  EXPECT_TRUE(runs[0].assignments.empty());
  EXPECT_EQ(runs[0].dir, "out/runs/baseline");
  EXPECT_EQ(runs[1].name, "variant-1");
  EXPECT_EQ(runs[1].dir, "out/runs/variant-1");
  EXPECT_EQ(runs[1].assignments, (Assignments{"mpc.horizon=20", "cbf.gamma=0.3", "cbf.delta_d_m=0.4"}));
  EXPECT_EQ(runs[3].assignments, (Assignments{"mpc.horizon=20", "cbf.gamma=0.3", "cbf.delta_d_m=0.6"}));
  EXPECT_EQ(runs[6].assignments, (Assignments{"mpc.horizon=20", "cbf.gamma=0.5", "cbf.delta_d_m=0.6"}));
}

TEST(WhatIfPlan, SetsAloneMakeOneVariant) {
  const std::vector<WhatIfRun> runs = PlanWhatIfRuns({"cbf.gamma=0.5", "cbf.delta_d_m=0.4"}, {}, "o");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].assignments, (Assignments{"cbf.gamma=0.5", "cbf.delta_d_m=0.4"}));
}

TEST(WhatIfPlan, MalformedRequestsNameTheOption) {
  const auto message = [](const Assignments& sets, const Assignments& sweeps) {
    try {
      PlanWhatIfRuns(sets, sweeps, "o");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kConfig);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({}, {}).find("nothing to compare"), std::string::npos);
  EXPECT_NE(message({"cbf.gamma"}, {}).find("--set cbf.gamma: expected key=value"), std::string::npos);
  EXPECT_NE(message({}, {"=0.3"}).find("--sweep =0.3: expected key=value,value..."), std::string::npos);
  EXPECT_NE(message({}, {"cbf.gamma=0.3,,0.5"}).find("an empty value"), std::string::npos);
  EXPECT_NE(message({}, {"cbf.gamma=0.3", "cbf.gamma=0.5"}).find("cbf.gamma is swept twice"), std::string::npos);
}

}  // namespace
}  // namespace pccbf::analysis
