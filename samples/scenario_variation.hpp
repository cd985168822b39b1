#pragma once

/// @file
/// Seeded variations of a scenario for repeated closed-loop runs (the Table I bench,
/// cli `pccbf bench table1`): run i of a seed moves the robot's start pose slightly and delays
/// every pedestrian's start, so that runs differ in what the robot meets and when, while the
/// world stays the same. Run i is the same for every planner, so methods are compared on the
/// same variations.
///
/// Draws, each uniform, from a std::mt19937_64 seeded with DeriveSeed(seed, purpose, i)
/// (field_run.hpp) and mapped to [0, 1) as (draw >> 11) * 2^-53, so the same seed and index
/// give the same scenario on every machine and standard library:
///   start x and y += U(-start_offset_m, start_offset_m), start yaw += U(-start_yaw_rad, start_yaw_rad);
///   each pedestrian's start_time_s += U(0, pedestrian_delay_s).
///
/// Usage:
///   const Scenario run = VaryScenario(LoadBuiltinScenario("comparison"), {}, seed, i);

#include <cstdint>

#include "samples/scenario.hpp"

namespace pccbf::samples {

/// How much the runs vary.
struct ScenarioVariation {
  double start_offset_m = 0.1;      ///< Largest shift of the start along x and y, m, >= 0.
  double start_yaw_rad = 0.1;       ///< Largest turn of the start heading, rad, >= 0.
  double pedestrian_delay_s = 3.0;  ///< Largest added delay of each pedestrian's start, s, >= 0.
};

/// Run `index` of `seed`: `base` varied as the file comment says.
Scenario VaryScenario(const Scenario& base, const ScenarioVariation& variation, std::uint64_t seed,
                      std::uint64_t index);

}  // namespace pccbf::samples
