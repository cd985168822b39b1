// `pccbf config show`, run as a binary: the output formats, the layering order, and the exit
// code 2 with one clear line for every kind of parameter mistake.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace pccbf::cli {
namespace {

using pccbf::testing::RunPccbf;

nlohmann::json ShowJson(std::vector<std::string> args) {
  args.insert(args.begin(), {"config", "show"});
  args.push_back("--json");
  const pccbf::testing::ProcessResult result = RunPccbf(args);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return nlohmann::json::parse(result.out);
}

// Runs `config show` with `args`, expects exit code 2 and returns stderr.
std::string ShowError(std::vector<std::string> args) {
  args.insert(args.begin(), {"config", "show"});
  const pccbf::testing::ProcessResult result = RunPccbf(args);
  EXPECT_EQ(result.exit_code, 2) << result.out;
  EXPECT_TRUE(result.out.empty()) << result.out;
  return result.err;
}

std::string WriteFile(const pccbf::testing::TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigShow, UpstreamWithHorizonOverride) {
  const nlohmann::json json = ShowJson({"--profile", "upstream", "--set", "mpc.horizon=20"});
  EXPECT_EQ(json.at("mpc.horizon").at("value"), 20);
  EXPECT_EQ(json.at("mpc.horizon").at("source"), "--set");
  EXPECT_EQ(json.at("mpc.horizon").at("unit"), "steps");
  EXPECT_DOUBLE_EQ(json.at("cbf.gamma").at("value").get<double>(), 0.7);
  EXPECT_EQ(json.at("cbf.gamma").at("source"), "profile:upstream");
  EXPECT_EQ(json.at("profiles"), nlohmann::json({"upstream"}));
}

TEST(ConfigShow, NegativeHorizonExitsTwoNamingTheKey) {
  EXPECT_EQ(ShowError({"--set", "mpc.horizon=-3"}),
            "pccbf: error: --set mpc.horizon=-3: mpc.horizon = -3 is out of range [1, 200]\n");
}

TEST(ConfigShow, MisspelledKeyExitsTwoSuggestingTheKey) {
  EXPECT_EQ(ShowError({"--set", "mpc.horizn=20"}),
            "pccbf: error: --set mpc.horizn=20: unknown key 'mpc.horizn'; did you mean 'mpc.horizon'?\n");
}

TEST(ConfigShow, WrongTypeAndUnknownProfileExitTwo) {
  EXPECT_EQ(ShowError({"--set", "mpc.horizon=2.5"}),
            "pccbf: error: --set mpc.horizon=2.5: mpc.horizon expects an integer, got '2.5'\n");
  EXPECT_EQ(ShowError({"--set", "cbf.gamma=abc"}),
            "pccbf: error: --set cbf.gamma=abc: cbf.gamma expects a number, got 'abc'\n");
  EXPECT_EQ(ShowError({"--profile", "husky"}),
            "pccbf: error: unknown profile 'husky'; known profiles: paper, upstream, turtlebot4, jackal\n");
}

TEST(ConfigShow, MalformedYamlNamesFileAndLine) {
  pccbf::testing::TempDir dir;
  const std::string path = WriteFile(dir, "broken.yaml", "mpc:\n  horizon: 20\n  dt_s: [0.1\n");
  const std::string err = ShowError({"--config", path});
  EXPECT_EQ(err.rfind("pccbf: error: " + path + ":4: malformed YAML: ", 0), 0u) << err;
  EXPECT_EQ(pccbf::testing::SplitLines(err).size(), 1u) << err;
}

TEST(ConfigShow, FileMistakesNameFileLineAndKey) {
  pccbf::testing::TempDir dir;
  const std::string unknown = WriteFile(dir, "unknown.yaml", "cbf:\n  gamma: 0.5\n  delta: 0.3\n");
  EXPECT_EQ(ShowError({"--config", unknown}),
            "pccbf: error: " + unknown + ":3: unknown key 'cbf.delta'; did you mean 'cbf.delta_s_m'?\n");
  const std::string range = WriteFile(dir, "range.yaml", "mpc:\n  horizon: 0\n");
  EXPECT_EQ(ShowError({"--config", range}),
            "pccbf: error: " + range + ":2: mpc.horizon = 0 is out of range [1, 200]\n");
}

// A switch that nothing honours is not offered: the renderer adds its switches when it writes them.
TEST(ConfigShow, TheReportOffersNoSwitchForOutputsNothingWrites) {
  const nlohmann::json json = ShowJson({});
  EXPECT_TRUE(json.contains("report.near_collision_distance_m"));
  for (const char* key : {"report.write_video", "report.write_frames", "report.write_results_bag"}) {
    EXPECT_FALSE(json.contains(key)) << key;
    EXPECT_EQ(ShowError({"--set", std::string(key) + "=true"}).rfind(
                  "pccbf: error: --set " + std::string(key) + "=true: unknown key '" + key + "'", 0),
              0u)
        << key;
  }
  pccbf::testing::TempDir dir;
  const pccbf::testing::ProcessResult replay = RunPccbf(
      {"replay", (dir / "any.bag").string(), "--out", (dir / "out").string(), "--set", "report.write_video=true"});
  EXPECT_EQ(replay.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

// The README's exit codes: a missing file is unusable input (1), as a missing bag is.
TEST(ConfigShow, AMissingConfigFileExitsOne) {
  pccbf::testing::TempDir dir;
  const std::string missing = (dir / "missing.yaml").string();
  const pccbf::testing::ProcessResult result = RunPccbf({"config", "show", "--config", missing});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err, "pccbf: error: " + missing + ": no such config file; check the path\n");
  const pccbf::testing::ProcessResult replay =
      RunPccbf({"replay", (dir / "missing.bag").string(), "--out", (dir / "out").string(), "--config", missing});
  EXPECT_EQ(replay.exit_code, 1);
  EXPECT_EQ(replay.err, "pccbf: error: " + missing + ": no such config file; check the path\n");
}

TEST(ConfigShow, FileBeatsProfileAndSetBeatsFile) {
  pccbf::testing::TempDir dir;
  const std::string path = WriteFile(dir, "what-if.yaml", "cbf:\n  gamma: 0.5\n  delta_d_m: 0.6\n");
  const nlohmann::json json =
      ShowJson({"--profile", "upstream", "--config", path, "--set", "cbf.delta_d_m=0.55"});
  EXPECT_DOUBLE_EQ(json.at("cbf.gamma").at("value").get<double>(), 0.5);
  EXPECT_EQ(json.at("cbf.gamma").at("source"), "file:" + path + ":2");
  EXPECT_DOUBLE_EQ(json.at("cbf.delta_d_m").at("value").get<double>(), 0.55);
  EXPECT_EQ(json.at("cbf.delta_d_m").at("source"), "--set");
  EXPECT_DOUBLE_EQ(json.at("cbf.delta_s_m").at("value").get<double>(), 0.333);
  EXPECT_EQ(json.at("cbf.delta_s_m").at("source"), "profile:upstream");
  // Profiles apply in the order named: the later one wins.
  const nlohmann::json robots = ShowJson({"--profile", "jackal", "--profile", "turtlebot4"});
  EXPECT_DOUBLE_EQ(robots.at("robot.max_linear_mps").at("value").get<double>(), 0.3);
  EXPECT_EQ(robots.at("profiles"), nlohmann::json({"jackal", "turtlebot4"}));
}

TEST(ConfigShow, TextShowsValueUnitSourceAndDoc) {
  const pccbf::testing::ProcessResult result = RunPccbf({"config", "show"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::string> lines = pccbf::testing::SplitLines(result.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "# profiles: paper");
  bool found = false;
  for (const std::string& line : lines) {
    if (line.rfind("mpc.horizon ", 0) != 0) continue;
    found = true;
    EXPECT_NE(line.find(" = 30  [steps]  (profile:paper)  \u2014 Prediction horizon N, eq. (8)"), std::string::npos)
        << line;
  }
  EXPECT_TRUE(found);
}

TEST(ConfigShow, YamlOutputReadsBackAsAConfigFile) {
  pccbf::testing::TempDir dir;
  const pccbf::testing::ProcessResult dumped =
      RunPccbf({"config", "show", "--profile", "upstream", "--set", "mpc.horizon=12", "--yaml"});
  ASSERT_EQ(dumped.exit_code, 0) << dumped.err;
  const std::string path = WriteFile(dir, "dump.yaml", dumped.out);
  const nlohmann::json original = ShowJson({"--profile", "upstream", "--set", "mpc.horizon=12"});
  const nlohmann::json reread = ShowJson({"--config", path});
  ASSERT_EQ(reread.size(), original.size());
  for (const auto& [key, item] : original.items()) {
    if (key == "profiles") continue;
    EXPECT_EQ(reread.at(key).at("value"), item.at("value")) << key;
  }
}

}  // namespace
}  // namespace pccbf::cli
