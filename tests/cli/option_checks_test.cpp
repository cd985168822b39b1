// CLI11's parse errors and the option checks, through the built binary: one "pccbf: error:" line
// that names the command, the option, the value and what is expected, and exit code 2.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace pccbf::cli {
namespace {

using testing::ProcessResult;
using testing::RunPccbf;

// Runs pccbf with `args` and returns stderr, expecting exit code 2 and nothing on stdout.
std::string UsageError(const std::vector<std::string>& args) {
  const ProcessResult result = RunPccbf(args);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(result.out, "");
  return result.err;
}

TEST(ParseErrors, AnUnknownCommandListsTheCommands) {
  EXPECT_EQ(UsageError({"play"}),
            "pccbf: error: unknown command 'play' for pccbf; the commands are info, replay, render, regress, whatif, sweep, config, sample, bench "
            "(see pccbf --help)\n");
  EXPECT_EQ(UsageError({"bench", "tracking", "x.bag"}),
            "pccbf: error: unknown command 'tracking' for pccbf bench; the commands are perception, planner, camera, "
            "table1, table1-run (see "
            "pccbf bench --help)\n");
  EXPECT_EQ(UsageError({}), "pccbf: error: pccbf: give a command: info, replay, render, regress, whatif, sweep, config, sample, bench (see pccbf --help)\n");
  EXPECT_EQ(UsageError({"config"}), "pccbf: error: pccbf config: give a command: show (see pccbf config --help)\n");
}

TEST(ParseErrors, NumbersSayWhatIsExpected) {
  // CLI11 said "not in range 0.000000 to 1797...".
  EXPECT_EQ(UsageError({"replay", "x.bag", "--out", "o", "--start", "abc"}),
            "pccbf: error: pccbf replay: --start: expected a number of seconds >= 0, got 'abc' (see pccbf replay "
            "--help)\n");
  EXPECT_EQ(UsageError({"replay", "x.bag", "--out", "o", "--duration", "-1"}),
            "pccbf: error: pccbf replay: --duration: expected a number of seconds >= 0, got '-1' (see pccbf "
            "replay --help)\n");
  EXPECT_EQ(UsageError({"replay", "x.bag", "--out", "o", "--duration", "nan"}),
            "pccbf: error: pccbf replay: --duration: expected a number of seconds >= 0, got 'nan' (see pccbf "
            "replay --help)\n");
  EXPECT_EQ(UsageError({"sample", "crossing", "--out", "x.bag", "--seed", "18446744073709551616"}),
            "pccbf: error: pccbf sample: --seed: expected a whole number >= 0, got '18446744073709551616' (see "
            "pccbf sample --help)\n");
  EXPECT_EQ(UsageError({"replay", "x.bag", "--out", "o", "--timing", "live"}),
            "pccbf: error: pccbf replay: --timing: expected one of nominal, recorded, got 'live' (see pccbf replay "
            "--help)\n");
}

TEST(ParseErrors, MissingAndUnexpectedArgumentsNameTheCommand) {
  EXPECT_EQ(UsageError({"replay", "x.bag"}),
            "pccbf: error: pccbf replay: --out is required (see pccbf replay --help)\n");
  EXPECT_EQ(UsageError({"info", "x.bag", "--bogus"}),
            "pccbf: error: pccbf info: The following argument was not expected: --bogus (see pccbf info --help)\n");
}

TEST(ParseErrors, HelpAndVersionStillExitZero) {
  const ProcessResult help = RunPccbf({"bench", "perception", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--compare"), std::string::npos) << help.out;
  EXPECT_EQ(RunPccbf({"--version"}).exit_code, 0);
}

}  // namespace
}  // namespace pccbf::cli
