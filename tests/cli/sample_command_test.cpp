// `pccbf sample`: the built binary writes a bag that `rosbag info` and `pccbf info` read, with
// every ZED2i input present; listing, and the errors' exit codes and messages.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/interrupt.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::cli {
namespace {

using testing::RunPccbf;
using testing::TempDir;

TEST(SampleCommand, ListNamesTheBuiltinScenarios) {
  const testing::ProcessResult result = RunPccbf({"sample", "--list"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::string> lines = testing::SplitLines(result.out);
  ASSERT_EQ(lines.size(), 7u) << result.out;
  EXPECT_EQ(lines[0].rfind("comparison ", 0), 0u);
  EXPECT_EQ(lines[1].rfind("blackboard ", 0), 0u);
  EXPECT_EQ(lines[2].rfind("crossing ", 0), 0u);
  EXPECT_EQ(lines[3].rfind("dense ", 0), 0u);
  EXPECT_EQ(lines[4].rfind("hallway ", 0), 0u);
  EXPECT_EQ(lines[5].rfind("corridor ", 0), 0u);
  EXPECT_EQ(lines[6].rfind("corner ", 0), 0u);
}

TEST(SampleCommand, WritesABagThatInfoReadsWithEveryInputPresent) {
  TempDir dir;
  const std::string bag = (dir / "comparison.bag").string();
  const testing::ProcessResult run =
      RunPccbf({"sample", "comparison", "--out", bag, "--seconds", "0.5", "--seed", "4"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("pccbf: wrote " + bag), std::string::npos) << run.err;
  EXPECT_TRUE(std::filesystem::exists(bag));
  EXPECT_FALSE(std::filesystem::exists(dir / ".comparison.bag.partial"));

  const testing::ProcessResult rosbag = testing::RunProcess({"/usr/bin/python3", "/usr/bin/rosbag", "info", bag});
  EXPECT_EQ(rosbag.exit_code, 0) << rosbag.err;

  const testing::ProcessResult info = RunPccbf({"info", "--json", bag});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json report = nlohmann::json::parse(info.out);
  const nlohmann::json& zed = report.at("zed2i");
  EXPECT_EQ(zed.at("prefix"), "/zed2i/zed_node/");
  EXPECT_TRUE(zed.at("can_replay").get<bool>());
  EXPECT_TRUE(zed.at("missing").empty()) << zed.dump(2);
  for (const nlohmann::json& role : zed.at("roles")) {
    EXPECT_TRUE(role.at("present").get<bool>()) << role.dump();
  }
  EXPECT_EQ(report.at("compression"), "lz4");
}

TEST(SampleCommand, CompressedUsesTheCompressedVariants) {
  TempDir dir;
  const std::string bag = (dir / "c.bag").string();
  const testing::ProcessResult run =
      RunPccbf({"sample", "crossing", "--out", bag, "--seconds", "0.2", "--compressed", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  const testing::ProcessResult info = RunPccbf({"info", "--json", bag});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json report = nlohmann::json::parse(info.out);
  for (const nlohmann::json& role : report.at("zed2i").at("roles")) {
    if (role.at("role") == "depth") {
      EXPECT_EQ(role.at("topic"), "/zed2i/zed_node/depth/depth_registered/compressedDepth");
    }
    if (role.at("role") == "color") {
      EXPECT_EQ(role.at("topic"), "/zed2i/zed_node/rgb/image_rect_color/compressed");
    }
  }
}

std::string FileBytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

TEST(SampleCommand, StereoDepthModelGivesTheSameBytesForTheSameSeed) {
  TempDir dir;
  const auto sample = [&dir](const std::string& name, const std::string& model, const std::string& seed) {
    const std::string bag = (dir / name).string();
    const testing::ProcessResult run = RunPccbf(
        {"sample", "crossing", "--out", bag, "--seconds", "0.3", "--seed", seed, "--depth-model", model, "--quiet"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return FileBytes(bag);
  };
  const std::string a = sample("a.bag", "stereo", "3");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(sample("b.bag", "stereo", "3"), a);
  EXPECT_NE(sample("c.bag", "stereo", "4"), a);
  EXPECT_NE(sample("d.bag", "exact_noise", "3"), a);
  const testing::ProcessResult bad =
      RunPccbf({"sample", "crossing", "--out", (dir / "x.bag").string(), "--depth-model", "lidar"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "pccbf: error: sample: --depth-model must be exact_noise or stereo, got lidar\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.bag"));
}

TEST(SampleCommand, UnknownScenarioListsTheKnownOnes) {
  TempDir dir;
  const testing::ProcessResult result =
      RunPccbf({"sample", "warehouse", "--out", (dir / "x.bag").string()});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err,
            "pccbf: error: scenario 'warehouse' is not a built-in scenario (known: comparison, "
            "blackboard, crossing, dense, hallway, corridor, corner) nor a .yaml file\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.bag"));
}

TEST(SampleCommand, BadScenarioFileNamesFileAndLine) {
  TempDir dir;
  const std::string yaml = (dir / "world.yaml").string();
  std::ofstream(yaml) << "name: world\nrobot:\n  profile: jackal\n  goal_m: [1, 2, 3]\n";
  const testing::ProcessResult result =
      RunPccbf({"sample", yaml, "--out", (dir / "x.bag").string()});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err.rfind("pccbf: error: " + yaml + ":4:", 0), 0u) << result.err;
  EXPECT_NE(result.err.find("robot.goal_m"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.bag"));
}

TEST(SampleCommand, OptionValuesAreCheckedAndTheLineSaysWhatIsExpected) {
  TempDir dir;
  const std::string bag = (dir / "x.bag").string();
  testing::ProcessResult result = RunPccbf({"sample", "crossing", "--seconds", "abc", "--out", bag});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err,
            "pccbf: error: pccbf sample: --seconds: expected a number of seconds >= 0, got 'abc' (see pccbf sample "
            "--help)\n");
  // A negative seed used to wrap around to 2^64 - 3.
  result = RunPccbf({"sample", "crossing", "--seed", "-3", "--out", bag});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err,
            "pccbf: error: pccbf sample: --seed: expected a whole number >= 0, got '-3' (see pccbf sample --help)\n");
  result = RunPccbf({"sample", "crossing", "--driver", "joystick", "--out", bag});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err.rfind("pccbf: error: pccbf sample: --driver: expected one of ", 0), 0u) << result.err;
  EXPECT_NE(result.err.find("got 'joystick'"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(bag));
}

// A 10-minute run that could never be written fails at once, naming the path the user gave.
TEST(SampleCommand, AnUnwritableOutPathFailsBeforeTheRun) {
  TempDir dir;
  testing::ProcessResult result = RunPccbf({"sample", "comparison", "--seconds", "600", "--out", dir.path().string()}, 30.0);
  EXPECT_FALSE(result.timed_out);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err, "pccbf: error: --out " + dir.path().string() + ": is a folder; give the path of the file to write\n");
  const std::string nested = (dir / "runs" / "x.bag").string();
  result = RunPccbf({"sample", "comparison", "--seconds", "600", "--out", nested}, 30.0);
  EXPECT_FALSE(result.timed_out);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err, "pccbf: error: --out " + nested + ": the folder " + (dir / "runs").string() +
                            " does not exist; create it first\n");
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(SampleCommand, AnInterruptedRunLeavesNoPartialBag) {
  for (const int signal_number : {SIGINT, SIGTERM}) {
    TempDir dir;
    std::filesystem::path partial;
    const testing::Interrupted run = testing::InterruptPccbfWhen(
        {"sample", "comparison", "--seconds", "60", "--out", (dir / "x.bag").string()},
        [&](pid_t pid) { return partial = dir / (".x.bag.partial-" + std::to_string(pid)); }, signal_number);
    ASSERT_TRUE(run.appeared);
    ASSERT_TRUE(WIFSIGNALED(run.status)) << run.status;
    EXPECT_EQ(WTERMSIG(run.status), signal_number);
    EXPECT_FALSE(std::filesystem::exists(partial));
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  }
}

// The closed loop through the binary: the summary names the replay that repeats it, and that
// replay with --timing recorded reproduces every /cmd_vel exactly.
TEST(SampleCommand, PccbfDriverWritesABagWhoseRecordedReplayRepeatsEveryCommand) {
  TempDir dir;
  const std::string bag = (dir / "loop.bag").string();
  const testing::ProcessResult run =
      RunPccbf({"sample", "blackboard", "--driver", "pccbf", "--seconds", "2", "--seed", "3", "--out", bag});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string prefix = "pccbf: replay it with: pccbf replay " + bag + " --out DIR --timing recorded";
  const std::size_t at = run.err.find(prefix);
  ASSERT_NE(at, std::string::npos) << run.err;
  EXPECT_NE(run.err.find("pccbf: planner: 20 ticks, 0 could not plan"), std::string::npos) << run.err;
  // The printed layers, word by word.
  std::vector<std::string> args = {"replay", bag, "--out", (dir / "out").string(), "--timing", "recorded"};
  std::istringstream layers(run.err.substr(at + prefix.size(), run.err.find('\n', at) - at - prefix.size()));
  for (std::string word; layers >> word;) args.push_back(word);
  EXPECT_EQ(args.size(), 16u) << "two profiles and three goal --set";
  const testing::ProcessResult replay = RunPccbf(args);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_NE(replay.err.find("field record: 20 ticks compared with the recorded /cmd_vel, max difference v 0 m/s, "
                            "omega 0 rad/s"),
            std::string::npos)
      << replay.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "ticks.csv"));
}

TEST(SampleCommand, ParameterLayersAreForThePccbfDriverOnly) {
  TempDir dir;
  const testing::ProcessResult run = RunPccbf(
      {"sample", "blackboard", "--out", (dir / "x.bag").string(), "--set", "mpc.horizon=20", "--quiet"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("sample: --profile, --config and --set are for --driver pccbf"), std::string::npos)
      << run.err;
  const testing::ProcessResult bad = RunPccbf({"sample", "blackboard", "--driver", "pccbf", "--out",
                                               (dir / "x.bag").string(), "--set", "mpc.horizon=0", "--quiet"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("mpc.horizon"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.bag"));
}

}  // namespace
}  // namespace pccbf::cli
