// The closed loop on real bags: the planner of a replay session drives the simulated robot,
// and a replay of the bag it wrote repeats every command bit for bit, at the same tick times.

#include "samples/closed_loop.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "analysis/replay_run.hpp"
#include "replay/decode_field_record.hpp"
#include "samples/bag_writer.hpp"
#include "samples/builtin_scenarios.hpp"
#include "samples/driver.hpp"
#include "samples/field_run.hpp"
#include "tests/samples/read_topic.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::samples {
namespace {

using testing::ReadTopic;
using testing::TempDir;

std::string FileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

struct ReplayedTicks {
  analysis::ReplaySummary summary;
  std::vector<VelocityCommand> commands;  // Stamped with the tick times.
  std::vector<TimeNs> field_stamps;       // The compared /cmd_vel's receive time per tick.
};

ReplayedTicks Replay(const std::string& bag, const std::filesystem::path& out,
                     analysis::ParameterRequest layers, const std::string& timing) {
  layers.sets.push_back("scheduler.timing=" + timing);
  const analysis::ResolvedParameters parameters = analysis::ResolveParameters(layers);
  analysis::ReplayRequest request;
  request.bag_path = bag;
  request.out_dir = out.string();
  ReplayedTicks ticks;
  analysis::ReplayHooks hooks;
  hooks.planner = [&ticks](const analysis::PlannerTick& tick) {
    ticks.commands.push_back(tick.command);
    ticks.field_stamps.push_back(tick.field_command != nullptr ? tick.field_command->stamp_ns : -1);
  };
  ticks.summary = analysis::RunReplay(request, parameters.values(), hooks);
  return ticks;
}

// A short closed loop on `blackboard` (the robot drives toward the board for 4 s), its bag
// replayed with --timing recorded and nominal.
void CheckReplayRepeatsTheLoop(bool compressed) {
  const TempDir dir;
  const std::string bag = (dir / "loop.bag").string();
  FieldRunConfig config;
  config.seconds = 4.0;
  config.seed = 2;
  config.driver = kPlannerDriver;
  config.bag.compressed = compressed;
  const FieldRunSummary run = RunFieldRun(LoadBuiltinScenario("blackboard"), config, bag);
  // 15 Hz depth from ~5 ms: the planner ticks every 0.1 s from the first frame's receive time.
  ASSERT_GE(run.planner_ticks, 39);
  EXPECT_EQ(run.planner_ticks_skipped, 0);

  std::vector<VelocityCommand> recorded;
  for (const replay::RawMessage& message : ReadTopic(bag, BagTopics::kCmdVel)) {
    recorded.push_back(replay::DecodeVelocityCommand(message).value());
  }
  ASSERT_EQ(static_cast<std::int64_t>(recorded.size()), run.planner_ticks);
  EXPECT_EQ(static_cast<std::int64_t>(ReadTopic(bag, BagTopics::kRiskPoints).size()), run.planner_ticks);
  double max_speed_mps = 0.0;
  for (const VelocityCommand& c : recorded) max_speed_mps = std::max(max_speed_mps, c.linear_mps);
  EXPECT_GT(max_speed_mps, 0.2) << "the planner should drive the TurtleBot4 (0.3 m/s) toward the goal";

  const ReplayedTicks replayed = Replay(bag, dir / "recorded", run.planner_parameters, "recorded");
  ASSERT_EQ(replayed.commands.size(), recorded.size());
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    // Bit-identical: the same computation on the same bytes at the same times.
    EXPECT_EQ(replayed.commands[i].stamp_ns, recorded[i].stamp_ns) << "tick " << i;
    EXPECT_EQ(replayed.field_stamps[i], recorded[i].stamp_ns) << "tick " << i;
    EXPECT_EQ(replayed.commands[i].linear_mps, recorded[i].linear_mps) << "tick " << i;
    EXPECT_EQ(replayed.commands[i].angular_radps, recorded[i].angular_radps) << "tick " << i;
  }
  EXPECT_EQ(replayed.summary.commands_compared, recorded.size());
  EXPECT_EQ(replayed.summary.max_command_diff_v_mps, 0.0);
  EXPECT_EQ(replayed.summary.max_command_diff_omega_radps, 0.0);

  // Nominal ticks fall at the same times in a closed-loop bag, so ticks.csv is the same file.
  const ReplayedTicks nominal = Replay(bag, dir / "nominal", run.planner_parameters, "nominal");
  EXPECT_EQ(nominal.summary.max_command_diff_v_mps, 0.0);
  EXPECT_EQ(FileBytes(dir / "recorded" / "ticks.csv"), FileBytes(dir / "nominal" / "ticks.csv"));
}

TEST(ClosedLoop, ReplayWithRecordedTimingRepeatsEveryCommandOnRawImages) { CheckReplayRepeatsTheLoop(false); }

TEST(ClosedLoop, ReplayWithRecordedTimingRepeatsEveryCommandOnCompressedImages) {
  // The loop saw the quantised compressedDepth frames a replay decodes, not the rendered ones.
  CheckReplayRepeatsTheLoop(true);
}

TEST(ClosedLoopParameters, AddTheScenarioRobotAndGoalOverTheUserProfiles) {
  const Scenario scenario = LoadBuiltinScenario("crossing");
  analysis::ParameterRequest user;
  user.sets = {"mpc.horizon=20"};
  const analysis::ParameterRequest request = ClosedLoopParameters(scenario, user);
  EXPECT_EQ(request.profiles, (std::vector<std::string>{"paper", "turtlebot4"}));
  EXPECT_EQ(request.sets, (std::vector<std::string>{"mpc.goal_x_m=6", "mpc.goal_y_m=0", "mpc.goal_yaw_rad=0",
                                                    "mpc.horizon=20"}));
}

}  // namespace
}  // namespace pccbf::samples
