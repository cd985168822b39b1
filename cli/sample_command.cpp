// `pccbf sample NAME|FILE.yaml --out FILE.bag [--seconds S] [--seed N] [--compressed]
// [--driver scripted|pccbf] [--depth-model exact_noise|stereo] [--profile P]... [--config F]...
// [--set k=v]... [--quiet]`: a synthetic field run written as a ZED2i robot's bag
// (samples/field_run.hpp). --depth-model replaces the scenario's camera.depth_model
// (samples/zed2i_simulator.hpp). With
// `--driver pccbf` the planner drives (samples/closed_loop.hpp) with the parameter layers
// given, over the scenario's robot profile and goal; the summary prints the replay command
// that repeats it. `pccbf sample --list` names the built-in scenarios.
//
// The output path is checked before the run. The bag is written under a hidden temporary name
// beside the target, registered for removal on SIGINT and SIGTERM (common/atomic_file.hpp),
// and renamed onto the target at the end, so a half-written bag never carries the final name
// and an interrupted run leaves nothing behind.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>

#include "cli/commands.hpp"
#include "cli/option_checks.hpp"
#include "cli/parameter_options.hpp"
#include "cli/progress.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/output_paths.hpp"
#include "samples/builtin_scenarios.hpp"
#include "samples/closed_loop.hpp"
#include "samples/driver.hpp"
#include "samples/field_run.hpp"

