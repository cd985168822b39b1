#include "pipeline/planning/nmpc_tnlp.hpp"

#include <cmath>

#include "common/error.hpp"
#include "pipeline/planning/heading.hpp"

namespace pccbf::pipeline::internal {
namespace {

constexpr double kInfinity = 1e19;  // Ipopt's default nlp_upper_bound_inf.

// h(p; o), its gradient and Hessian (symmetric 2x2: xx, xy, yy) for one barrier form, with the
// row's metric M (planning_types.hpp): d = p - o, |d|_M^2 = d^T M d.
struct Barrier {
  double value = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  double h_xx = 0.0;
  double h_xy = 0.0;
  double h_yy = 0.0;
};

Barrier EvaluateBarrier(BarrierForm form, double px, double py, const CbfRow& row, bool next) {
  const Eigen::Vector2d& o = next ? row.next_point_m : row.point_m;
  const Eigen::Matrix2d& M = row.metric;
  const double dx = px - o.x();
  const double dy = py - o.y();
  // M d; for the identity exactly (dx, dy).
  const double mx = M(0, 0) * dx + M(0, 1) * dy;
  const double my = M(1, 0) * dx + M(1, 1) * dy;
  Barrier b;
  if (form == BarrierForm::kSquared) {
    b.value = dx * mx + dy * my - row.delta_m * row.delta_m;
    b.gradient = {2.0 * mx, 2.0 * my};
    b.h_xx = 2.0 * M(0, 0);
    b.h_xy = 2.0 * M(0, 1);
    b.h_yy = 2.0 * M(1, 1);
    return b;
  }
  const double r = std::sqrt(dx * mx + dy * my + kLinearBarrierEpsilonM2);
  const double r3 = r * r * r;
  b.value = r - row.delta_m;
  b.gradient = {mx / r, my / r};
  b.h_xx = M(0, 0) / r - mx * mx / r3;
  b.h_xy = M(0, 1) / r - mx * my / r3;
  b.h_yy = M(1, 1) / r - my * my / r3;
  return b;
}

}  // namespace

NmpcTnlp::NmpcTnlp(const MpcConfig& mpc, const CbfConfig& cbf, const RobotConfig& robot,
                   const NmpcProblem& problem, const NmpcWarmStart* warm, NmpcSolution* solution)
    : mpc_(mpc),
      cbf_(cbf),
      robot_(robot),
      problem_(problem),
      warm_(warm),
      solution_(solution),
      N_(mpc.horizon),
      goal_theta_rad_(problem.initial.theta_rad +
                      WrapAngle(problem.goal.theta_rad - problem.initial.theta_rad)),
      use_reference_(!problem.reference_m.empty()) {
  PCCBF_DEMAND(!use_reference_ || static_cast<int>(problem.reference_m.size()) == N_);
  for (const CbfRow& row : problem.rows) PCCBF_DEMAND(row.step >= 0 && row.step < N_);
}

int NmpcTnlp::NumConstraints() const {
  return 3 * N_ + static_cast<int>(problem_.rows.size()) + (mpc_.use_terminal_set ? 1 : 0);
}

bool NmpcTnlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                            Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = NumVariables();
  m = NumConstraints();
  nnz_jac_g = 11 * N_ + 4 * static_cast<int>(problem_.rows.size()) + (mpc_.use_terminal_set ? 2 : 0);
  nnz_h_lag = 4 * (N_ + 1) + 3 * N_;
  index_style = C_STYLE;
  return true;
}

bool NmpcTnlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u,
                               Ipopt::Index m, Ipopt::Number* g_l, Ipopt::Number* g_u) {
  for (int i = 0; i < 3 * (N_ + 1); ++i) {
    x_l[i] = -kInfinity;
    x_u[i] = kInfinity;
  }
  const double x0[3] = {problem_.initial.x_m, problem_.initial.y_m, problem_.initial.theta_rad};
  for (int j = 0; j < 3; ++j) x_l[j] = x_u[j] = x0[j];  // (8d)
  for (int k = 0; k < N_; ++k) {
    const int u = InputIndex(k);
    x_l[u] = robot_.min_linear_mps;
    x_u[u] = robot_.max_linear_mps;
    x_l[u + 1] = -robot_.max_angular_radps;
    x_u[u + 1] = robot_.max_angular_radps;
  }
  PCCBF_DEMAND(n == NumVariables() && m == NumConstraints());
  for (int i = 0; i < 3 * N_; ++i) g_l[i] = g_u[i] = 0.0;
  int row = 3 * N_;
  for (const CbfRow& r : problem_.rows) {
    g_l[row] = CbfRowLowerBound(cbf_, r, problem_.initial.position_m());
    g_u[row++] = kInfinity;
  }
  if (mpc_.use_terminal_set) {
    g_l[row] = -kInfinity;
    g_u[row] = mpc_.terminal_radius_m * mpc_.terminal_radius_m;
  }
  return true;
}

