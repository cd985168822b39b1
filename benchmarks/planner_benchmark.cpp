// Solve time of the CBF-NMPC (stage 5 of DESIGN.md §3) at N = 30, and of a whole planner tick.
// The instances come from one closed-loop run past four static risk points (two pillars off the
// line) and a walker crossing at 0.8 m/s, whose predicted centre gives a dynamic row at every
// step it comes within 1 m of the previous prediction. Each instance is then solved warm (the
// shifted previous solution and multipliers), warm without multipliers, or cold (upstream's
// zeros). Counters: median / p95 / p99 solve ms and median / max Ipopt iterations per solve.
// Run pinned to one core: taskset -c 1 pccbf_planner_benchmark

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipeline/planning/cbf_nmpc.hpp"
#include "pipeline/planning/planning_stage.hpp"

namespace pccbf::pipeline {
namespace {

constexpr int kCycles = 60;

struct Instance {
  NmpcProblem problem;
  NmpcSolution previous;  // the solution the warm start shifts
  bool has_previous = false;
};

Eigen::Vector2d Walker(double t_s) { return {4.5, 2.5 - 0.8 * t_s}; }

const std::vector<Eigen::Vector2d>& StaticPoints() {
  static const std::vector<Eigen::Vector2d> points = {{2.0, 0.1}, {2.1, 0.15}, {3.2, -0.35}, {3.3, -0.3}};
  return points;
}

NmpcProblem MakeProblem(const MpcConfig& mpc, const CbfConfig& cbf, const UnicycleState& x0,
                        const NmpcSolution* previous, double t_s) {
  const int N = mpc.horizon;
  NmpcProblem p;
  p.initial = x0;
  p.goal = {mpc.goal_x_m, mpc.goal_y_m, mpc.goal_yaw_rad};
  std::vector<Eigen::Vector2d> aligned(N + 1, x0.position_m());
  if (previous != nullptr) {
    for (int k = 0; k <= N; ++k) aligned[k] = previous->states[std::min(k + 1, N)].position_m();
    p.reference_m.assign(aligned.begin(), aligned.end() - 1);
  }
  // As the planning stage: no row where the point is out of reach (MinBindingDistance).
  const double step_m = RobotConfig{}.max_linear_mps * mpc.dt_s;
  const double binding_m = MinBindingDistance(cbf, cbf.delta_s_m, step_m) + 1e-3;
  for (std::size_t i = 0; i < StaticPoints().size(); ++i) {
    const Eigen::Vector2d& o = StaticPoints()[i];
    if (o.x() < x0.x_m - 0.3) continue;  // passed
    for (int k = 0; k < N; ++k) {
      if ((o - x0.position_m()).norm() - k * step_m >= binding_m) continue;
      p.rows.push_back({k, o, o, cbf.delta_s_m, static_cast<int>(i), static_cast<std::int64_t>(i)});
    }
  }
  for (int k = 0; k < N; ++k) {
    const Eigen::Vector2d c = Walker(t_s + k * mpc.dt_s);
    if ((c - aligned[k]).norm() > 1.0) continue;
    p.rows.push_back({k, c, Walker(t_s + (k + 1) * mpc.dt_s), cbf.delta_d_m, -1, 100});
  }
  return p;
}

// One closed-loop run with warm starts; its problems are the benchmark's instances.
const std::vector<Instance>& Instances() {
  static const std::vector<Instance> instances = [] {
    const MpcConfig mpc;
    const CbfConfig cbf;
    NmpcSolver solver(mpc, cbf, SolverConfig{}, RobotConfig{});
    std::vector<Instance> out;
    UnicycleState x;
    NmpcSolution last;
    for (int i = 0; i < kCycles; ++i) {
      Instance inst;
      inst.has_previous = i > 0;
      inst.previous = last;
      inst.problem = MakeProblem(mpc, cbf, x, inst.has_previous ? &last : nullptr, i * mpc.dt_s);
      NmpcWarmStart warm;
      if (inst.has_previous) warm = ShiftSolution(last, 1, inst.problem, mpc.dt_s);
      const NmpcSolution s = solver.Solve(inst.problem, inst.has_previous ? &warm : nullptr);
      if (s.success) last = s;
      const UnicycleInput u = last.inputs.front();
      x = {x.x_m + mpc.dt_s * u.v_mps * std::cos(x.theta_rad), x.y_m + mpc.dt_s * u.v_mps * std::sin(x.theta_rad),
           x.theta_rad + mpc.dt_s * u.omega_radps};
      out.push_back(inst);
    }
    return out;
  }();
  return instances;
}

double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const std::size_t i = std::min(values.size() - 1, static_cast<std::size_t>(q * (values.size() - 1) + 0.5));
  return values[i];
}

// range(0): 0 cold, 1 warm primal only, 2 warm with multipliers. range(1): 1 drops every CBF
// row, nmpc-anchor.md's scenario (a) (TNLP there: cold 7.8 ms at 12 iterations, warm 3.6 ms at
// 3), to compare this machine's load with the anchor's.
void BM_NmpcSolve(benchmark::State& state) {
  const MpcConfig mpc;
  const CbfConfig cbf;
  SolverConfig config;
  config.use_warm_start = state.range(0) > 0;
  config.warm_start_multipliers = state.range(0) == 2;
  NmpcSolver solver(mpc, cbf, config, RobotConfig{});
  const std::vector<Instance>& instances = Instances();
  std::vector<double> ms;
  std::vector<double> iterations;
  int failures = 0;
  std::size_t rows = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    // Cycle 0 has nothing to shift; it is the cold-ish first solve of every run.
    const Instance& inst = instances[1 + i++ % (instances.size() - 1)];
    NmpcProblem problem = inst.problem;
    if (state.range(1) == 1) problem.rows.clear();
    NmpcWarmStart warm = ShiftSolution(inst.previous, 1, problem, mpc.dt_s);
    const NmpcSolution s = solver.Solve(problem, &warm);
    ms.push_back(1e3 * s.wall_s);
    iterations.push_back(s.iterations);
    failures += !s.success;
    rows += problem.rows.size();
  }
  state.counters["median_ms"] = Percentile(ms, 0.5);
  state.counters["p95_ms"] = Percentile(ms, 0.95);
  state.counters["p99_ms"] = Percentile(ms, 0.99);
  state.counters["iter_median"] = Percentile(iterations, 0.5);
  state.counters["iter_max"] = Percentile(iterations, 1.0);
  state.counters["cbf_rows_mean"] = static_cast<double>(rows) / ms.size();
  state.counters["failures"] = failures;
}
BENCHMARK(BM_NmpcSolve)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({0, 1})
    ->Args({2, 1})
    ->Iterations(3 * (kCycles - 1))
    ->Unit(benchmark::kMillisecond);

