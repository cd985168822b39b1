// `pccbf bench table1 --out DIR [--runs R] [--seed N] [--scenario NAME|FILE.yaml] [--jobs J]
// [--no-video] [--profile P]... [--config F]... [--set k=v]... [--quiet]`: the paper's Table I in
// closed loop (analysis/table1.hpp). R runs per planner method (planner.method pccbf, dcbf_nmpc,
// depth_cbf_qp) in the scenario (default: the paper's comparison world), run i varied by
// samples/scenario_variation.hpp from the seed, each a child `pccbf bench table1-run` into
// DIR/runs/METHOD/NNN/ (its stderr in run.log there), up to --jobs at a time (default: one per
// core). Then DIR/table1.md, DIR/table1.json and DIR/paths.png (every run's path over the top
// view, samples/top_view.hpp).
//
// `pccbf bench table1-run --out RUN --scenario S --method M --seed N --index I [...]`: one run.
// The closed-loop field run (samples/field_run.hpp, `--driver pccbf`) of run I's scenario with
// planner.method M after the given layers, for at most 60 s and ending 1 s after the goal or the
// first contact, into RUN/run.bag; then a replay of that bag with the same layers and
// --timing recorded (the same computation, with the simulator's ground truth) into RUN
// (report.json, report.html, ticks.csv, video.mp4), and RUN/outcome.json. The bag is removed
// unless --keep-bag.
//
// Every method's parameters are resolved before any run starts, so a bad key or value is a
// usage error (exit 2) naming it. A run that fails is an error naming the run and its log.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis/replay_run.hpp"
#include "analysis/table1.hpp"
#include "analysis/whatif.hpp"
#include "cli/child_runs.hpp"
#include "cli/commands.hpp"
#include "cli/force_option.hpp"
#include "cli/option_checks.hpp"
#include "cli/parameter_options.hpp"
#include "common/error.hpp"
#include "common/output_paths.hpp"
#include "common/text_file.hpp"
#include "render/png_writer.hpp"
#include "samples/builtin_scenarios.hpp"
#include "samples/closed_loop.hpp"
#include "samples/driver.hpp"
#include "samples/field_run.hpp"
#include "samples/scenario_variation.hpp"
#include "samples/top_view.hpp"

namespace pccbf::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kTimeLimitS = 60.0;                          // Table I's success: the goal within 60 s.
constexpr double kEndAfterOutcomeS = 1.0;                     // A run goes on this long after its outcome.
constexpr std::uint64_t kSensorSeedPurpose = 0x73656e736f72;  // "sensor"

struct Table1Options {
  std::string out_dir;
  int runs = 20;
  std::uint64_t seed = 1;
  std::string scenario = "comparison";
  int jobs = 0;
  bool no_video = false;
  analysis::ParameterRequest layers;
  bool quiet = false;
  EarlierRun earlier_run = EarlierRun::kRefuse;
};

struct RunOptions {
  std::string out_dir;
  std::string scenario;
  std::string method;
  std::uint64_t seed = 1;
  int index = 0;
  bool no_video = false;
  bool keep_bag = false;
  analysis::ParameterRequest layers;
};

std::vector<std::string> MethodNames() {
  std::vector<std::string> names;
  for (const analysis::Table1Method& m : analysis::Table1Methods()) names.push_back(m.method);
  return names;
}

// A scenario the user named: a mistake in it is a usage mistake (exit 2).
samples::Scenario LoadScenario(const std::string& spec) {
  try {
    return samples::LoadScenarioByNameOrFile(spec);
  } catch (const Error& e) {
    throw Error(ErrorKind::kConfig, e.what());
  }
}

// The user's layers with the method chosen.
analysis::ParameterRequest MethodLayers(const analysis::ParameterRequest& layers, const std::string& method) {
  analysis::ParameterRequest request = layers;
  request.sets.push_back("planner.method=" + method);
  return request;
}

