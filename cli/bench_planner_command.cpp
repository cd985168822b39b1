// `pccbf bench planner BAG [--profile P]... [--config F]... [--set k=v]... [--json] [--quiet]`:
// replays BAG twice with the full pipeline, solver.use_warm_start on and off, and prints the
// planner's figures per run (analysis/planner_bench.hpp): solve wall time (median, p95, p99,
// max), iterations, risk points and CBF rows, fallbacks and outcomes, with the solve
// time goals (median <= 5 ms, p99 <= 20 ms), met or not. For a closed-loop bag give the layers
// `pccbf sample` printed. Solve times are this machine's wall times: pin the run to one core
// (`taskset -c 1`) and note the load; everything else is deterministic.

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "analysis/planner_bench.hpp"
#include "cli/commands.hpp"
#include "cli/parameter_options.hpp"
#include "cli/progress.hpp"
#include "cli/scratch_dir.hpp"
#include "common/error.hpp"

namespace pccbf::cli {
namespace {

using json = nlohmann::ordered_json;

constexpr double kMedianGoalMs = 5.0;
constexpr double kP99GoalMs = 20.0;

struct BenchPlannerOptions {
  std::string bag;
  analysis::ParameterRequest request;
  bool json = false;
  bool quiet = false;
};

json QuantilesJson(const analysis::Quantiles& q) {
  return {{"count", q.count}, {"median", q.median}, {"p95", q.p95}, {"p99", q.p99}, {"max", q.max}};
}

json ResultJson(const analysis::PlannerBenchResult& r) {
  return {{"warm_start", r.warm_start},
          {"horizon", r.horizon},
          {"replayed_s", r.replayed_s},
          {"ticks", r.ticks},
          {"planned", r.planned},
          {"fallbacks", r.fallbacks},
          {"statuses", r.statuses},
          {"solve_ms", QuantilesJson(r.solve_ms)},
          {"linear_solver_share", r.linear_solver_share},
          {"iterations", QuantilesJson(r.iterations)},
          {"ticks_rechecked", r.ticks_rechecked},
          {"plan_rechecks", QuantilesJson(r.plan_rechecks)},
          {"cbf_rows", QuantilesJson(r.cbf_rows)},
          {"static_risk_points", QuantilesJson(r.static_risk_points)},
          {"dynamic_risk_points", QuantilesJson(r.dynamic_risk_points)},
          {"goals",
           {{{"name", "solve median"}, {"value", r.solve_ms.median}, {"goal", kMedianGoalMs},
             {"met", r.solve_ms.median <= kMedianGoalMs}},
            {{"name", "solve p99"}, {"value", r.solve_ms.p99}, {"goal", kP99GoalMs},
             {"met", r.solve_ms.p99 <= kP99GoalMs}}}}};
}

void PrintQuantiles(const char* name, const analysis::Quantiles& q, const char* unit) {
  std::printf("  %-22s median %8.3f  p95 %8.3f  p99 %8.3f  max %8.3f %s  (n %d)\n", name, q.median, q.p95, q.p99,
              q.max, unit, q.count);
}

void PrintTable(const analysis::PlannerBenchResult& r) {
  std::printf("warm start %s: N = %d, %.1f s replayed, %d ticks, %d solved, %d fallbacks\n",
              r.warm_start ? "on" : "off", r.horizon, r.replayed_s, r.ticks, r.planned, r.fallbacks);
  std::string statuses;
  for (const auto& [status, count] : r.statuses) statuses += " " + status + " " + std::to_string(count);
  std::printf("  outcomes:%s\n", statuses.c_str());
  PrintQuantiles("solve per tick (wall)", r.solve_ms, "ms");
  std::printf("  %-22s %.1f %% of the solve time\n", "in the KKT solver", 100.0 * r.linear_solver_share);
  PrintQuantiles("iterations", r.iterations, "");
  PrintQuantiles("plan rechecks", r.plan_rechecks, "");
  std::printf("  %-22s %d of %d solved ticks\n", "solved again", r.ticks_rechecked, r.planned);
  PrintQuantiles("CBF rows", r.cbf_rows, "");
  PrintQuantiles("static risk points", r.static_risk_points, "");
  PrintQuantiles("dynamic risk points", r.dynamic_risk_points, "");
  std::printf("  goals: solve median %.3f ms (goal <= %.0f ms) %s, p99 %.3f ms (goal <= %.0f ms) %s\n",
              r.solve_ms.median, kMedianGoalMs, r.solve_ms.median <= kMedianGoalMs ? "met" : "NOT MET", r.solve_ms.p99,
              kP99GoalMs, r.solve_ms.p99 <= kP99GoalMs ? "met" : "NOT MET");
}

void Run(const BenchPlannerOptions& options) {
  PCCBF_THROW_UNLESS(!options.bag.empty(), kConfig, "bench planner: give the BAG to replay");
  analysis::ResolveParameters(options.request);  // A bad key fails before any work.
  const ScratchDir scratch;
  std::vector<analysis::PlannerBenchResult> results;
  for (const bool warm_start : {true, false}) {
    const std::string label = std::string("bench planner, warm start ") + (warm_start ? "on" : "off");
    results.push_back(WithBagProgress(label, options.quiet, [&](auto progress) {
      return analysis::RunPlannerBench(options.bag, (scratch.path() / (warm_start ? "warm" : "cold")).string(),
                                       options.request, warm_start, progress);
    }));
  }
  if (options.json) {
    json runs = json::array();
    for (const analysis::PlannerBenchResult& r : results) runs.push_back(ResultJson(r));
    std::printf("%s\n", json{{"bag", options.bag}, {"runs", runs}}.dump(2).c_str());
    return;
  }
  for (const analysis::PlannerBenchResult& r : results) PrintTable(r);
}

}  // namespace

void AddBenchPlannerCommand(CLI::App& bench) {
  auto options = std::make_shared<BenchPlannerOptions>();
  CLI::App* planner = bench.add_subcommand(
      "planner", "Replay a bag and measure the planner's solves, with the warm start on and off");
  planner->add_option("bag", options->bag, "The bag to replay")->required();
  AddParameterOptions(*planner, &options->request);
  planner->add_flag("--json", options->json, "Print one JSON document instead of tables");
  planner->add_flag("--quiet", options->quiet, "No progress on stderr");
  planner->callback([options]() { Run(*options); });
}

}  // namespace pccbf::cli
