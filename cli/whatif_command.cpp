// `pccbf whatif BAG --out DIR [--set k=v]... [--sweep k=a,b,c]...`: replays the bag with the
// baseline's parameters (--profile, --config, --base k=v) and once per variant (the baseline's
// layers, then the --set assignments and one value of each --sweep), each run a `pccbf replay`
// of its own into DIR/runs/NAME/ (its stderr in DIR/runs/NAME/replay.log), up to --jobs at a
// time (default: one per core). Each run is deterministic, so the comparison is too. Then
// writes DIR/whatif.json and DIR/whatif.html (analysis/whatif.hpp) and prints what changed.
//
// Every variant's parameters are resolved before any run starts, so a bad key or value is a
// usage error (exit 2) naming it. A run that fails is an error naming the run, its log and the
// log's last line; the comparison is then not written.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis/whatif.hpp"
#include "cli/child_runs.hpp"
#include "cli/commands.hpp"
#include "cli/force_option.hpp"
#include "cli/option_checks.hpp"
#include "cli/parameter_options.hpp"
#include "common/error.hpp"
#include "common/output_paths.hpp"
#include "common/text_file.hpp"
#include "replay/bag_file.hpp"
#include "replay/bag_info.hpp"

namespace pccbf::cli {
namespace {

namespace fs = std::filesystem;

struct WhatIfOptions {
  std::string bag;
  std::string out_dir;
  std::vector<std::string> sets;
  std::vector<std::string> sweeps;
  analysis::ParameterRequest baseline;
  std::string timing;
  double start_s = 0.0;
  double duration_s = 0.0;
  int jobs = 0;
  bool quiet = false;
  EarlierRun earlier_run = EarlierRun::kRefuse;
};

// The `pccbf replay` command line of one run.
std::vector<std::string> ReplayArguments(const WhatIfOptions& options, const analysis::WhatIfRun& run) {
  std::vector<std::string> args = {SelfExecutable(), "replay", options.bag, "--out", run.dir, "--quiet"};
  if (options.start_s > 0.0) args.insert(args.end(), {"--start", std::to_string(options.start_s)});
  if (options.duration_s > 0.0) args.insert(args.end(), {"--duration", std::to_string(options.duration_s)});
  const std::vector<std::string> layers = analysis::LayerArguments(options.baseline, options.timing, run.assignments);
  args.insert(args.end(), layers.begin(), layers.end());
  return args;
}

// Runs every replay, up to --jobs at once; throws for the first run (in order) that failed.
void RunAll(const WhatIfOptions& options, const std::vector<analysis::WhatIfRun>& runs) {
  std::vector<ChildRun> children;
  for (const analysis::WhatIfRun& run : runs) {
    children.push_back({run.name, ReplayArguments(options, run), (fs::path(run.dir) / "replay.log").string()});
  }
  const std::vector<int> exit_codes = RunChildren(children, options.jobs, "whatif", options.quiet);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (exit_codes[i] == 0) continue;
    std::string what;
    for (const std::string& a : runs[i].assignments) what += (what.empty() ? "" : ", ") + a;
    ThrowInputError("whatif: the replay of " + runs[i].name + (what.empty() ? "" : " (" + what + ")") +
                    " failed with exit code " + std::to_string(exit_codes[i]) + "; see " + children[i].log_path + ": " +
                    LastLineOf(children[i].log_path));
  }
}

void PrintChanges(const nlohmann::ordered_json& comparison, const std::string& out_dir) {
  for (const auto& run : comparison["runs"]) {
    if (run["divergence"].is_null()) continue;
    std::string what;
    for (const auto& a : run["assignments"]) what += (what.empty() ? "" : ", ") + a.get<std::string>();
    const auto& d = run["divergence"];
    std::fprintf(stderr,
                 "  %s (%s): %zu near-collision event(s) (%zu appear, %zu vanish), max |dv| %.4g m/s, "
                 "max |domega| %.4g rad/s%s\n",
                 run["name"].get<std::string>().c_str(), what.c_str(), run["events"].size(),
                 run["events_appeared"].size(), run["events_vanished"].size(), d["max_v_mps"].get<double>(),
                 d["max_omega_radps"].get<double>(),
                 d["first_diverging_s"].is_null()
                     ? ", commands identical"
                     : (", first diverging at " + std::to_string(d["first_diverging_s"].get<double>()) + " s").c_str());
  }
  std::fprintf(stderr, "  wrote %s and %s\n", (fs::path(out_dir) / "whatif.json").c_str(),
               (fs::path(out_dir) / "whatif.html").c_str());
}

void Run(const WhatIfOptions& options) {
  const std::vector<analysis::WhatIfRun> runs = analysis::PlanWhatIfRuns(options.sets, options.sweeps, options.out_dir);
  analysis::CheckRunParameters(options.baseline, options.timing, runs);
  replay::RequireReadableBag(options.bag);
  replay::BagInfo info;
  const Status read = replay::ReadBagInfo(options.bag, &info);
  PCCBF_THROW_UNLESS(read.ok(), kInput, read.message());
  PrepareOutputFolder("--out", options.out_dir, {"whatif.json", "whatif.html", "runs"}, options.earlier_run);
  if (!options.quiet) {
    std::fprintf(stderr, "whatif: %zu runs of %s (the baseline and %zu variant(s))\n", runs.size(), options.bag.c_str(),
                 runs.size() - 1);
  }
  RunAll(options, runs);
  const nlohmann::ordered_json comparison = analysis::CompareWhatIfRuns(options.bag, info.start_ns, runs);
  analysis::WriteWhatIfReport(options.out_dir, comparison);
  if (!options.quiet) PrintChanges(comparison, options.out_dir);
}

}  // namespace

void AddWhatIfCommand(CLI::App& app) {
  auto options = std::make_shared<WhatIfOptions>();
  CLI::App* command =
      app.add_subcommand("whatif", "Replay a bag with the baseline's parameters and changed ones, and compare");
  command->add_option("bag", options->bag, "The ROS 1 bag to replay")->required();
  command
      ->add_option(
          "--out", options->out_dir,
          "Output folder: whatif.html, whatif.json and runs/NAME/")
      ->required();
  AddForceOption(*command, &options->earlier_run);
  command->add_option("--set", options->sets, "A variant's change, repeatable: every variant takes all of them")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  command->add_option("--sweep", options->sweeps, "One variant per value, repeatable (several: every combination)")
      ->allow_extra_args(false)
      ->type_name("KEY=A,B,...");
  command->add_option("--jobs", options->jobs, "Replays at once (default: one per core)")->check(CLI::PositiveNumber);
  command->add_option("--start", options->start_s, "Start of the window, s after the bag's first message")
      ->check(NonNegativeNumber("seconds"));
  command->add_option("--duration", options->duration_s, "Length of the window, s (0: to the end)")
      ->check(NonNegativeNumber("seconds"));
  command->add_option("--timing", options->timing, "Planner ticks: nominal periods or the recorded /cmd_vel times")
      ->check(OneOf({"nominal", "recorded"}));
  command->add_flag("--quiet", options->quiet, "No progress or summary on stderr");
  AddParameterOptions(*command, &options->baseline, "--base");
  command->callback([options]() { Run(*options); });
}

}  // namespace pccbf::cli