void RunOne(const RunOptions& options) {
  const samples::Scenario scenario = samples::VaryScenario(LoadScenario(options.scenario), {}, options.seed,
                                                           static_cast<std::uint64_t>(options.index));
  samples::FieldRunConfig config;
  config.seconds = kTimeLimitS;
  config.seed = samples::DeriveSeed(options.seed, kSensorSeedPurpose, static_cast<std::uint64_t>(options.index));
  config.driver = samples::kPlannerDriver;
  config.planner = MethodLayers(options.layers, options.method);
  config.end_after_outcome_s = kEndAfterOutcomeS;
  config.Validate();
  fs::create_directories(options.out_dir);
  const std::string bag = (fs::path(options.out_dir) / "run.bag").string();
  const samples::FieldRunSummary field = samples::RunFieldRun(scenario, config, bag);

  analysis::ParameterRequest replay_layers = field.planner_parameters;
  replay_layers.sets.push_back("scheduler.timing=recorded");
  const analysis::ResolvedParameters parameters = analysis::ResolveParameters(replay_layers);
  analysis::ReplayRequest request;
  request.bag_path = bag;
  request.out_dir = options.out_dir;
  request.write_video = !options.no_video;
  analysis::Table1Outcome outcome;
  analysis::ReplayHooks hooks;
  hooks.planner = [&outcome](const analysis::PlannerTick& tick) {
    if (tick.pose != nullptr) outcome.path_m.push_back(tick.pose->X_WB.translation().head<2>());
  };
  analysis::RunReplay(request, parameters.values(), hooks);
  outcome.seconds = field.seconds;
  outcome.goal_time_s = field.goal_time_s;
  outcome.min_centre_clearance_m = field.min_centre_clearance_m;
  for (const samples::CollisionRecord& c : field.collisions) {
    outcome.contacts.push_back({c.t_s, {c.pose.x_m, c.pose.y_m}, c.what});
  }
  analysis::WriteTable1Outcome(options.out_dir, outcome);
  if (!options.keep_bag) fs::remove(bag);
}

std::string RunDir(const std::string& method, int index) { return fmt::format("runs/{}/{:03d}", method, index); }

// The paths of every run of every method over the scenario's top view.
void WritePathsPng(const Table1Options& options, const samples::Scenario& scenario,
                   const std::vector<analysis::Table1Run>& runs) {
  const std::vector<render::ColorRgb> colors = {{0, 160, 60}, {40, 90, 220}, {230, 120, 20}};
  std::vector<samples::TopViewPaths> groups;
  for (std::size_t m = 0; m < analysis::Table1Methods().size(); ++m) {
    const analysis::Table1Method& method = analysis::Table1Methods()[m];
    samples::TopViewPaths group;
    group.label = method.label;
    group.color = colors[m];
    int successes = 0;
    for (const analysis::Table1Run& run : runs) {
      if (run.method != method.method) continue;
      group.paths_m.push_back(run.outcome.path_m);
      for (const analysis::Table1Contact& c : run.outcome.contacts) group.contacts_m.push_back(c.position_m);
      successes += run.metrics.success ? 1 : 0;
    }
    group.label += fmt::format(" ({} of {} reached the goal)", successes, group.paths_m.size());
    groups.push_back(group);
  }
  const samples::Scene scene(scenario);
  render::WritePng((fs::path(options.out_dir) / "paths.png").string(), samples::DrawTopView(scene, groups, {}), 6);
}