namespace pccbf::cli {
namespace {

struct SampleOptions {
  std::string scenario;
  std::string out;
  double seconds = 0.0;
  std::uint64_t seed = 1;
  bool compressed = false;
  std::string driver = "scripted";
  std::string depth_model;  // Empty: the scenario's.
  analysis::ParameterRequest planner;
  bool list = false;
  bool quiet = false;
};

void ListScenarios() {
  for (const std::string& name : samples::BuiltinScenarioNames()) {
    const samples::Scenario scenario = samples::LoadBuiltinScenario(name);
    std::printf("%-12s %s\n", name.c_str(), scenario.description.c_str());
  }
}

// A scenario the user named: a mistake in it is a usage mistake (exit 2), like a bad option.
samples::Scenario LoadScenario(const std::string& spec) {
  try {
    return samples::LoadScenarioByNameOrFile(spec);
  } catch (const Error& e) {
    throw Error(ErrorKind::kConfig, e.what());
  }
}

void Run(const SampleOptions& options) {
  if (options.list) {
    ListScenarios();
    return;
  }
  PCCBF_THROW_UNLESS(!options.scenario.empty(), kConfig,
                     "sample: give a scenario name or FILE.yaml (see pccbf sample --list)");
  PCCBF_THROW_UNLESS(!options.out.empty(), kConfig, "sample: --out FILE.bag is required");
  samples::Scenario scenario = LoadScenario(options.scenario);
  if (!options.depth_model.empty()) {
    PCCBF_THROW_UNLESS(samples::ParseDepthModel(options.depth_model, &scenario.camera.depth_model), kConfig,
                       "sample: --depth-model must be exact_noise or stereo, got " + options.depth_model);
  }
  samples::FieldRunConfig config;
  config.seconds = options.seconds;
  config.seed = options.seed;
  config.driver = options.driver;
  config.bag.compressed = options.compressed;
  config.planner = options.planner;
  config.Validate();
  // Checks the driver and the parameters before any work.
  if (options.driver == samples::kPlannerDriver) {
    analysis::ResolveParameters(samples::ClosedLoopParameters(scenario, options.planner));
  } else {
    PCCBF_THROW_UNLESS(options.planner.profiles.empty() && options.planner.config_files.empty() &&
                           options.planner.sets.empty(),
                       kConfig, "sample: --profile, --config and --set are for --driver pccbf");
    samples::MakeDriver(options.driver, scenario);
  }
  CheckOutputFile("--out", options.out);

  const std::filesystem::path target = std::filesystem::absolute(options.out);
  const double seconds = options.seconds > 0.0 ? options.seconds : scenario.duration_s;
  ProgressReporter progress("sample " + scenario.name, seconds, "s of run", options.quiet);
  PartialFile partial(target.string());
  samples::FieldRunSummary summary;
  try {
    summary = samples::RunFieldRun(scenario, config, partial.path(), [&](double t_s) { progress.Update(t_s); });
  } catch (const Error& e) {
    // The bag writer names the hidden file it writes into; the user knows the target.
    std::string message = e.what();
    const std::size_t at = message.find(partial.path());
    if (at != std::string::npos) message.replace(at, partial.path().size(), target.string());
    throw Error(e.kind(), message);
  }
  partial.Commit();
  progress.Finish(seconds);
  if (options.quiet) return;
  std::fprintf(stderr,
               "pccbf: wrote %s: %.1f s, %lld depth and %lld colour frames, %lld messages, "
               "%lld person boxes, %zu collision(s)%s\n",
               target.string().c_str(), summary.seconds,
               static_cast<long long>(summary.num_depth_frames),
               static_cast<long long>(summary.num_color_frames),
               static_cast<long long>(summary.num_messages),
               static_cast<long long>(summary.num_detections), summary.collisions.size(),
               summary.reached_goal ? ", goal reached" : "");
  for (const samples::CollisionRecord& collision : summary.collisions) {
    std::fprintf(stderr, "pccbf: collision at t = %.3f s, (%.2f, %.2f): %s\n", collision.t_s,
                 collision.pose.x_m, collision.pose.y_m, collision.what.c_str());
  }
  std::fprintf(stderr, "pccbf: minimum clearance %.2f m at t = %.2f s; %s\n", summary.min_clearance_m,
               summary.min_clearance_t_s,
               summary.goal_time_s >= 0.0 ? ("goal within 0.2 m at t = " + std::to_string(summary.goal_time_s) + " s").c_str()
                                          : "goal not reached");
  if (options.driver != samples::kPlannerDriver) return;
  std::fprintf(stderr, "pccbf: planner: %lld ticks, %lld could not plan, %lld fell back\n",
               static_cast<long long>(summary.planner_ticks), static_cast<long long>(summary.planner_ticks_skipped),
               static_cast<long long>(summary.planner_fallbacks));
  std::string layers;
  for (const std::string& profile : summary.planner_parameters.profiles) layers += " --profile " + profile;
  for (const std::string& file : summary.planner_parameters.config_files) layers += " --config " + file;
  for (const std::string& set : summary.planner_parameters.sets) layers += " --set " + set;
  std::fprintf(stderr, "pccbf: replay it with: pccbf replay %s --out DIR --timing recorded%s\n",
               target.string().c_str(), layers.c_str());
}

}  // namespace

void AddSampleCommand(CLI::App& app) {
  auto options = std::make_shared<SampleOptions>();
  CLI::App* command =
      app.add_subcommand("sample", "Write a synthetic field run as a ZED2i robot's bag");
  command->add_option("scenario", options->scenario, "A built-in scenario name or a FILE.yaml");
  command->add_option("--out", options->out, "The bag to write (replaced if it exists)");
  command->add_option("--seconds", options->seconds, "Length of the run, s (default: the scenario's)")
      ->check(NonNegativeNumber("seconds"));
  command->add_option("--seed", options->seed, "Seed of every random draw (default 1)")->check(NonNegativeInteger());
  command->add_flag("--compressed", options->compressed,
                    "compressedDepth depth and jpeg colour instead of raw images");
  command->add_option("--driver", options->driver, "Who drives the robot")->check(OneOf(samples::DriverNames()));
  command->add_option("--depth-model", options->depth_model,
                      "How the camera makes depth: exact_noise or stereo (default: the scenario's)");
  command->add_flag("--list", options->list, "List the built-in scenarios and exit");
  AddParameterOptions(*command, &options->planner);
  command->add_flag("--quiet", options->quiet, "No progress or summary on stderr");
  command->callback([options]() { Run(*options); });
}

}  // namespace pccbf::cli
