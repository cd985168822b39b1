// `pccbf sweep plan|run-item|submit|merge`: regression and what-if sweeps over many bags, run
// by engines that exist (the local cores, GNU parallel, a Slurm job array) from one manifest
// (analysis/sweep_manifest.hpp), merged into one report (analysis/sweep_merge.hpp).
//
//   pccbf sweep plan BAG... [--bags-from LIST] [--set k=v]... [--sweep k=a,b,c]...
//       [--golden-dir G] [--profile P]... [--config F]... [--base k=v]... [--timing ...]
//       [--mem-mb M] [--array-limit L] --out D
//   pccbf sweep run-item D INDEX          one item; a finished item is skipped
//   pccbf sweep submit D [--engine local|parallel|slurm] [--jobs N] [--hosts FILE] [--wait]
//   pccbf sweep merge D [--junit FILE]    exits 1 when an item is missing or a bag regressed
//
// plan reads only the bags' indexes and resolves every variant's parameters, so a bad bag or
// key is found before anything runs. It also writes D/slurm.sbatch, the Slurm job array of
// the manifest (sbatch D/slurm.sbatch, or submit --engine slurm). Every path in the manifest
// and the script is absolute: on a cluster, D, the bags and pccbf must be where every node
// sees them (a shared filesystem).

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "analysis/sweep_manifest.hpp"
#include "analysis/sweep_merge.hpp"
#include "cli/child_runs.hpp"
#include "cli/commands.hpp"
#include "cli/force_option.hpp"
#include "cli/option_checks.hpp"
#include "cli/parameter_options.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/output_paths.hpp"
#include "common/text_file.hpp"
#include "replay/bag_file.hpp"
#include "replay/bag_info.hpp"

namespace pccbf::cli {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kSweepOutputs = {"manifest.json", "slurm.sbatch",      "items",    "logs", "sweep.json",
                                                "sweep.html",    "sweep_timing.json", "junit.xml"};

struct PlanOptions {
  std::vector<std::string> bags;
  std::string bags_from;
  std::vector<std::string> sets;
  std::vector<std::string> sweeps;
  std::string golden_dir;
  analysis::ParameterRequest baseline;
  std::string timing;
  std::string out_dir;
  int mem_mb = 2048;
  int array_limit = 0;
  EarlierRun earlier_run = EarlierRun::kRefuse;
};

struct ItemOptions {
  std::string sweep_dir;
  int index = 0;
};

struct SubmitOptions {
  std::string sweep_dir;
  std::string engine = "local";
  int jobs = 0;
  std::string hosts;
  bool wait = false;
  bool quiet = false;
};

struct MergeOptions {
  std::string sweep_dir;
  std::string junit;
};

std::vector<std::string> BagsFromList(const std::string& path) {
  std::ifstream in(path);
  PCCBF_THROW_UNLESS(in.good(), kConfig, "--bags-from " + path + ": cannot read the list");
  std::vector<std::string> bags;
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t begin = line.find_first_not_of(" \t");
    if (begin == std::string::npos || line[begin] == '#') continue;
    const std::size_t end = line.find_last_not_of(" \t\r");
    const fs::path bag = line.substr(begin, end - begin + 1);
    bags.push_back((bag.is_relative() ? fs::path(path).parent_path() / bag : bag).string());
  }
  return bags;
}

std::string SlurmScript(const analysis::SweepManifest& manifest, const std::string& sweep_dir, int limit) {
  return fmt::format(
      "#!/bin/bash\n"
      "# pccbf sweep: one array task per work item of {0}/manifest.json.\n"
      "# Submit with `sbatch {0}/slurm.sbatch` or `pccbf sweep submit {0} --engine slurm`; a task\n"
      "# whose item has finished exits at once, so resubmitting finishes only what is missing.\n"
      "# Every node must see {0}, the bags and {1} at these paths.\n"
      "#SBATCH --job-name=pccbf-sweep\n"
      "#SBATCH --array=0-{2}%{3}\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --mem={4}M\n"
      "#SBATCH --output={0}/logs/slurm-%A_%a.log\n"
      "exec {1} sweep run-item {0} \"$SLURM_ARRAY_TASK_ID\"\n",
      sweep_dir, SelfExecutable(), manifest.items.size() - 1, limit, manifest.mem_mb);
}

