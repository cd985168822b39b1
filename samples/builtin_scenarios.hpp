#pragma once

/// @file
/// The scenarios built into the binary, as scenario YAML (scenario.hpp) held in the program:
/// - `comparison`: the paper's comparison world (upstream-algorithms.md §8.1): a rotated
///   table, a cylinder, two boxes with a 3 m gap and one pedestrian walking x = 13 at 1.0 m/s
///   (looping, phased to meet the robot), the Jackal going 15 m to (15, 0);
/// - `blackboard`: the paper's hollow obstacle, a blackboard on two legs across the path of a
///   TurtleBot4, its board above the robot;
/// - `crossing`: a pedestrian crossing at 1.2 m/s in front of a TurtleBot4 at 0.3 m/s, with a
///   table beside the path;
/// - `dense`: a room of tables and chairs, i.e. many thin legs, for a TurtleBot4.
/// Errors in them name the scenario as "builtin:NAME" with the line.

#include <string>
#include <vector>

#include "samples/scenario.hpp"

namespace pccbf::samples {

/// The built-in scenarios' names, in the order above.
std::vector<std::string> BuiltinScenarioNames();

/// The YAML text of a built-in scenario.
/// @throws pccbf::Error (kConfig) for an unknown name, listing the known ones.
const std::string& BuiltinScenarioText(const std::string& name);

/// A built-in scenario, parsed.
/// @throws pccbf::Error (kConfig) for an unknown name.
Scenario LoadBuiltinScenario(const std::string& name);

/// A scenario by built-in name or by file: a spec ending in ".yaml" or ".yml" or holding a
/// '/' is a file (LoadScenarioFile), anything else a built-in name.
/// @throws pccbf::Error (kConfig) for an unknown built-in name, listing the known ones;
///   (kInput) for a file that cannot be read or holds a mistake (file:line: field ...).
Scenario LoadScenarioByNameOrFile(const std::string& spec);

}  // namespace pccbf::samples
