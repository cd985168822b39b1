#include "cli/option_checks.hpp"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace pccbf::cli {
namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::vector<std::string> SubcommandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(sub->get_name());
  }
  return names;
}

// A finite number above zero, or at or above it with `zero_allowed`.
CLI::Validator NumberFromZero(const std::string& unit, bool zero_allowed) {
  return CLI::Validator(
      [unit, zero_allowed](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(value) || value < 0.0 ||
            (!zero_allowed && value == 0.0)) {
          return "expected a number of " + unit + (zero_allowed ? " >= 0" : " > 0") + ", got '" + text + "'";
        }
        return "";
      },
      zero_allowed ? "NUMBER>=0" : "NUMBER>0");
}

}  // namespace

CLI::Validator NonNegativeNumber(const std::string& unit) { return NumberFromZero(unit, true); }

CLI::Validator PositiveNumber(const std::string& unit) { return NumberFromZero(unit, false); }

CLI::Validator NonNegativeInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        // strtoull accepts "-3" and wraps it, so only digits pass.
        char* end = nullptr;
        errno = 0;
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (digits) std::strtoull(text.c_str(), &end, 10);
        if (!digits || errno != 0) return "expected a whole number >= 0, got '" + text + "'";
        return "";
      },
      "N>=0");
}

CLI::Validator OneOf(const std::vector<std::string>& names) {
  return CLI::Validator(
      [names](std::string& text) -> std::string {
        for (const std::string& name : names) {
          if (text == name) return "";
        }
        return "expected one of " + Join(names) + ", got '" + text + "'";
      },
      "{" + Join(names) + "}");
}

std::string DescribeParseError(const CLI::App& app, const CLI::ParseError& error) {
  // The innermost command that was named, e.g. "pccbf bench perception".
  const CLI::App* command = &app;
  std::string path = app.get_name();
  while (!command->get_subcommands().empty()) {
    command = command->get_subcommands().front();
    path += " " + command->get_name();
  }
  const std::vector<std::string> subcommands = SubcommandNames(*command);
  if (command->get_subcommands().empty() && !subcommands.empty() && command->get_require_subcommand_min() > 0) {
    const std::vector<std::string> extras = command->remaining();
    for (const std::string& extra : extras) {
      if (!extra.empty() && extra[0] != '-') {
        return "unknown command '" + extra + "' for " + path + "; the commands are " + Join(subcommands) +
               " (see " + path + " --help)";
      }
    }
    if (extras.empty() && dynamic_cast<const CLI::RequiredError*>(&error) != nullptr) {
      return path + ": give a command: " + Join(subcommands) + " (see " + path + " --help)";
    }
  }
  return path + ": " + error.what() + " (see " + path + " --help)";
}

}  // namespace pccbf::cli