void Plan(const PlanOptions& options) {
  std::vector<std::string> bags = options.bags;
  if (!options.bags_from.empty()) {
    const std::vector<std::string> listed = BagsFromList(options.bags_from);
    bags.insert(bags.end(), listed.begin(), listed.end());
  }
  std::vector<TimeNs> starts;
  for (const std::string& bag : bags) {
    replay::RequireReadableBag(bag);
    replay::BagInfo info;
    const Status read = replay::ReadBagInfo(bag, &info);
    PCCBF_THROW_UNLESS(read.ok(), kInput, read.message());
    starts.push_back(info.start_ns);
    if (!options.golden_dir.empty()) {
      const fs::path golden = fs::path(options.golden_dir) / (fs::path(bag).stem().string() + ".json");
      PCCBF_THROW_UNLESS(fs::exists(golden), kConfig,
                         "--golden-dir " + options.golden_dir + ": no golden " + golden.string() + " for " + bag);
    }
  }
  const std::string sweep_dir = fs::absolute(options.out_dir).lexically_normal().string();
  const analysis::SweepManifest manifest =
      analysis::PlanSweep(bags, starts, options.baseline, options.timing, options.sets, options.sweeps,
                          options.golden_dir, options.mem_mb, kPccbfVersion);
  analysis::CheckRunParameters(options.baseline, options.timing, manifest.variants);
  PrepareOutputFolder("--out", sweep_dir, kSweepOutputs, options.earlier_run);
  fs::create_directories(fs::path(sweep_dir) / "logs");
  analysis::WriteSweepManifest(sweep_dir, manifest);
  const int limit = options.array_limit > 0 ? options.array_limit
                                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  AtomicFile script((fs::path(sweep_dir) / "slurm.sbatch").string());
  script.stream() << SlurmScript(manifest, sweep_dir, limit);
  script.Commit();
  fs::permissions(fs::path(sweep_dir) / "slurm.sbatch", fs::perms::owner_exec, fs::perm_options::add);
  std::fprintf(stderr,
               "sweep: %zu items (%zu bags x %zu variants) in %s/manifest.json\n"
               "  run them with: pccbf sweep submit %s [--engine local|parallel|slurm], or sbatch %s/slurm.sbatch\n",
               manifest.items.size(), bags.size(), manifest.variants.size(), sweep_dir.c_str(), sweep_dir.c_str(),
               sweep_dir.c_str());
}

// Runs one child to its end with its output in `log`; returns its exit code.
int RunOne(const std::string& label, std::vector<std::string> argv, const std::string& log) {
  argv.insert(argv.begin(), SelfExecutable());
  return RunChildren({{label, argv, log}}, 1, "sweep", true).front();
}

void RunItem(const ItemOptions& options) {
  const analysis::SweepManifest manifest = analysis::ReadSweepManifest(options.sweep_dir);
  PCCBF_THROW_UNLESS(options.index >= 0 && options.index < static_cast<int>(manifest.items.size()), kConfig,
                     "sweep run-item: no item " + std::to_string(options.index) + " in " + options.sweep_dir +
                         "/manifest.json (it has " + std::to_string(manifest.items.size()) + ")");
  const analysis::SweepItem& item = manifest.items[options.index];
  const std::string label = fmt::format("item {} ({} / {})", item.index, item.bag_name, item.variant);
  analysis::SweepItemResult result;
  if (analysis::ReadSweepItemResult(options.sweep_dir, item, &result)) {
    std::fprintf(stderr, "sweep: %s has finished already\n", label.c_str());
    return;
  }
  const fs::path dir = fs::path(options.sweep_dir) / item.out;
  const std::vector<std::string> layers = analysis::LayerArgumentsOf(manifest, item);
  // The item's folder is its own: what a failed attempt left there is replaced.
  std::vector<std::string> replay = {"replay", item.bag, "--out", dir.string(), "--quiet", "--force"};
  replay.insert(replay.end(), layers.begin(), layers.end());
  const std::string replay_log = (dir / "replay.log").string();
  const int replayed = RunOne(label, replay, replay_log);
  PCCBF_THROW_UNLESS(
      replayed == 0, kInput,
      fmt::format("sweep: {} failed (exit {}); see {}: {}", label, replayed, replay_log, LastLineOf(replay_log)));
  if (!item.golden.empty()) {
    std::vector<std::string> regress = {"regress", item.bag, "--golden", item.golden, "--quiet"};
    regress.insert(regress.end(), layers.begin(), layers.end());
    const std::string regress_log = (dir / "regress.log").string();
    result.regress_exit_code = RunOne(label, regress, regress_log);
    PCCBF_THROW_UNLESS(result.regress_exit_code == 0 || result.regress_exit_code == 1, kInput,
                       fmt::format("sweep: {}: regress failed (exit {}); see {}: {}", label, result.regress_exit_code,
                                   regress_log, LastLineOf(regress_log)));
  }
  analysis::WriteSweepItemResult(options.sweep_dir, item, result);
  std::fprintf(stderr, "sweep: %s done\n", label.c_str());
}

