// The replay session on real bags written by pccbf's field run: the planner ticks on its timer
// into ticks.csv, the same bag gives byte-identical ticks.csv, and a session fed message by
// message with AdvanceTo between the messages (the closed loop's way) gives the same ticks as
// RunReplay.

#include "analysis/replay_session.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "analysis/replay_run.hpp"
#include "replay/bag_reader.hpp"
#include "replay/decode_ground_truth.hpp"
#include "samples/bag_writer.hpp"
#include "samples/builtin_scenarios.hpp"
#include "samples/field_run.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::analysis {
namespace {

using testing::TempDir;

std::string FileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A 3 s scripted run of `dense` (a TurtleBot4 toward a chair 1.5 m ahead on its way to (10, 0)).
std::string WriteBag(const TempDir& dir) {
  samples::FieldRunConfig config;
  config.seconds = 3.0;
  config.seed = 5;
  const std::string bag = (dir / "run.bag").string();
  samples::RunFieldRun(samples::LoadBuiltinScenario("dense"), config, bag);
  return bag;
}

ResolvedParameters TurtleBot() {
  ParameterRequest request;
  request.profiles = {"paper", "turtlebot4"};
  request.sets = {"mpc.goal_x_m=10"};
  return ResolveParameters(request);
}

TEST(ReplaySession, ColourPixelsReachOnlyAHookThatDrawsThem) {
  const TempDir dir;
  const std::string bag = WriteBag(dir);
  const ResolvedParameters parameters = TurtleBot();
  ReplayRequest request;
  request.bag_path = bag;
  const auto colours_seen = [&](bool draws) {
    int with_pixels = 0, ticks = 0;
    ReplayHooks hooks;
    hooks.planner_draws_color = draws;
    hooks.planner = [&](const PlannerTick& tick) {
      ++ticks;
      if (tick.color == nullptr) return;
      // The simulator's 640 x 360 colour frames, converted to BGR.
      EXPECT_EQ(tick.color->bgr.size(), static_cast<std::size_t>(tick.color->width_px) * tick.color->height_px * 3);
      EXPECT_GT(tick.color->width_px, 0);
      ++with_pixels;
    };
    const ReplaySummary summary = RunReplay(request, parameters.values(), hooks);
    EXPECT_GT(summary.decode.at(samples::BagTopics::kColor).decoded, 40u);
    EXPECT_GE(ticks, 25);
    return std::make_pair(with_pixels, ticks);
  };
  // Every tick once the first colour frame is in (the first tick may come before it).
  const auto drawn = colours_seen(true);
  EXPECT_GE(drawn.first, drawn.second - 1);
  EXPECT_EQ(colours_seen(false).first, 0);
}

TEST(ReplaySession, PlannerTicksOnItsTimerIntoTicksCsv) {
  const TempDir dir;
  const std::string bag = WriteBag(dir);
  const ResolvedParameters parameters = TurtleBot();
  ReplayRequest request;
  request.bag_path = bag;
  request.out_dir = (dir / "out").string();
  std::vector<PlannerTick> seen;
  std::vector<pipeline::PlanResult> plans;
  std::size_t num_risk_points = 0;
  std::size_t num_cbf_rows = 0;
  ReplayHooks hooks;
  hooks.planner = [&](const PlannerTick& tick) {
    num_risk_points += tick.plan.risk_points.size();
    num_cbf_rows += tick.plan.cbf_values.size();
    EXPECT_EQ(tick.index, seen.size());
    EXPECT_EQ(tick.command.stamp_ns, tick.time_ns);
    if (tick.planned) {
      EXPECT_EQ(tick.command.linear_mps, tick.plan.command.v_mps);
      // N = 30: x_0..x_N and u_0..u_{N-1}, one CBF value per row.
      EXPECT_EQ(tick.plan.states.size(), 31u);
      EXPECT_EQ(tick.plan.inputs.size(), 30u);
      EXPECT_EQ(static_cast<int>(tick.plan.cbf_values.size()), tick.figures.num_cbf_rows);
      EXPECT_EQ(tick.figures.num_static_risk_points + tick.figures.num_dynamic_risk_points,
                static_cast<int>(tick.plan.risk_points.size()));
    }
    seen.push_back(PlannerTick{tick.time_ns, tick.index, tick.planned, tick.skip_reason, nullptr, tick.plan,
                               nullptr, tick.figures, tick.command, nullptr});
    plans.push_back(tick.plan);
  };
  const ReplaySummary summary = RunReplay(request, parameters.values(), hooks);
  // The planner is the last timer; 3 s at 0.1 s from the first depth frame.
  ASSERT_EQ(summary.timer_names.back(), "planner");
  EXPECT_EQ(summary.planner_ticks, summary.schedule.timer_ticks.back());
  EXPECT_GE(summary.planner_ticks, 29u);
  EXPECT_EQ(seen.size(), summary.planner_ticks);
  // The first planner tick is at the first depth frame, after the detection tick of the same
  // time (timers of one time fire in stage order), so every tick plans.
  EXPECT_TRUE(seen.front().planned);
  EXPECT_EQ(seen.front().skip_reason, "");
  EXPECT_EQ(summary.planner_ticks_skipped, 0u);
  EXPECT_TRUE(seen.back().planned);
  EXPECT_GT(plans.front().command.v_mps, 0.0) << "the goal is 10 m ahead";

  // The scripted driver's /cmd_vel is the field record: compared at every tick.
  EXPECT_EQ(summary.commands_compared, summary.planner_ticks);
  const std::vector<std::string> lines = testing::SplitLines(FileBytes(summary.ticks_path));
  ASSERT_EQ(lines.size(), summary.planner_ticks + 1);
  EXPECT_EQ(lines[0].rfind("bag_time_ns,tick,planned,status,iterations,", 0), 0u);
  EXPECT_EQ(lines[1].rfind(std::to_string(seen.front().time_ns) + ",0,1,succeeded,", 0), 0u) << lines[1];
  EXPECT_EQ(testing::SplitLines(FileBytes(dir / "out" / "solve_times.csv")).size(),
            summary.planner_ticks - summary.planner_ticks_skipped + 1);
  // The chair in the way gives static risk points within these 3 s.
  EXPECT_GT(num_risk_points, 0u);
  EXPECT_GT(num_cbf_rows, num_risk_points);
  const std::vector<std::string> points = testing::SplitLines(FileBytes(dir / "out" / "risk_points.csv"));
  ASSERT_EQ(points.size(), num_risk_points + 1);
  EXPECT_NE(points[1].find(",static,"), std::string::npos) << points[1];
  EXPECT_EQ(testing::SplitLines(FileBytes(dir / "out" / "cbf_rows.csv")).size(), num_cbf_rows + 1);
}

TEST(ReplaySession, SameBagGivesByteIdenticalTicksCsv) {
  const TempDir dir;
  const std::string bag = WriteBag(dir);
  const ResolvedParameters parameters = TurtleBot();
  for (const char* out : {"a", "b"}) {
    ReplayRequest request;
    request.bag_path = bag;
    request.out_dir = (dir / out).string();
    RunReplay(request, parameters.values(), ReplayHooks{});
  }
  for (const char* file : {"ticks.csv", "risk_points.csv", "cbf_rows.csv"}) {
    const std::string a = FileBytes(dir / "a" / file);
    EXPECT_GT(a.size(), 100u) << file;
    EXPECT_EQ(a, FileBytes(dir / "b" / file)) << file;
  }
}

TEST(ReplaySession, FedMessageByMessageWithAdvancesItTicksAsRunReplay) {
  const TempDir dir;
  const std::string bag = WriteBag(dir);
  const ResolvedParameters parameters = TurtleBot();
  ReplayRequest request;
  request.bag_path = bag;
  request.out_dir = (dir / "replay").string();
  RunReplay(request, parameters.values(), ReplayHooks{});

  replay::BagReader reader(bag);
  request.out_dir = (dir / "session").string();
  // RunReplay reads the bag's /sim/ ground truth first; so does this caller.
  const replay::GroundTruth truth = replay::LoadGroundTruth(bag);
  ReplaySession session(request, SessionBag{bag, reader.topics(), reader.begin_ns(), reader.end_ns(), &truth},
                        parameters.values(), ReplayHooks{});
  auto source = reader.Messages(session.topics());
  replay::RawMessage message;
  while (source->Next(&message)) {
    // What the closed loop does: every tick before a message fires before it is handed over.
    session.AdvanceTo(message.receive_ns);
    session.Push(std::move(message));
  }
  session.Finish({});
  EXPECT_EQ(FileBytes(dir / "replay" / "ticks.csv"), FileBytes(dir / "session" / "ticks.csv"));
  EXPECT_EQ(FileBytes(dir / "replay" / "timeline.csv"), FileBytes(dir / "session" / "timeline.csv"));
}

}  // namespace
}  // namespace pccbf::analysis