// A whole tick (FTD map, risk points, NMPC) in closed loop past a pillar of voxels and a walker.
void BM_PlanningStep(benchmark::State& state) {
  PlanningConfigs configs;
  std::vector<double> solve_ms;
  for (auto _ : state) {
    state.PauseTiming();
    PlanningStage planner(configs);
    UnicycleState x;
    state.ResumeTiming();
    for (int i = 0; i < kCycles; ++i) {
      const double t_s = i * configs.mpc.dt_s;
      PerceptionOutput world;
      world.stamp_ns = static_cast<TimeNs>(std::llround(t_s * 1e9));
      for (const Eigen::Vector2d& o : StaticPoints()) world.static_occupied_W.emplace_back(o.x(), o.y(), 0.15);
      DynamicObstacle walker;
      walker.track_id = 1;
      walker.position_m = Walker(t_s);
      walker.velocity_mps = {0.0, -0.8};
      walker.points_W = {{walker.position_m.x() - 0.1, walker.position_m.y(), 0.2},
                         {walker.position_m.x() + 0.1, walker.position_m.y(), 0.2}};
      world.dynamic_points_W = walker.points_W;
      world.dynamic_obstacles = {walker};
      OdometrySample odom;
      odom.X_WB = Eigen::Translation3d(x.x_m, x.y_m, 0.0) * Eigen::AngleAxisd(x.theta_rad, Eigen::Vector3d::UnitZ());
      const PlanResult r = planner.Step({world.stamp_ns, odom, world});
      solve_ms.push_back(1e3 * r.solve_wall_s);
      const double dt = configs.mpc.dt_s;
      x = {x.x_m + dt * r.command.v_mps * std::cos(x.theta_rad), x.y_m + dt * r.command.v_mps * std::sin(x.theta_rad),
           x.theta_rad + dt * r.command.omega_radps};
    }
  }
  state.counters["s_per_tick"] = benchmark::Counter(
      kCycles, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["solve_median_ms"] = Percentile(solve_ms, 0.5);
  state.counters["solve_p95_ms"] = Percentile(solve_ms, 0.95);
}
BENCHMARK(BM_PlanningStep)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pccbf::pipeline

BENCHMARK_MAIN();