void Submit(const SubmitOptions& options) {
  const analysis::SweepManifest manifest = analysis::ReadSweepManifest(options.sweep_dir);
  const std::string sweep_dir = fs::absolute(options.sweep_dir).lexically_normal().string();
  const fs::path logs = fs::path(sweep_dir) / "logs";
  if (options.engine == "slurm") {
    std::vector<std::string> sbatch = {"/usr/bin/sbatch"};
    if (options.wait) sbatch.push_back("--wait");
    sbatch.push_back((fs::path(sweep_dir) / "slurm.sbatch").string());
    const std::string log = (logs / "sbatch.log").string();
    const int code = RunChildren({{"sbatch", sbatch, log}}, 1, "sweep", true).front();
    PCCBF_THROW_UNLESS(code == 0, kInput,
                       fmt::format("sweep: sbatch failed (exit {}); see {}: {}", code, log, LastLineOf(log)));
    std::fprintf(stderr, "sweep: %s\n", LastLineOf(log).c_str());
    return;
  }
  std::vector<int> pending;
  for (const analysis::SweepItem& item : manifest.items) {
    analysis::SweepItemResult ignored;
    if (!analysis::ReadSweepItemResult(sweep_dir, item, &ignored)) pending.push_back(item.index);
  }
  if (!options.quiet) {
    std::fprintf(stderr, "sweep: %zu of %zu items to run (%s)\n", pending.size(), manifest.items.size(),
                 options.engine.c_str());
  }
  if (pending.empty()) return;
  int failed = 0;
  if (options.engine == "parallel") {
    std::vector<std::string> parallel = {"/usr/bin/parallel", "--will-cite", "--joblog",
                                         (logs / "parallel.joblog").string()};
    if (options.jobs > 0) parallel.insert(parallel.end(), {"--jobs", std::to_string(options.jobs)});
    if (!options.hosts.empty()) parallel.insert(parallel.end(), {"--sshloginfile", options.hosts});
    parallel.insert(parallel.end(), {SelfExecutable(), "sweep", "run-item", sweep_dir, "{}", ":::"});
    for (const int index : pending) parallel.push_back(std::to_string(index));
    failed = RunChildren({{"parallel", parallel, (logs / "parallel.log").string()}}, 1, "sweep", true).front();
  } else {
    std::vector<ChildRun> children;
    for (const int index : pending) {
      children.push_back({"item " + std::to_string(index),
                          {SelfExecutable(), "sweep", "run-item", sweep_dir, std::to_string(index)},
                          (logs / ("item-" + std::to_string(index) + ".log")).string()});
    }
    for (const int code : RunChildren(children, options.jobs, "sweep", options.quiet)) failed += code != 0;
  }
  PCCBF_THROW_UNLESS(failed == 0, kInput,
                     "sweep: some items failed; see " + logs.string() + "; `pccbf sweep merge " + sweep_dir +
                         "` lists them, and submitting again retries only them");
}

