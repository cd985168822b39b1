// The closed loop on real bags: the planner of a replay session drives the simulated robot,
// and a replay of the bag it wrote repeats every command bit for bit, at the same tick times.

#include "samples/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "analysis/replay_run.hpp"
#include "replay/decode_field_record.hpp"
#include "replay/decode_pose.hpp"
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

// The paper's hollow obstacle (Fig. 7): a board 0.6 m above the floor on two legs 1.6 m apart,
// across the TurtleBot4's path. The board is above the height band, so only the legs are risk
// points, and the planner drives between them to the goal without touching anything.
TEST(ClosedLoop, BlackboardRobotPassesBetweenTheLegsToTheGoal) {
  const TempDir dir;
  const std::string bag = (dir / "blackboard.bag").string();
  FieldRunConfig config;
  config.seed = 1;
  config.driver = kPlannerDriver;
  const FieldRunSummary run = RunFieldRun(LoadBuiltinScenario("blackboard"), config, bag);
  EXPECT_TRUE(run.collisions.empty());
  EXPECT_TRUE(run.reached_goal);
  // 5 m at 0.3 m/s takes 16.7 s; the scenario lasts 20 s.
  EXPECT_GT(run.goal_time_s, 16.0);
  EXPECT_LT(run.goal_time_s, 20.0);
  EXPECT_EQ(run.planner_fallbacks, 0);
  // The legs (radius 3 cm) stand at y = +-0.8 m; the robot (radius 0.171 m) between them.
  EXPECT_GT(run.min_clearance_m, 0.3);
  double y_at_board_m = 1e9;
  double best_dx_m = 1e9;
  for (const replay::RawMessage& message : ReadTopic(bag, BagTopics::kOdom)) {
    const Eigen::Vector3d p = replay::DecodePose(message).value().X_WB.translation();
    if (std::abs(p.x() - 2.5) < best_dx_m) {
      best_dx_m = std::abs(p.x() - 2.5);
      y_at_board_m = p.y();
    }
  }
  EXPECT_LT(best_dx_m, 0.02);
  EXPECT_LT(std::abs(y_at_board_m), 0.8 - 0.03 - 0.171);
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
