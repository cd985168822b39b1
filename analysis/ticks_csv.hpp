#pragma once

/// @file
/// `ticks.csv`: one row per planner tick of a replay (DESIGN.md §5), and `solve_times.csv`
/// beside it with the one wall-clock figure, so that ticks.csv is byte-identical between runs
/// of the same bag and parameters (a golden comparison can compare it whole).
///
/// ticks.csv columns:
/// `bag_time_ns,tick,planned,status,iterations,objective,command_v_mps,command_omega_radps,
///  command_source,fallback,warm_started,num_static_risk,num_dynamic_risk,num_cbf_rows,
///  min_cbf_margin,static_distance_m,dynamic_distance_m,field_time_ns,field_v_mps,
///  field_omega_radps,diff_v_mps,diff_omega_radps`
/// - `planned` is 1, or the skip reason; `status` is SolveStatusName ("not_run" when skipped);
/// - `min_cbf_margin`, `static_distance_m`, `dynamic_distance_m` as in PlanFigures, empty when
///   there is nothing to measure;
/// - the `field_*` and `diff_*` columns compare with the bag's /cmd_vel received last at or
///   before the tick (--timing recorded: the one at the tick), diff = replayed - recorded;
///   empty when the bag has none.
/// Numbers are printed with 17 significant digits, so equal bits print equal and a difference
/// of 0 means bit-identical commands.
///
/// solve_times.csv columns: `bag_time_ns,tick,solve_ms` (wall time of the Ipopt solve).
/// Both files are written through AtomicFile: they appear whole when Close() succeeds.

#include <memory>
#include <string>

#include "analysis/planner_tick.hpp"

namespace pccbf::analysis {

class TicksCsvWriter {
 public:
  /// @throws pccbf::Error (kInput) if either file cannot be created.
  TicksCsvWriter(const std::string& ticks_path, const std::string& solve_times_path);
  ~TicksCsvWriter();
  TicksCsvWriter(const TicksCsvWriter&) = delete;
  TicksCsvWriter& operator=(const TicksCsvWriter&) = delete;

  /// Appends the tick's rows.
  void Write(const PlannerTick& tick);
  /// Finishes both files and moves them into place.
  /// @throws pccbf::Error (kInput) if writing failed.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::analysis
