#pragma once

/// @file
/// Checks of option values that say, in one line, the value given and what is expected, and
/// the translation of CLI11's parse errors into the `pccbf: error: ...` line every other error
/// uses. CLI11's own texts name neither the command nor, for numbers, what is expected
/// (`--seconds abc` said "not in range 0.000000 to 1797..."), and a negative count wrapped
/// around to 2^64 - 3.

#include <string>
#include <vector>

namespace CLI {
class App;
class ParseError;
class Validator;
}  // namespace CLI

namespace pccbf::cli {

/// A number >= 0 with a unit, e.g. NonNegativeNumber("s"): "expected a number of s >= 0, got 'abc'".
CLI::Validator NonNegativeNumber(const std::string& unit);

/// A number > 0 with a unit: "expected a number of s > 0, got '0'".
CLI::Validator PositiveNumber(const std::string& unit);

/// A whole number in [0, 2^64 - 1]: "expected a whole number >= 0, got '-3'".
CLI::Validator NonNegativeInteger();

/// One of `names`: "expected one of nominal, recorded, got 'x'".
CLI::Validator OneOf(const std::vector<std::string>& names);

/// The one line (without "pccbf: error: ") for a parse error of `app`, naming the command that
/// was parsed: an unknown command lists the commands, a missing subcommand lists the
/// subcommands, any other error is CLI11's text after the command and before "see --help".
std::string DescribeParseError(const CLI::App& app, const CLI::ParseError& error);

}  // namespace pccbf::cli
