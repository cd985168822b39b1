#pragma once

/// @file
/// Golden regression (DESIGN.md §5, issue 13): a canonical record of what the planner did on a
/// bag, saved once (`pccbf replay ... --save-golden G.json`) and compared with a later replay
/// (`pccbf regress BAG --golden G.json`), so that a code change that alters the planner's
/// behaviour on recorded bags is caught.
///
/// The record holds, per planner tick: the bag time, whether it planned, the solver status,
/// iterations, the command (v, omega), the risk-point and CBF-row counts, the smallest CBF
/// margin and the distances to the nearest static and dynamic point. JSON, schema_version 1,
/// every number at full precision (round-trip), unknowns as null.
///
/// Tolerances of the comparison (GoldenTolerances): counts, statuses, iterations and tick
/// times must be equal; real numbers may differ by abs_tolerance + rel_tolerance * |golden|;
/// null equals null (NaN equals NaN) and nothing else. The first difference in tick order is
/// reported: the tick, its bag time, the quantity, both values and the difference.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/planner_tick.hpp"

namespace pccbf::analysis {

/// One tick of the canonical record.
struct GoldenTick {
  TimeNs time_ns = 0;
  bool planned = false;
  std::string status;
  int iterations = 0;
  double v_mps = 0.0;
  double omega_radps = 0.0;
  int static_risk_points = 0;
  int dynamic_risk_points = 0;
  int cbf_rows = 0;
  /// The numbers below are NaN when unknown (no row, no point; null in the file).
  double min_cbf_margin = 0.0;
  double static_distance_m = 0.0;
  double dynamic_distance_m = 0.0;
};

struct GoldenRecord {
  std::string bag;  ///< The bag's file name.
  std::vector<GoldenTick> ticks;
};

/// The golden tick of a planner tick.
GoldenTick GoldenTickOf(const PlannerTick& tick);

/// Writes `record` to `path` atomically. Refuses an existing file unless `overwrite`.
/// @throws pccbf::Error (kConfig) "PATH exists; pass --update to overwrite the golden", or
///   (kInput) when it cannot be written.
void WriteGolden(const std::string& path, const GoldenRecord& record, bool overwrite);

/// @throws pccbf::Error (kInput) naming the path when it cannot be read or is not a golden of
///   schema 1 (naming the key that is missing or of the wrong type).
GoldenRecord ReadGolden(const std::string& path);

struct GoldenTolerances {
  double abs_tolerance = 1e-9;
  double rel_tolerance = 1e-9;
};

/// The first difference between a golden and a replay, if any.
struct GoldenDifference {
  std::size_t tick = 0;     ///< Index of the tick (or of the first missing one).
  TimeNs time_ns = 0;       ///< Its bag time (golden's; the replay's when the golden ran out).
  std::string quantity;     ///< e.g. "v_mps", "status", "ticks".
  std::string golden;       ///< The golden's value as text.
  std::string replayed;     ///< The replay's value as text.
  double difference = 0.0;  ///< |replayed - golden| for numbers, else 0.
};

std::optional<GoldenDifference> CompareWithGolden(const GoldenRecord& golden, const GoldenRecord& replayed,
                                                  const GoldenTolerances& tolerances);

}  // namespace pccbf::analysis
