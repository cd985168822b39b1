#pragma once

/// @file
/// The planner benchmark (`pccbf bench planner`): replays a bag with the full pipeline and
/// measures the planner ticks: Ipopt solve wall time, iterations, risk points and CBF rows,
/// fallbacks and solve outcomes. One run per setting of solver.use_warm_start, the rest of the
/// parameters shared, so the two differ only in the warm start. Solve times are wall times of
/// this machine (its load matters; pin it with `taskset -c 1`); every other figure is
/// deterministic.
///
/// Usage:
/// @code
///   PlannerBenchResult on = RunPlannerBench("run.bag", "scratch/on", request, true, {});
/// @endcode

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "analysis/parameters.hpp"

namespace pccbf::analysis {

/// Nearest-rank quantiles of a sample; all zero when count is 0.
struct Quantiles {
  int count = 0;
  double median = 0.0;
  double p95 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};

/// The nearest-rank quantiles (the smallest value with at least q of the sample at or below it).
Quantiles NearestRankQuantiles(std::vector<double> values);

/// One replay's planner figures.
struct PlannerBenchResult {
  bool warm_start = true;               ///< solver.use_warm_start of the run.
  int horizon = 0;                      ///< mpc.horizon N.
  double replayed_s = 0.0;              ///< Bag time replayed, s.
  int ticks = 0;                        ///< Planner ticks.
  int planned = 0;                      ///< Ticks that solved (the rest could not plan).
  int fallbacks = 0;                    ///< Solves whose command came from the §III-D fallback.
  std::map<std::string, int> statuses;  ///< Solves per SolveStatusName.
  /// Ipopt solve wall time per tick, ms: every solve of the tick, plan rechecks included.
  Quantiles solve_ms;
  /// Share of all solves' wall time spent in the linear solver (solver.linear_solver), [0, 1].
  double linear_solver_share = 0.0;
  Quantiles iterations;                 ///< Ipopt iterations per tick, rechecks included.
  int ticks_rechecked = 0;              ///< Ticks that solved again (risk.plan_rechecks).
  Quantiles plan_rechecks;              ///< Repeated solves per tick.
  Quantiles cbf_rows;                   ///< CBF constraint rows of the tick's last solve.
  Quantiles static_risk_points;
  Quantiles dynamic_risk_points;
};

/// Replays `bag` into `scratch_dir` (created; its timeline and ticks files are left there)
/// with the layers of `request` and solver.use_warm_start = `warm_start`. `progress` gets the
/// bag time done and the total, s.
/// @throws pccbf::Error as ResolveParameters and RunReplay do.
PlannerBenchResult RunPlannerBench(const std::string& bag, const std::string& scratch_dir,
                                   const ParameterRequest& request, bool warm_start,
                                   const std::function<void(double done_s, double total_s)>& progress);

}  // namespace pccbf::analysis
