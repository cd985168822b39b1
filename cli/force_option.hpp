#pragma once

/// @file
/// The --force option of the commands that write an output folder (replay, whatif, sweep plan,
/// bench table1): without it a folder that holds an earlier run's outputs is refused, so that a
/// typo in --out never replaces another run's results (common/output_paths.hpp).

#include "common/output_paths.hpp"

namespace CLI {
class App;
}

namespace pccbf::cli {

/// Adds --force to `command`; given, it sets `*earlier_run` to EarlierRun::kReplace. The target
/// is not owned and must outlive the parse.
void AddForceOption(CLI::App& command, EarlierRun* earlier_run);

}  // namespace pccbf::cli
