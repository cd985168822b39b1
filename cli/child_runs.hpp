#pragma once

// Child processes of the pccbf binary, run in parallel over the cores: the replays of
// `pccbf whatif` and the items of `pccbf sweep submit --engine local`. Each child's stdout and
// stderr go to its own log file.

#include <string>
#include <vector>

namespace pccbf::cli {

/// One child: its command line (argv[0] the program) and the file its output goes to (its
/// folder is created).
struct ChildRun {
  std::string label;  ///< For progress lines, e.g. "variant-2".
  std::vector<std::string> argv;
  std::string log_path;
};

/// This process's own executable, to run pccbf subcommands as children.
std::string SelfExecutable();

/// Runs `runs`, up to `jobs` at a time (0: one per core), and returns each one's exit code
/// (128 + the signal for a child killed by one). Unless `quiet`, prints
/// "<what>: K/N runs done (LABEL ok|FAILED), T s" on stderr as each ends.
/// @throws pccbf::Error (kInput) when a child cannot be started.
std::vector<int> RunChildren(const std::vector<ChildRun>& runs, int jobs, const std::string& what, bool quiet);

}  // namespace pccbf::cli