bool NmpcTnlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                  Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                                  bool init_lambda, Ipopt::Number* lambda) {
  if (init_x) {
    for (int i = 0; i < n; ++i) x[i] = 0.0;
    if (warm_ != nullptr) {
      for (int k = 0; k <= N_; ++k) {
        const UnicycleState& s = warm_->states[k];
        x[StateIndex(k)] = s.x_m;
        x[StateIndex(k) + 1] = s.y_m;
        x[StateIndex(k) + 2] = s.theta_rad;
      }
      for (int k = 0; k < N_; ++k) {
        x[InputIndex(k)] = warm_->inputs[k].v_mps;
        x[InputIndex(k) + 1] = warm_->inputs[k].omega_radps;
      }
    }
    x[0] = problem_.initial.x_m;
    x[1] = problem_.initial.y_m;
    x[2] = problem_.initial.theta_rad;
  }
  // Ipopt asks for multipliers only with warm_start_init_point, which the solver sets only
  // when the warm start holds them.
  if (init_z) {
    if (warm_ == nullptr || static_cast<int>(warm_->z_lower.size()) != n) return false;
    for (int i = 0; i < n; ++i) {
      z_L[i] = warm_->z_lower[i];
      z_U[i] = warm_->z_upper[i];
    }
  }
  if (init_lambda) {
    if (warm_ == nullptr || static_cast<int>(warm_->lambda.size()) != m) return false;
    for (int i = 0; i < m; ++i) lambda[i] = warm_->lambda[i];
  }
  return true;
}

double NmpcTnlp::Cost(const double* x) const {
  const UnicycleState& g = problem_.goal;
  double f = 0.0;
  for (int k = 0; k <= N_; ++k) {
    const double ex = x[StateIndex(k)] - g.x_m;
    const double ey = x[StateIndex(k) + 1] - g.y_m;
    const double et = x[StateIndex(k) + 2] - goal_theta_rad_;
    if (k == N_) {
      f += mpc_.qn_x * ex * ex + mpc_.qn_y * ey * ey + mpc_.qn_theta * et * et;
      break;
    }
    f += mpc_.q_x * ex * ex + mpc_.q_y * ey * ey + mpc_.q_theta * et * et;
    const double v = x[InputIndex(k)];
    const double w = x[InputIndex(k) + 1];
    f += mpc_.r_v * v * v + mpc_.r_omega * w * w;
    if (use_reference_) {
      const double rx = x[StateIndex(k)] - problem_.reference_m[k].x();
      const double ry = x[StateIndex(k) + 1] - problem_.reference_m[k].y();
      f += mpc_.w_x * rx * rx + mpc_.w_y * ry * ry;
    }
  }
  return f;
}

bool NmpcTnlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  obj_value = Cost(x);
  return true;
}

bool NmpcTnlp::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  const UnicycleState& g = problem_.goal;
  for (int k = 0; k <= N_; ++k) {
    const int s = StateIndex(k);
    const bool terminal = k == N_;
    grad_f[s] = 2.0 * (terminal ? mpc_.qn_x : mpc_.q_x) * (x[s] - g.x_m);
    grad_f[s + 1] = 2.0 * (terminal ? mpc_.qn_y : mpc_.q_y) * (x[s + 1] - g.y_m);
    grad_f[s + 2] = 2.0 * (terminal ? mpc_.qn_theta : mpc_.q_theta) * (x[s + 2] - goal_theta_rad_);
    if (terminal) break;
    if (use_reference_) {
      grad_f[s] += 2.0 * mpc_.w_x * (x[s] - problem_.reference_m[k].x());
      grad_f[s + 1] += 2.0 * mpc_.w_y * (x[s + 1] - problem_.reference_m[k].y());
    }
    const int u = InputIndex(k);
    grad_f[u] = 2.0 * mpc_.r_v * x[u];
    grad_f[u + 1] = 2.0 * mpc_.r_omega * x[u + 1];
  }
  return true;
}

