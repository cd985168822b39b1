#include "cli/parameter_options.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace pccbf::cli {

void AddParameterOptions(CLI::App& command, analysis::ParameterRequest* request, const std::string& set_option) {
  std::string profiles;
  for (const std::string& name : analysis::ProfileNames()) profiles += (profiles.empty() ? "" : ", ") + name;
  // allow_extra_args(false): each occurrence takes exactly one value, so a value list never
  // swallows the positional arguments that follow it.
  command
      .add_option("--profile", request->profiles,
                  "Parameter profile, repeatable, later wins (" + profiles + "; default paper)")
      ->allow_extra_args(false)
      ->type_name("P");
  command.add_option("--config", request->config_files, "YAML parameter file, repeatable, after the profiles")
      ->allow_extra_args(false)
      ->type_name("FILE");
  command.add_option(set_option, request->sets, "Override one parameter, repeatable, applied last")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}

}  // namespace pccbf::cli