void Run(const Table1Options& options) {
  const samples::Scenario scenario = LoadScenario(options.scenario);
  for (const std::string& method : MethodNames()) {
    analysis::ResolveParameters(samples::ClosedLoopParameters(scenario, MethodLayers(options.layers, method)));
  }
  PrepareOutputFolder("--out", options.out_dir, {"table1.json", "table1.md", "paths.png", "runs"},
                      options.earlier_run);
  // Run-major order, so that every method has its first runs done early.
  std::vector<ChildRun> children;
  std::vector<std::pair<std::string, int>> which;
  for (int i = 0; i < options.runs; ++i) {
    for (const std::string& method : MethodNames()) {
      const std::string dir = (fs::path(options.out_dir) / RunDir(method, i)).string();
      std::vector<std::string> args = {SelfExecutable(),
                                       "bench",
                                       "table1-run",
                                       "--out",
                                       dir,
                                       "--scenario",
                                       options.scenario,
                                       "--method",
                                       method,
                                       "--seed",
                                       std::to_string(options.seed),
                                       "--index",
                                       std::to_string(i)};
      if (options.no_video) args.push_back("--no-video");
      const std::vector<std::string> layers = analysis::LayerArguments(options.layers, "", {});
      args.insert(args.end(), layers.begin(), layers.end());
      children.push_back({method + "/" + std::to_string(i), args, (fs::path(dir) / "run.log").string()});
      which.emplace_back(method, i);
    }
  }
  if (!options.quiet) {
    std::fprintf(stderr, "bench table1: %d runs of %s per method, %zu runs in all\n", options.runs,
                 scenario.name.c_str(), children.size());
  }
  const auto begin = std::chrono::steady_clock::now();
  const std::vector<int> exit_codes = RunChildren(children, options.jobs, "bench table1", options.quiet);
  for (std::size_t i = 0; i < children.size(); ++i) {
    if (exit_codes[i] == 0) continue;
    ThrowInputError("bench table1: run " + children[i].label + " failed with exit code " +
                    std::to_string(exit_codes[i]) + "; see " + children[i].log_path + ": " +
                    LastLineOf(children[i].log_path));
  }
  std::vector<analysis::Table1Run> runs;
  for (const auto& [method, index] : which) {
    runs.push_back(analysis::ReadTable1Run(options.out_dir, RunDir(method, index), method, index));
  }
  const std::vector<analysis::Table1Row> rows = analysis::SummarizeTable1(runs);
  const analysis::Table1Setup setup{scenario.name, options.runs, options.seed, kTimeLimitS};
  analysis::WriteTable1(options.out_dir, setup, rows, runs);
  WritePathsPng(options, scenario, runs);
  if (options.quiet) return;
  for (const analysis::Table1Row& r : rows) {
    std::fprintf(stderr, "  %-13s mu_d %s m, path x%.3f, smoothness x%.2f, %s s to goal, %d/%d succeeded\n",
                 r.method.label.c_str(), fmt::format("{:.3f}", r.mu_d_m).c_str(), r.relative_path_length,
                 r.relative_smoothness, fmt::format("{:.2f}", r.mu_t_s).c_str(), r.successes, r.runs);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::fprintf(stderr, "  wrote %s, table1.json and paths.png in %.0f s\n",
               (fs::path(options.out_dir) / "table1.md").c_str(), wall_s);
}

}  // namespace

void AddBenchTable1Command(CLI::App& bench) {
  auto options = std::make_shared<Table1Options>();
  CLI::App* table1 =
      bench.add_subcommand("table1", "The paper's Table I in closed loop: ours against DCBF-NMPC and Depth-CBF-QP");
  table1->add_option("--out", options->out_dir, "Output folder (table1.md, table1.json, paths.png, runs/)")->required();
  AddForceOption(*table1, &options->earlier_run);
  table1->add_option("--runs", options->runs, "Closed-loop runs per method (default 20)")->check(CLI::Range(1, 1000));
  table1->add_option("--seed", options->seed, "Seed of the runs' variations and sensors (default 1)")
      ->check(NonNegativeInteger());
  table1->add_option("--scenario", options->scenario, "A built-in scenario name or a FILE.yaml (default comparison)");
  table1->add_option("--jobs", options->jobs, "Runs at a time (default: one per core)")->check(CLI::Range(0, 1024));
  table1->add_flag("--no-video", options->no_video, "Write no video.mp4 per run");
  AddParameterOptions(*table1, &options->layers);
  table1->add_flag("--quiet", options->quiet, "No progress or summary on stderr");
  table1->callback([options]() { Run(*options); });

  auto run = std::make_shared<RunOptions>();
  CLI::App* one = bench.add_subcommand("table1-run", "One closed-loop run of bench table1 (its child)");
  one->add_option("--out", run->out_dir, "The run's folder")->required();
  one->add_option("--scenario", run->scenario, "A built-in scenario name or a FILE.yaml")->required();
  one->add_option("--method", run->method, "planner.method")->required()->check(OneOf(MethodNames()));
  one->add_option("--seed", run->seed, "The bench's seed")->check(NonNegativeInteger());
  one->add_option("--index", run->index, "The run's index")->required()->check(CLI::Range(0, 1000000));
  one->add_flag("--no-video", run->no_video, "Write no video.mp4");
  one->add_flag("--keep-bag", run->keep_bag, "Keep RUN/run.bag");
  AddParameterOptions(*one, &run->layers);
  one->callback([run]() { RunOne(*run); });
}

}  // namespace pccbf::cli
