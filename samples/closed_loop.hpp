#pragma once

/// @file
/// The `pccbf` driver: the planner drives the simulated robot, and the planner is the replay
/// run itself (DESIGN.md §1, "Closed loop is a replay of the bag being written"). The field run
/// hands every message it writes (BagWriter::SetTap) to Take(); the closed loop passes them, in
/// receive-time order, to an analysis::ReplaySession, the object `pccbf replay` runs on a bag.
/// Before the field run makes content that depends on the robot's state at time t, it calls
/// AdvanceTo(t): every planner tick before t fires, on exactly the messages a replay of the
/// finished bag delivers before it, and returns its command. The field run applies each command
/// from its tick's time and records it on /cmd_vel with the tick's time as receive time, so
/// that `--timing recorded` puts a replay's planner ticks at the same times.
///
/// The planner's own outputs (/cmd_vel, /path_predict, /risk_points) are not fed back: they
/// are written at their tick's time, after the session has passed it, and no stage reads them
/// (a replay only compares with them).
///
/// Usage:
/// @code
///   ClosedLoop loop(bag_path, BagWriter::TopicsWritten(options), epoch_ns, request);
///   writer.SetTap([&](replay::RawMessage m) { loop.Take(std::move(m)); });
///   for (const ClosedLoopTick& tick : loop.AdvanceTo(t_ns)) { /* apply tick.command from tick.time_ns */ }
///   ...
///   loop.Finish();
/// @endcode

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "analysis/parameters.hpp"
#include "analysis/planner_tick.hpp"
#include "analysis/replay_run.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/planning/planning_types.hpp"
#include "replay/raw_message.hpp"
#include "replay/topic_profile.hpp"
#include "samples/scenario.hpp"

namespace pccbf::samples {

/// One planner tick of the closed loop.
struct ClosedLoopTick {
  TimeNs time_ns = 0;          ///< Bag time of the tick.
  VelocityCommand command;     ///< To apply from time_ns (zero when the planner could not plan).
  bool planned = false;        ///< False: the tick could not plan (no perception output or pose yet).
  PlannedPath path;            ///< The plan's states x_0..x_N, stamped time_ns; empty when not planned.
  std::vector<pipeline::RiskPoint> risk_points;  ///< The tick's risk points.
  analysis::PlanFigures figures;
};

/// The parameter layers a closed loop on `scenario` runs with: the user's profiles (paper when
/// none), then the scenario's robot profile, then mpc.goal_x_m, goal_y_m and goal_yaw_rad (the
/// direction from start to goal) from the scenario, then the user's config files and sets.
/// A replay of the bag with the same layers is the same computation.
analysis::ParameterRequest ClosedLoopParameters(const Scenario& scenario, const analysis::ParameterRequest& user);

class ClosedLoop {
 public:
  /// @param bag_path names the bag in messages.
  /// @param topics every topic the bag will hold, with its type.
  /// @param begin_ns a bag time at or before the first message's receive time.
  /// @throws pccbf::Error (kConfig) for bad parameters; as analysis::ReplaySession otherwise.
  ClosedLoop(const std::string& bag_path, const std::vector<replay::BagTopicType>& topics, TimeNs begin_ns,
             const analysis::ParameterRequest& parameters);
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// A message the field run wrote. Held until AdvanceTo() passes its receive time.
  void Take(replay::RawMessage message);
  /// Feeds the session every message received before `time_ns` and fires every tick before it;
  /// returns those ticks in time order. No message received before `time_ns` may follow.
  std::vector<ClosedLoopTick> AdvanceTo(TimeNs time_ns);
  /// Feeds the rest, fires the last ticks (returned) and finishes the session.
  std::vector<ClosedLoopTick> Finish();
  /// The session's summary, after Finish().
  const analysis::ReplaySummary& summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::samples