bool NmpcTnlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) {
  const double dt = mpc_.dt_s;
  for (int k = 0; k < N_; ++k) {
    const int s = StateIndex(k);
    const int s1 = StateIndex(k + 1);
    const int u = InputIndex(k);
    g[3 * k] = x[s1] - x[s] - dt * x[u] * std::cos(x[s + 2]);
    g[3 * k + 1] = x[s1 + 1] - x[s + 1] - dt * x[u] * std::sin(x[s + 2]);
    g[3 * k + 2] = x[s1 + 2] - x[s + 2] - dt * x[u + 1];
  }
  const double beta = 1.0 - cbf_.gamma;
  int row = 3 * N_;
  for (const CbfRow& r : problem_.rows) {
    const int s = StateIndex(r.step);
    const int s1 = StateIndex(r.step + 1);
    const Barrier now = EvaluateBarrier(cbf_.barrier, x[s], x[s + 1], r, false);
    const Barrier next = EvaluateBarrier(cbf_.barrier, x[s1], x[s1 + 1], r, true);
    g[row++] = next.value - beta * now.value;
  }
  if (mpc_.use_terminal_set) {
    const double ex = x[StateIndex(N_)] - problem_.goal.x_m;
    const double ey = x[StateIndex(N_) + 1] - problem_.goal.y_m;
    g[row] = ex * ex + ey * ey;
  }
  return true;
}

bool NmpcTnlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                          Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  int e = 0;
  if (values == nullptr) {
    for (int k = 0; k < N_; ++k) {
      const int s = StateIndex(k);
      const int s1 = StateIndex(k + 1);
      const int u = InputIndex(k);
      const int cols[3][4] = {{s1, s, s + 2, u}, {s1 + 1, s + 1, s + 2, u}, {s1 + 2, s + 2, u + 1, -1}};
      for (int j = 0; j < 3; ++j) {
        for (int c = 0; c < 4 && cols[j][c] >= 0; ++c) {
          iRow[e] = 3 * k + j;
          jCol[e++] = cols[j][c];
        }
      }
    }
    int row = 3 * N_;
    for (const CbfRow& r : problem_.rows) {
      const int s = StateIndex(r.step);
      const int s1 = StateIndex(r.step + 1);
      for (const int col : {s1, s1 + 1, s, s + 1}) {
        iRow[e] = row;
        jCol[e++] = col;
      }
      ++row;
    }
    if (mpc_.use_terminal_set) {
      iRow[e] = row;
      jCol[e++] = StateIndex(N_);
      iRow[e] = row;
      jCol[e++] = StateIndex(N_) + 1;
    }
    return true;
  }
  const double dt = mpc_.dt_s;
  for (int k = 0; k < N_; ++k) {
    const int s = StateIndex(k);
    const int u = InputIndex(k);
    const double c = std::cos(x[s + 2]);
    const double sn = std::sin(x[s + 2]);
    const double v = x[u];
    const double entries[11] = {1.0, -1.0, dt * v * sn, -dt * c,
                                1.0, -1.0, -dt * v * c, -dt * sn,
                                1.0, -1.0, -dt};
    for (const double entry : entries) values[e++] = entry;
  }
  const double beta = 1.0 - cbf_.gamma;
  for (const CbfRow& r : problem_.rows) {
    const int s = StateIndex(r.step);
    const int s1 = StateIndex(r.step + 1);
    const Barrier now = EvaluateBarrier(cbf_.barrier, x[s], x[s + 1], r, false);
    const Barrier next = EvaluateBarrier(cbf_.barrier, x[s1], x[s1 + 1], r, true);
    values[e++] = next.gradient.x();
    values[e++] = next.gradient.y();
    values[e++] = -beta * now.gradient.x();
    values[e++] = -beta * now.gradient.y();
  }
  if (mpc_.use_terminal_set) {
    values[e++] = 2.0 * (x[StateIndex(N_)] - problem_.goal.x_m);
    values[e++] = 2.0 * (x[StateIndex(N_) + 1] - problem_.goal.y_m);
  }
  return true;
}

