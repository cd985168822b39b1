#pragma once

/// @file
/// Configuration of Ipopt for the NMPC (upstream-algorithms.md §6.4; DESIGN.md §2): options
/// passed through, warm start, and the optional emulated time budget. Limits are iteration
/// counts so that a replay does not depend on the machine; a time budget makes it depend.

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// The linear solver of Ipopt's KKT systems. Debian's Ipopt 3.11 has MUMPS and no HSL or
/// Pardiso; kBlockLdlt is ours (planning/internal/block_ldlt.hpp), given to Ipopt as MA27.
enum class LinearSolver { kMumps, kBlockLdlt };

/// Section `solver`.
struct SolverConfig {
  static constexpr const char* kSection = "solver";

  int max_iter = 2000;                     ///< Ipopt max_iter (upstream 2000).
  double tol = 1e-8;                       ///< Ipopt tol (Ipopt default).
  double acceptable_tol = 1e-3;            ///< Ipopt acceptable_tol (upstream 1e-3).
  double acceptable_obj_change_tol = 1e-3; ///< Ipopt acceptable_obj_change_tol (upstream 1e-3).
  int acceptable_iter = 15;                ///< Ipopt acceptable_iter (Ipopt default 15).
  /// Treat "Solved_To_Acceptable_Level" as success, as CasADi's Opti does (upstream Unsure).
  bool accept_acceptable = true;
  int print_level = 0;                     ///< Ipopt print_level, [0, 12].
  /// kBlockLdlt: a block-tridiagonal LDL^T in breadth-first order; kMumps: MUMPS, as upstream.
  LinearSolver linear_solver = LinearSolver::kBlockLdlt;
  /// Ipopt mumps_scaling (MUMPS ICNTL(8)), with linear_solver mumps; 0 = none. Ipopt's default 77 (automatic) doubles
  /// each factorisation of the NMPC's KKT system (n = 324: 620 -> 310 us on this machine) and
  /// left the planner's iteration counts unchanged on every closed-loop bag tried.
  int mumps_scaling = 0;
  /// Ipopt mumps_mem_percent (MUMPS ICNTL(14)): workspace over MUMPS' estimate, %. Ipopt's
  /// default 1000 makes each factorisation allocate and touch ten times the memory it needs;
  /// when MUMPS runs short, Ipopt doubles it and factorises again.
  int mumps_mem_percent = 20;
  /// Start from the shifted previous solution (DESIGN §3); upstream starts from zeros.
  bool use_warm_start = true;
  /// With the warm start, also start from the shifted multipliers (Ipopt
  /// warm_start_init_point); off: the shifted primal point only, which took a median of 9
  /// Ipopt iterations instead of 3 in the planner benchmark.
  bool warm_start_multipliers = true;
  /// Emulated wall-time budget per solve, s; 0 = off (results then depend on the machine).
  double time_budget_s = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("max_iter", &max_iter, Unit::kCount, Range(1, 1000000), "Ipopt max_iter");
    a->Visit("tol", &tol, Unit::kNone, Range::AboveTo(0, 1), "Ipopt tol");
    a->Visit("acceptable_tol", &acceptable_tol, Unit::kNone, Range::AboveTo(0, 1e6), "Ipopt acceptable_tol");
    a->Visit("acceptable_obj_change_tol", &acceptable_obj_change_tol, Unit::kNone, Range(0, 1e20), "Ipopt acceptable_obj_change_tol");
    a->Visit("acceptable_iter", &acceptable_iter, Unit::kCount, Range(0, 1000000), "Ipopt acceptable_iter");
    a->Visit("accept_acceptable", &accept_acceptable, "Solved_To_Acceptable_Level counts as success (CasADi)");
    a->Visit("print_level", &print_level, Unit::kCount, Range(0, 12), "Ipopt print_level");
    a->Visit("linear_solver", &linear_solver, {{"mumps", LinearSolver::kMumps}, {"block_ldlt", LinearSolver::kBlockLdlt}}, "KKT solver: block_ldlt (ours, block-tridiagonal LDL^T) or mumps");
    a->Visit("mumps_scaling", &mumps_scaling, Unit::kNone, Range(-2, 77), "Ipopt mumps_scaling (MUMPS ICNTL(8)); Ipopt's default 77");
    a->Visit("mumps_mem_percent", &mumps_mem_percent, Unit::kNone, Range(0, 100000), "Ipopt mumps_mem_percent (MUMPS ICNTL(14)), %; Ipopt's default 1000");
    a->Visit("use_warm_start", &use_warm_start, "Warm start from the shifted previous solution (upstream: cold)");
    a->Visit("warm_start_multipliers", &warm_start_multipliers, "Warm start also the multipliers (Ipopt warm_start_init_point)");
    a->Visit("time_budget_s", &time_budget_s, Unit::kSeconds, Range(0, 60), "Emulated time budget per solve; 0 = off");
  }

  /// Rule: acceptable_tol >= tol (otherwise the acceptable level is stricter than the goal).
  /// @throws pccbf::Error (kConfig).
  void Validate() const;
};

}  // namespace pccbf::pipeline
