#include "pipeline/baselines/qp_2d.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "common/error.hpp"

namespace pccbf::pipeline {
namespace {

constexpr double kFeasibilityTol = 1e-9;

bool SatisfiesAll(const Eigen::Vector2d& u, const std::vector<HalfPlane>& constraints) {
  for (const HalfPlane& c : constraints) {
    if (c.a.dot(u) < c.b - kFeasibilityTol * std::max(1.0, c.a.norm())) return false;
  }
  return true;
}

}  // namespace

Qp2dSolution SolveQp2d(const Eigen::Vector2d& u_ref, const Eigen::Vector2d& weights,
                       const std::vector<HalfPlane>& constraints) {
  PCCBF_DEMAND(weights.x() > 0.0 && weights.y() > 0.0);
  const Eigen::Vector2d w_inv = weights.cwiseInverse();
  Qp2dSolution best;
  best.u = u_ref;
  double best_cost = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Eigen::Vector2d& u, std::vector<int> active) {
    const Eigen::Vector2d e = u - u_ref;
    const double cost = e.dot(weights.cwiseProduct(e));
    if (cost >= best_cost || !SatisfiesAll(u, constraints)) return;
    best_cost = cost;
    best.feasible = true;
    best.u = u;
    best.active = std::move(active);
  };
  consider(u_ref, {});
  const int m = static_cast<int>(constraints.size());
  for (int i = 0; i < m; ++i) {
    // On a^T u = b: u = u_ref + W^-1 a (b - a^T u_ref) / (a^T W^-1 a).
    const HalfPlane& c = constraints[i];
    const double denominator = c.a.dot(w_inv.cwiseProduct(c.a));
    if (denominator <= 0.0) continue;
    consider(u_ref + w_inv.cwiseProduct(c.a) * ((c.b - c.a.dot(u_ref)) / denominator), {i});
  }
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      Eigen::Matrix2d A;
      A.row(0) = constraints[i].a.transpose();
      A.row(1) = constraints[j].a.transpose();
      const double det = A.determinant();
      if (std::abs(det) <= 1e-12 * A.row(0).norm() * A.row(1).norm()) continue;  // Parallel.
      consider(A.inverse() * Eigen::Vector2d(constraints[i].b, constraints[j].b), {i, j});
    }
  }
  return best;
}

}  // namespace pccbf::pipeline
