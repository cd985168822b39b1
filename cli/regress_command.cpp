// `pccbf regress BAG... (--golden G.json | --golden-dir D) [--junit FILE]`: replays each bag
// with the parameter layers given and compares its planner ticks with the bag's golden record
// (analysis/golden.hpp, written by `pccbf replay BAG --out DIR --save-golden G.json`). With
// --golden-dir, the golden of run.bag is D/run.json. Prints one line per bag and, for a bag that
// differs, its first diverging tick, the quantity and the size of the difference. Exits 0 when
// every bag matches, 1 when one differs, 2 for a usage error (a missing golden included).
//
// --junit FILE writes a JUnit XML summary (one testsuite, one testcase per bag, a <failure>
// per differing bag) that CI systems read.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/golden.hpp"
#include "analysis/replay_run.hpp"
#include "cli/commands.hpp"
#include "cli/option_checks.hpp"
#include "cli/parameter_options.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/markup.hpp"
#include "common/output_paths.hpp"
#include "replay/bag_file.hpp"
#include "replay/decode_result.hpp"

namespace pccbf::cli {
namespace {

namespace fs = std::filesystem;

struct RegressOptions {
  std::vector<std::string> bags;
  std::string golden;
  std::string golden_dir;
  std::string junit;
  std::string timing;
  analysis::ParameterRequest parameters;
  bool quiet = false;
};

struct BagOutcome {
  std::string bag;
  std::string golden;
  std::optional<analysis::GoldenDifference> difference;
  std::size_t ticks = 0;
  double seconds = 0.0;  // Wall time of the replay, for the JUnit file only.
};

std::string GoldenPathOf(const RegressOptions& options, const std::string& bag) {
  if (!options.golden.empty()) return options.golden;
  return (fs::path(options.golden_dir) / fs::path(bag).filename().replace_extension(".json")).string();
}

std::string Describe(const BagOutcome& o) {
  if (!o.difference) return fmt::format("{}: matches {} ({} ticks)", o.bag, o.golden, o.ticks);
  const analysis::GoldenDifference& d = *o.difference;
  return fmt::format("{}: differs from {} at tick {} (bag time {} s): {} golden {}, replayed {}, difference {:.3g}",
                     o.bag, o.golden, d.tick, replay::FormatTimeS(d.time_ns), d.quantity, d.golden, d.replayed,
                     d.difference);
}

void WriteJunit(const std::string& path, const std::vector<BagOutcome>& outcomes) {
  int failures = 0;
  double total_s = 0.0;
  for (const BagOutcome& o : outcomes) {
    failures += o.difference.has_value();
    total_s += o.seconds;
  }
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format("<testsuites name=\"pccbf regress\" tests=\"{}\" failures=\"{}\" time=\"{:.3f}\">\n",
                     outcomes.size(), failures, total_s);
  out << fmt::format("  <testsuite name=\"pccbf regress\" tests=\"{}\" failures=\"{}\" errors=\"0\" time=\"{:.3f}\">\n",
                     outcomes.size(), failures, total_s);
  for (const BagOutcome& o : outcomes) {
    out << fmt::format("    <testcase classname=\"pccbf.regress\" name=\"{}\" time=\"{:.3f}\"", MarkupEscaped(o.bag),
                       o.seconds);
    if (!o.difference) {
      out << "/>\n";
      continue;
    }
    const std::string text = MarkupEscaped(Describe(o));
    out << fmt::format(">\n      <failure message=\"{}\" type=\"golden mismatch\">{}</failure>\n    </testcase>\n",
                       text, text);
  }
  out << "  </testsuite>\n</testsuites>\n";
  file.Commit();
}

void Run(RegressOptions& options) {
  PCCBF_THROW_UNLESS(options.golden.empty() != options.golden_dir.empty(), kConfig,
                     "regress: give either --golden G.json (one bag) or --golden-dir D (D/NAME.json per bag)");
  PCCBF_THROW_UNLESS(options.golden.empty() || options.bags.size() == 1, kConfig,
                     "regress: --golden compares one bag; use --golden-dir D for several");
  if (!options.timing.empty()) options.parameters.sets.push_back("scheduler.timing=" + options.timing);
  const analysis::ResolvedParameters parameters = analysis::ResolveParameters(options.parameters);
  for (const std::string& bag : options.bags) {
    const std::string golden = GoldenPathOf(options, bag);
    PCCBF_THROW_UNLESS(fs::is_regular_file(golden), kConfig,
                       "regress: the golden " + golden + " of " + bag +
                           " does not exist; write it with `pccbf replay " + bag + " --out DIR --save-golden " +
                           golden + "`");
    replay::RequireReadableBag(bag);
  }
  if (!options.junit.empty()) CheckOutputFile("--junit", options.junit);

  std::vector<BagOutcome> outcomes;
  for (const std::string& bag : options.bags) {
    BagOutcome outcome;
    outcome.bag = bag;
    outcome.golden = GoldenPathOf(options, bag);
    const analysis::GoldenRecord golden = analysis::ReadGolden(outcome.golden);
    analysis::GoldenRecord replayed;
    replayed.bag = fs::path(bag).filename().string();
    analysis::ReplayHooks hooks;
    hooks.planner = [&replayed](const analysis::PlannerTick& tick) {
      replayed.ticks.push_back(analysis::GoldenTickOf(tick));
    };
    analysis::ReplayRequest request;
    request.bag_path = bag;
    const auto start = std::chrono::steady_clock::now();
    analysis::RunReplay(request, parameters.values(), hooks);
    outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outcome.ticks = replayed.ticks.size();
    outcome.difference = analysis::CompareWithGolden(golden, replayed, analysis::GoldenTolerances{});
    if (!options.quiet || outcome.difference) std::fprintf(stderr, "regress: %s\n", Describe(outcome).c_str());
    outcomes.push_back(std::move(outcome));
  }
  if (!options.junit.empty()) WriteJunit(options.junit, outcomes);
  for (const BagOutcome& o : outcomes) {
    if (o.difference) CommandExitCode() = 1;
  }
}

}  // namespace

void AddRegressCommand(CLI::App& app) {
  auto options = std::make_shared<RegressOptions>();
  CLI::App* command = app.add_subcommand("regress", "Compare replays of bags with their golden records");
  command->add_option("bags", options->bags, "The ROS 1 bags to replay")->required();
  command->add_option("--golden", options->golden, "The golden record of the one bag");
  command->add_option("--golden-dir", options->golden_dir, "Folder of golden records, NAME.json for NAME.bag");
  command->add_option("--junit", options->junit, "Write a JUnit XML summary here");
  command->add_option("--timing", options->timing, "Planner ticks: nominal periods or the recorded /cmd_vel times")
      ->check(OneOf({"nominal", "recorded"}));
  command->add_flag("--quiet", options->quiet, "Print only the bags that differ");
  AddParameterOptions(*command, &options->parameters);
  command->callback([options]() { Run(*options); });
}

}  // namespace pccbf::cli
