#pragma once

/// @file
/// Printing a ParamTable: one line per key for people, JSON for programs, and YAML that
/// loads back with ApplyYamlText (a what-if file to edit).

#include <string>
#include <vector>

#include "common/params/param_table.hpp"

namespace pccbf::params {

/// One line per parameter, in Serialize order, keys padded to one column:
/// `mpc.horizon = 20  [steps]  (--set)  — Prediction horizon N, eq. (8)`.
/// Strings are shown in double quotes; a parameter without a unit has no `[...]`.
std::string FormatText(const ParamTable& table);

/// A JSON object keyed by the full dotted key. Each value is an object with `value` (typed:
/// number, bool or string), `type` ("integer", "number", "bool", "string", "choice"), `unit`
/// (the symbol, "" when none), `min` and `max` (null when unbounded or not a number),
/// `min_exclusive`/`max_exclusive`, `choices` (choice parameters only), `doc` and `source`.
/// The extra member `"profiles"` lists `profiles` (the profiles applied, in order).
/// Output is pretty-printed with two-space indentation and ends in a newline.
std::string FormatJson(const ParamTable& table, const std::vector<std::string>& profiles);

/// Nested YAML (`mpc:` / `  horizon: 20  # doc`) holding every value of the table.
std::string FormatYaml(const ParamTable& table);

}  // namespace pccbf::params
