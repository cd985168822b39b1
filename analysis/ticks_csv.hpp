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
///  field_omega_radps,diff_v_mps,diff_omega_radps,truth_static_clearance_m,truth_static,
///  truth_pedestrian_clearance_m,truth_pedestrian`
/// - `planned` is 1, or the skip reason; `status` is SolveStatusName ("not_run" when skipped);
/// - `min_cbf_margin`, `static_distance_m`, `dynamic_distance_m` as in PlanFigures, empty when
///   there is nothing to measure;
/// - the `field_*` and `diff_*` columns compare with the bag's /cmd_vel received last at or
///   before the tick (--timing recorded: the one at the tick), diff = replayed - recorded;
///   empty when the bag has none;
/// - the `truth_*` columns are the ground-truth clearance at the bag's pose at the tick
///   (truth_clearance.hpp: the footprint robot.length_m x robot.width_m to the simulator's
///   solids), when the bag has the simulator's /sim/ topics: the clearance to the nearest static
///   solid in the footprint's height and its name ("table 0"), and to the nearest pedestrian and
///   its name; all four empty when the bag has no ground truth or there is no pose at the tick,
///   a clearance and its name empty when there is no such object. Names holding a comma or a
///   quote are quoted as RFC 4180 says.
/// Numbers are printed with 17 significant digits, so equal bits print equal and a difference
/// of 0 means bit-identical commands.
///
/// Beside them, per planned tick, deterministic like ticks.csv:
/// - `risk_points.csv`: `bag_time_ns,tick,index,kind,source,step,x_m,y_m,next_x_m,next_y_m`,
///   one row per risk point (kind static or dynamic, source RiskSourceName, step -1 for
///   historical points);
/// - `cbf_rows.csv`: `bag_time_ns,tick,risk_index,step,h,h_next,margin`, one row per CBF row at
///   the solution (risk_index: the `index` of risk_points.csv);
/// - `plans.csv`: `bag_time_ns,tick,step,x_m,y_m,theta_rad,v_mps,omega_radps`, the plan the tick
///   commanded (PlanResult: the solution, or the fallback's shifted plan), steps 0..N, the
///   inputs empty at step N.
///
/// solve_times.csv columns: `bag_time_ns,tick,solve_ms` (wall time of the Ipopt solve).
/// Every file is written through AtomicFile: it appears whole when Close() succeeds.

#include <memory>
#include <string>

#include "analysis/planner_tick.hpp"

namespace pccbf::analysis {

class TicksCsvWriter {
 public:
  /// The files go into `out_dir` (which must exist).
  /// @throws pccbf::Error (kInput) if a file cannot be created.
  explicit TicksCsvWriter(const std::string& out_dir);
  ~TicksCsvWriter();
  TicksCsvWriter(const TicksCsvWriter&) = delete;
  TicksCsvWriter& operator=(const TicksCsvWriter&) = delete;

  /// Appends the tick's rows.
  void Write(const PlannerTick& tick);
  /// Finishes the files and moves them into place.
  /// @throws pccbf::Error (kInput) if writing failed.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::analysis
