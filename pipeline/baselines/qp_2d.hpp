#pragma once

/// @file
/// A small dense quadratic programme in two variables, solved exactly by active-set
/// enumeration: the Depth-CBF-QP baseline's one-step safety filter (depth_cbf_qp.hpp).
///
///   min_u  (u - u_ref)^T diag(w) (u - u_ref)   s.t.  a_i^T u >= b_i, i = 1..m,   w > 0.
///
/// Method: the objective is strictly convex, so the minimiser is unique and satisfies the KKT
/// conditions with an active set of linearly independent constraints, in R^2 at most two. The
/// solver tries every such set, S = {}, {i} and {i, j}: the minimiser of the objective on
/// a_i^T u = b_i (i in S) in closed form (for two rows the intersection point), kept if it
/// satisfies every constraint to 1e-9 (scaled by |a_i|); the feasible candidate of least cost
/// is the solution. This is the primal active-set method with every working set enumerated
/// instead of visited in order (Nocedal and Wright, Numerical Optimization, 2nd ed., §16.5),
/// O(m^3) for m constraints: at m = 24 (20 barriers and 4 bounds) about 7000 checks, a few
/// microseconds. No candidate feasible means the constraints have no common point (m rows of
/// rank 2 in the plane): the programme is infeasible.

#include <Eigen/Core>
#include <vector>

namespace pccbf::pipeline {

/// One constraint a^T u >= b.
struct HalfPlane {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  double b = 0.0;
};

/// The outcome.
struct Qp2dSolution {
  bool feasible = false;
  Eigen::Vector2d u = Eigen::Vector2d::Zero();  ///< The minimiser; u_ref when infeasible.
  std::vector<int> active;                      ///< Indices of the active constraints.
};

/// Solves the programme of the file comment; `weights` > 0 (demanded).
Qp2dSolution SolveQp2d(const Eigen::Vector2d& u_ref, const Eigen::Vector2d& weights,
                       const std::vector<HalfPlane>& constraints);

}  // namespace pccbf::pipeline
