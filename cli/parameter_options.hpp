#pragma once

/// @file
/// The parameter options every subcommand that runs the pipeline shares:
///   --profile P      (repeatable; paper, upstream, turtlebot4, jackal; `paper` when none)
///   --config FILE    (repeatable; YAML files, applied in order after the profiles)
///   --set key=value  (repeatable; applied last, in order)
/// A command adds them with AddParameterOptions and resolves the request in its callback with
/// analysis::ResolveParameters (analysis/parameters.hpp).

#include <string>

#include "analysis/parameters.hpp"

namespace CLI {
class App;
}

namespace pccbf::cli {

/// Adds --profile, --config and --set to `command`, each occurrence appending one value to
/// `request` (not owned; it must outlive the parse, e.g. held by the command's shared state).
/// `set_option` renames --set (`pccbf whatif` keeps --set for its variants: --base there).
void AddParameterOptions(CLI::App& command, analysis::ParameterRequest* request, const std::string& set_option = "--set");

}  // namespace pccbf::cli