void Merge(const MergeOptions& options) {
  const analysis::SweepManifest manifest = analysis::ReadSweepManifest(options.sweep_dir);
  const std::string junit =
      options.junit.empty() ? (fs::path(options.sweep_dir) / "junit.xml").string() : options.junit;
  if (!options.junit.empty()) CheckOutputFile("--junit", junit);
  const analysis::SweepMergeSummary summary = analysis::MergeSweep(options.sweep_dir, manifest, junit);
  std::fprintf(stderr, "sweep: merged %d of %d items, %d bag(s) regressed; wrote %s/sweep.json, sweep.html, %s\n",
               summary.finished, summary.items, summary.regressions, options.sweep_dir.c_str(), junit.c_str());
  if (summary.finished < summary.items || summary.regressions > 0) CommandExitCode() = 1;
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  CLI::App* sweep = app.add_subcommand("sweep",
                                       "Regression and what-if sweeps over many bags, on local cores, "
                                       "GNU parallel or Slurm");
  sweep->require_subcommand(1);

  auto plan = std::make_shared<PlanOptions>();
  CLI::App* p = sweep->add_subcommand("plan", "Write the sweep's manifest and Slurm job array");
  p->add_option("bags", plan->bags, "The bags");
  p->add_option("--bags-from", plan->bags_from, "A file listing bags, one per line (# comments)");
  p->add_option("--set", plan->sets, "A variant's change, repeatable: every variant takes all of them")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  p->add_option("--sweep", plan->sweeps, "One variant per value, repeatable (several: every combination)")
      ->allow_extra_args(false)
      ->type_name("KEY=A,B,...");
  p->add_option("--golden-dir", plan->golden_dir, "Also compare every item with G/NAME.json (pccbf regress)");
  p->add_option("--timing", plan->timing, "Planner ticks: nominal periods or the recorded /cmd_vel times")
      ->check(OneOf({"nominal", "recorded"}));
  p->add_option("--mem-mb", plan->mem_mb, "Memory bound per item for the engines, MB")->check(CLI::PositiveNumber);
  p->add_option("--array-limit", plan->array_limit, "Slurm array tasks at once (default: this machine's cores)")
      ->check(CLI::PositiveNumber);
  p->add_option("--out", plan->out_dir, "The sweep's folder")->required();
  AddForceOption(*p, &plan->earlier_run);
  AddParameterOptions(*p, &plan->baseline, "--base");
  p->callback([plan]() { Plan(*plan); });

  auto item = std::make_shared<ItemOptions>();
  CLI::App* r = sweep->add_subcommand("run-item", "Run one work item of a sweep (skipped when it has finished)");
  r->add_option("dir", item->sweep_dir, "The sweep's folder")->required();
  r->add_option("index", item->index, "The item's index in manifest.json")->required();
  r->callback([item]() { RunItem(*item); });

  auto submit = std::make_shared<SubmitOptions>();
  CLI::App* s = sweep->add_subcommand("submit", "Run the sweep's unfinished items on an engine");
  s->add_option("dir", submit->sweep_dir, "The sweep's folder")->required();
  s->add_option("--engine", submit->engine, "local (the cores, default), parallel (GNU parallel) or slurm (sbatch)")
      ->check(OneOf({"local", "parallel", "slurm"}));
  s->add_option("--jobs", submit->jobs, "Items at once, local and parallel (default: one per core)")
      ->check(CLI::PositiveNumber);
  s->add_option("--hosts", submit->hosts, "parallel: an --sshloginfile of hosts to run on");
  s->add_flag("--wait", submit->wait, "slurm: wait for the job array to end (sbatch --wait)");
  s->add_flag("--quiet", submit->quiet, "No progress on stderr");
  s->callback([submit]() { Submit(*submit); });

  auto merge = std::make_shared<MergeOptions>();
  CLI::App* m = sweep->add_subcommand("merge", "Gather a sweep's items into sweep.json, sweep.html and JUnit XML");
  m->add_option("dir", merge->sweep_dir, "The sweep's folder")->required();
  m->add_option("--junit", merge->junit, "Where the JUnit XML goes (default DIR/junit.xml)");
  m->callback([merge]() { Merge(*merge); });
}

}  // namespace pccbf::cli
