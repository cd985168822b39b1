// `pccbf config show [--profile P]... [--config F]... [--set k=v]... [--json|--yaml]`: prints
// the effective parameter tree and where each value came from.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "analysis/parameters.hpp"
#include "cli/commands.hpp"
#include "cli/parameter_options.hpp"
#include "common/params/dump.hpp"

namespace pccbf::cli {
namespace {

struct ShowOptions {
  analysis::ParameterRequest parameters;
  bool json = false;
  bool yaml = false;
};

void Show(const ShowOptions& options) {
  const analysis::ResolvedParameters resolved = analysis::ResolveParameters(options.parameters);
  std::string text;
  if (options.json) {
    text = params::FormatJson(resolved.table(), resolved.profiles());
  } else if (options.yaml) {
    text = params::FormatYaml(resolved.table());
  } else {
    std::string profiles;
    for (const std::string& name : resolved.profiles()) profiles += (profiles.empty() ? "" : ", ") + name;
    text = "# profiles: " + profiles + "\n" + params::FormatText(resolved.table());
  }
  std::fwrite(text.data(), 1, text.size(), stdout);
}

}  // namespace

void AddConfigCommand(CLI::App& app) {
  CLI::App* config = app.add_subcommand("config", "Inspect the parameter tree");
  config->require_subcommand(1);
  auto options = std::make_shared<ShowOptions>();
  CLI::App* show = config->add_subcommand(
      "show", "Print the effective parameters: value, unit, source and doc of every key");
  AddParameterOptions(*show, &options->parameters);
  CLI::Option* json = show->add_flag("--json", options->json, "JSON keyed by the dotted key, with unit, range, doc, source");
  show->add_flag("--yaml", options->yaml, "YAML that --config reads back")->excludes(json);
  show->callback([options]() { Show(*options); });
}

}  // namespace pccbf::cli
