#pragma once

/// @file
/// The receding-horizon bookkeeping of the NMPC planners (the paper's PlanningStage and the
/// DCBF-NMPC baseline, pipeline/baselines/dcbf_nmpc.hpp): they differ in the CBF rows they
/// build, not in what happens around the solve. Per tick at time t with the robot at x_0:
///   - the last successful solve, made at t_s, is aligned to t: shifted by
///     m = max(0, round((t - t_s) / dt)) steps (before any success: the robot held at x_0);
///     its first N positions are the reference p^ of the cost's W term (none before a success);
///   - the solve is warm-started from it shifted by m (ShiftSolution), or on the first tick
///     from the robot held still;
///   - after the solve (§III-D): success commands u_0 and becomes the last success; failure
///     commands input m of the last success (its plan shifted by m is the plan given), or zero
///     before any success; within mpc.goal_tolerance_m of the goal (x and y) the command is zero.
///
/// Usage, per tick:
///   const int m = horizon.ShiftAt(now_ns, mpc.dt_s);
///   const std::vector<UnicycleState> aligned = horizon.Aligned(m, x0, mpc.horizon);
///   problem.reference_m = horizon.Reference(aligned);
///   NmpcWarmStart start = horizon.WarmStart(problem, m, mpc);
///   horizon.Finish(solver.Solve(problem, &start), problem, now_ns, m, cbf, mpc, &result);

#include <optional>
#include <vector>

#include "pipeline/cbf_config.hpp"
#include "pipeline/mpc_config.hpp"
#include "pipeline/planning/cbf_nmpc.hpp"
#include "pipeline/planning/planning_types.hpp"

namespace pccbf::pipeline {

/// The last success and what it gives the next tick. Copyable.
class RecedingHorizon {
 public:
  /// m for a tick at `now_ns`: steps of `dt_s` since the last success (0 before any).
  int ShiftAt(TimeNs now_ns, double dt_s) const;
  /// x_0..x_N of the last success shifted by m (the last state repeated), or x_0 held N steps.
  std::vector<UnicycleState> Aligned(int m, const UnicycleState& x0, int N) const;
  /// The positions of `aligned` but the last, the W term's reference; empty before a success.
  std::vector<Eigen::Vector2d> Reference(const std::vector<UnicycleState>& aligned) const;
  /// The warm start for `problem`: the last success shifted by m, or the robot held still.
  NmpcWarmStart WarmStart(const NmpcProblem& problem, int m, const MpcConfig& mpc) const;
  /// Records the solve in `result` (status, iterations, objective, times, one CbfValue per row
  /// of `problem` at the solution), sets the plan and command (file comment) and keeps a
  /// success as the last one.
  void Finish(NmpcSolution solution, const NmpcProblem& problem, TimeNs now_ns, int m, const CbfConfig& cbf,
              const MpcConfig& mpc, PlanResult* result);

 private:
  std::optional<NmpcSolution> last_success_;
  TimeNs last_success_ns_ = 0;
};

}  // namespace pccbf::pipeline