bool NmpcTnlp::eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor,
                      Ipopt::Index, const Ipopt::Number* lambda, bool, Ipopt::Index,
                      Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {
    for (int k = 0; k <= N_; ++k) {
      const int s = StateIndex(k);
      const int e = HessStateEntry(k);
      const int pairs[4][2] = {{s, s}, {s + 1, s}, {s + 1, s + 1}, {s + 2, s + 2}};
      for (int j = 0; j < 4; ++j) {
        iRow[e + j] = pairs[j][0];
        jCol[e + j] = pairs[j][1];
      }
    }
    for (int k = 0; k < N_; ++k) {
      const int s = StateIndex(k);
      const int u = InputIndex(k);
      const int e = HessInputEntry(k);
      const int pairs[3][2] = {{u, s + 2}, {u, u}, {u + 1, u + 1}};
      for (int j = 0; j < 3; ++j) {
        iRow[e + j] = pairs[j][0];
        jCol[e + j] = pairs[j][1];
      }
    }
    return true;
  }
  // Objective.
  for (int k = 0; k <= N_; ++k) {
    const int e = HessStateEntry(k);
    const bool terminal = k == N_;
    double wx = terminal ? mpc_.qn_x : mpc_.q_x;
    double wy = terminal ? mpc_.qn_y : mpc_.q_y;
    if (!terminal && use_reference_) {
      wx += mpc_.w_x;
      wy += mpc_.w_y;
    }
    values[e] = obj_factor * 2.0 * wx;
    values[e + 1] = 0.0;
    values[e + 2] = obj_factor * 2.0 * wy;
    values[e + 3] = obj_factor * 2.0 * (terminal ? mpc_.qn_theta : mpc_.q_theta);
  }
  for (int k = 0; k < N_; ++k) {
    const int e = HessInputEntry(k);
    values[e] = 0.0;
    values[e + 1] = obj_factor * 2.0 * mpc_.r_v;
    values[e + 2] = obj_factor * 2.0 * mpc_.r_omega;
  }
  // Dynamics: the x and y rows are bilinear-trigonometric in (v, theta).
  const double dt = mpc_.dt_s;
  for (int k = 0; k < N_; ++k) {
    const int s = StateIndex(k);
    const int u = InputIndex(k);
    const double c = std::cos(x[s + 2]);
    const double sn = std::sin(x[s + 2]);
    const double v = x[u];
    const double lx = lambda[3 * k];
    const double ly = lambda[3 * k + 1];
    values[HessStateEntry(k) + 3] += lx * dt * v * c + ly * dt * v * sn;
    values[HessInputEntry(k)] += lx * dt * sn - ly * dt * c;
  }
  const double beta = 1.0 - cbf_.gamma;
  int row = 3 * N_;
  for (const CbfRow& r : problem_.rows) {
    const double l = lambda[row++];
    const int s = StateIndex(r.step);
    const int s1 = StateIndex(r.step + 1);
    const Barrier now = EvaluateBarrier(cbf_.barrier, x[s], x[s + 1], r, false);
    const Barrier next = EvaluateBarrier(cbf_.barrier, x[s1], x[s1 + 1], r, true);
    const int e1 = HessStateEntry(r.step + 1);
    values[e1] += l * next.h_xx;
    values[e1 + 1] += l * next.h_xy;
    values[e1 + 2] += l * next.h_yy;
    const int e0 = HessStateEntry(r.step);
    values[e0] -= l * beta * now.h_xx;
    values[e0 + 1] -= l * beta * now.h_xy;
    values[e0 + 2] -= l * beta * now.h_yy;
  }
  if (mpc_.use_terminal_set) {
    const double l = lambda[row];
    values[HessStateEntry(N_)] += 2.0 * l;
    values[HessStateEntry(N_) + 2] += 2.0 * l;
  }
  return true;
}

void NmpcTnlp::finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                                 const Ipopt::Number* z_L, const Ipopt::Number* z_U,
                                 Ipopt::Index m, const Ipopt::Number*, const Ipopt::Number* lambda,
                                 Ipopt::Number obj_value, const Ipopt::IpoptData*,
                                 Ipopt::IpoptCalculatedQuantities*) {
  NmpcSolution& out = *solution_;
  out.states.resize(N_ + 1);
  out.inputs.resize(N_);
  for (int k = 0; k <= N_; ++k) {
    out.states[k] = {x[StateIndex(k)], x[StateIndex(k) + 1], x[StateIndex(k) + 2]};
  }
  for (int k = 0; k < N_; ++k) out.inputs[k] = {x[InputIndex(k)], x[InputIndex(k) + 1]};
  out.objective = obj_value;
  out.lambda.assign(lambda, lambda + m);
  out.z_lower.assign(z_L, z_L + n);
  out.z_upper.assign(z_U, z_U + n);
}

SolveStatus ToSolveStatus(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return SolveStatus::kSucceeded;
    case Ipopt::Solved_To_Acceptable_Level:
      return SolveStatus::kAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SolveStatus::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolveStatus::kTimeBudget;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
      return SolveStatus::kInfeasible;
    default:
      return SolveStatus::kFailed;
  }
}

}  // namespace pccbf::pipeline::internal
