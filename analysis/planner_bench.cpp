#include "analysis/planner_bench.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/replay_run.hpp"

namespace pccbf::analysis {

Quantiles NearestRankQuantiles(std::vector<double> values) {
  Quantiles q;
  q.count = static_cast<int>(values.size());
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
  const auto rank = [&values](double p) {
    const std::size_t index = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
    return values[std::clamp<std::size_t>(index, 1, values.size()) - 1];
  };
  q.median = rank(0.5);
  q.p95 = rank(0.95);
  q.p99 = rank(0.99);
  q.max = values.back();
  return q;
}

PlannerBenchResult RunPlannerBench(const std::string& bag, const std::string& scratch_dir,
                                   const ParameterRequest& request, bool warm_start,
                                   const std::function<void(double done_s, double total_s)>& progress) {
  ParameterRequest layers = request;
  layers.sets.push_back(std::string("solver.use_warm_start=") + (warm_start ? "true" : "false"));
  const ResolvedParameters parameters = ResolveParameters(layers);
  PlannerBenchResult result;
  result.warm_start = warm_start;
  result.horizon = parameters.values().mpc.horizon;
  std::vector<double> solve_ms;
  std::vector<double> iterations;
  std::vector<double> rechecks;
  std::vector<double> rows;
  std::vector<double> static_points;
  std::vector<double> dynamic_points;
  double solve_total_s = 0.0;
  double linear_solver_s = 0.0;
  ReplayHooks hooks;
  hooks.progress = progress;
  hooks.planner = [&](const PlannerTick& tick) {
    ++result.ticks;
    if (!tick.planned) return;
    ++result.planned;
    if (tick.plan.fallback_used) ++result.fallbacks;
    ++result.statuses[pipeline::SolveStatusName(tick.plan.status)];
    solve_ms.push_back(1e3 * tick.plan.solve_wall_s);
    solve_total_s += tick.plan.solve_wall_s;
    linear_solver_s += tick.plan.solve_linear_solver_wall_s;
    iterations.push_back(tick.plan.iterations);
    rechecks.push_back(tick.plan.plan_rechecks);
    if (tick.plan.plan_rechecks > 0) ++result.ticks_rechecked;
    rows.push_back(tick.figures.num_cbf_rows);
    static_points.push_back(tick.figures.num_static_risk_points);
    dynamic_points.push_back(tick.figures.num_dynamic_risk_points);
  };
  ReplayRequest replay;
  replay.bag_path = bag;
  replay.out_dir = scratch_dir;
  const ReplaySummary summary = RunReplay(replay, parameters.values(), hooks);
  result.replayed_s = 1e-9 * static_cast<double>(summary.window_end_ns - summary.window_begin_ns);
  result.solve_ms = NearestRankQuantiles(solve_ms);
  result.linear_solver_share = solve_total_s > 0.0 ? linear_solver_s / solve_total_s : 0.0;
  result.iterations = NearestRankQuantiles(iterations);
  result.plan_rechecks = NearestRankQuantiles(rechecks);
  result.cbf_rows = NearestRankQuantiles(rows);
  result.static_risk_points = NearestRankQuantiles(static_points);
  result.dynamic_risk_points = NearestRankQuantiles(dynamic_points);
  return result;
}

}  // namespace pccbf::analysis
