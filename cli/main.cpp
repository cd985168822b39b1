#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "cli/commands.hpp"
#include "cli/option_checks.hpp"
#include "common/allocation.hpp"
#include "common/error.hpp"
#include "common/temporary_files.hpp"

namespace {

// Exit codes (README.md): 0 success, 1 unusable input data, 2 a usage or configuration
// mistake, 3 an output that cannot be written.
constexpr int kExitInput = 1;
constexpr int kExitUsage = 2;
constexpr int kExitOutput = 3;

int ExitCodeOf(pccbf::ErrorKind kind) {
  switch (kind) {
    case pccbf::ErrorKind::kConfig:
      return kExitUsage;
    case pccbf::ErrorKind::kOutput:
      return kExitOutput;
    case pccbf::ErrorKind::kInput:
      break;
  }
  return kExitInput;
}

}  // namespace

namespace pccbf::cli {

int& CommandExitCode() {
  static int code = 0;
  return code;
}

}  // namespace pccbf::cli

int main(int argc, char** argv) {
  pccbf::ReuseLargeBuffers();
  pccbf::RemoveTemporariesOnSignals();
  // A file that outgrows `ulimit -f` then fails its write with EFBIG, which is reported with the
  // file's name and its temporary removed, instead of SIGXFSZ ending the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"pccbf: re-runs the PCCBF-MPC pipeline offline on recorded ROS 1 bags", "pccbf"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pccbf ") + pccbf::cli::kPccbfVersion);
  pccbf::cli::AddInfoCommand(app);
  pccbf::cli::AddReplayCommand(app);
  pccbf::cli::AddRenderCommand(app);
  pccbf::cli::AddRegressCommand(app);
  pccbf::cli::AddWhatIfCommand(app);
  pccbf::cli::AddSweepCommand(app);
  pccbf::cli::AddConfigCommand(app);
  pccbf::cli::AddSampleCommand(app);
  pccbf::cli::AddBenchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version.
    std::fprintf(stderr, "pccbf: error: %s\n", pccbf::cli::DescribeParseError(app, e).c_str());
    return kExitUsage;
  } catch (const pccbf::Error& e) {
    std::fprintf(stderr, "pccbf: error: %s\n", e.what());
    return ExitCodeOf(e.kind());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pccbf: error: %s\n", e.what());
    return kExitInput;
  }
  return pccbf::cli::CommandExitCode();
}
