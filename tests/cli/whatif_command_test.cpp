// `pccbf whatif` on a closed-loop bag written by `pccbf sample`: the baseline and its variants
// replayed in parallel, compared in whatif.json (read back here) and whatif.html.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/replay/info_test_bags.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {
namespace {

namespace fs = std::filesystem;

class WhatIf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const ProcessResult sample =
        RunPccbf({"sample", "comparison", "--driver", "pccbf", "--seconds", "3", "--out", Path("run.bag"), "--quiet"});
    ASSERT_EQ(sample.exit_code, 0) << sample.err;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }

  static nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(ReadBytes(path)); }

  static inline std::unique_ptr<TempDir> dir_;
};

TEST_F(WhatIf, ASweepComparesEachVariantWithTheBaselineDeterministically) {
  // The paper's gamma is 0.9: the first variant is the baseline again, the second is not.
  const std::vector<std::string> args = {
      "whatif",   Path("run.bag"), "--out",  Path("w1"), "--sweep", "cbf.gamma=0.9,0.3",
      "--timing", "recorded",      "--jobs", "2"};
  const ProcessResult run = RunPccbf(args);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("3/3 runs done"), std::string::npos) << run.err;
  const nlohmann::json c = ReadJson(Path("w1/whatif.json"));
  ASSERT_EQ(c["runs"].size(), 3u);
  const nlohmann::json& base = c["runs"][0];
  EXPECT_EQ(base["name"], "baseline");
  EXPECT_TRUE(base["divergence"].is_null());
  EXPECT_EQ(base["dir"], "runs/baseline");

  const nlohmann::json& same = c["runs"][1];
  EXPECT_EQ(same["assignments"], nlohmann::json::array({"cbf.gamma=0.9"}));
  EXPECT_GT(same["divergence"]["compared_ticks"].get<int>(), 10);
  EXPECT_EQ(same["divergence"]["max_v_mps"].get<double>(), 0.0);
  EXPECT_EQ(same["divergence"]["max_omega_radps"].get<double>(), 0.0);
  EXPECT_TRUE(same["divergence"]["first_diverging_s"].is_null());
  EXPECT_EQ(same["summary"], base["summary"]);

  const nlohmann::json& other = c["runs"][2];
  EXPECT_EQ(other["assignments"], nlohmann::json::array({"cbf.gamma=0.3"}));
  EXPECT_GT(other["divergence"]["max_v_mps"].get<double>() + other["divergence"]["max_omega_radps"].get<double>(),
            1e-3);
  EXPECT_FALSE(other["divergence"]["first_diverging_s"].is_null());
  // Each variant's plans, one per planned tick, N + 1 states each.
  ASSERT_FALSE(other["plans"]["t"].empty());
  EXPECT_EQ(other["plans"]["x"][0].size(), 31u);
  EXPECT_EQ(other["plans"]["t"].size(), other["plans"]["x"].size());

  // Each run is a whole replay of its own, with its report.
  for (const char* name : {"baseline", "variant-1", "variant-2"}) {
    EXPECT_TRUE(fs::exists(*dir_ / "w1" / "runs" / name / "report.html")) << name;
  }
  const std::string html = ReadBytes(Path("w1/whatif.html"));
  EXPECT_NE(html.find("uPlot"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos) << "the page must open offline";

  // The same comparison again, one run at a time: the same bytes.
  std::vector<std::string> again = args;
  again[3] = Path("w2");
  again.back() = "1";
  again.push_back("--quiet");
  const ProcessResult second = RunPccbf(again);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(ReadBytes(Path("w1/whatif.json")), ReadBytes(Path("w2/whatif.json")));
}

TEST_F(WhatIf, NothingToCompareOrABadKeyIsAUsageErrorBeforeAnyRun) {
  const ProcessResult nothing = RunPccbf({"whatif", Path("run.bag"), "--out", Path("w3")});
  EXPECT_EQ(nothing.exit_code, 2);
  EXPECT_NE(nothing.err.find("nothing to compare"), std::string::npos) << nothing.err;

  const ProcessResult bad = RunPccbf({"whatif", Path("run.bag"), "--out", Path("w4"), "--sweep", "cbf.gama=0.3,0.5"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("cbf.gama"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(*dir_ / "w4" / "runs"));

  const ProcessResult malformed = RunPccbf({"whatif", Path("run.bag"), "--out", Path("w5"), "--sweep", "cbf.gamma"});
  EXPECT_EQ(malformed.exit_code, 2);
  EXPECT_NE(malformed.err.find("--sweep cbf.gamma: expected key=value,value..."), std::string::npos) << malformed.err;
}

}  // namespace
}  // namespace pccbf::testing
