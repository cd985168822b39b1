#include "cli/force_option.hpp"

#include <CLI/CLI.hpp>

namespace pccbf::cli {

void AddForceOption(CLI::App& command, EarlierRun* earlier_run) {
  command.add_flag_callback(
      "--force", [earlier_run]() { *earlier_run = EarlierRun::kReplace; },
      "Replace the outputs of an earlier run in the output folder (without it such a folder is refused)");
}

}  // namespace pccbf::cli
