#pragma once

// The Ipopt TNLP of the CBF-NMPC (cbf_nmpc.hpp has the maths). Internal to pipeline/planning.
//
// Variables: x_0..x_N (3 each, index 3k + {0, 1, 2}), then u_0..u_{N-1} (2 each, index
// 3(N + 1) + 2k + {0, 1}). x_0 is fixed through equal bounds. Constraints: the 3N dynamics
// rows (3k + {0, 1, 2}), one row per CbfRow, then the terminal-set row if on.
// The Hessian's lower triangle has a fixed pattern: per state (x,x), (y,x), (y,y), (theta,theta);
// per input (v,theta), (v,v), (omega,omega).

#include <vector>

#include <IpTNLP.hpp>

#include "pipeline/planning/cbf_nmpc.hpp"

namespace pccbf::pipeline::internal {

class NmpcTnlp final : public Ipopt::TNLP {
 public:
  // All references must outlive the TNLP. `warm` may be null (cold start); `solution` receives
  // the result in finalize_solution.
  NmpcTnlp(const MpcConfig& mpc, const CbfConfig& cbf, const RobotConfig& robot,
           const NmpcProblem& problem, const NmpcWarmStart* warm, NmpcSolution* solution);

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda,
              Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  // The cost (8a) at the variable vector x (size NumVariables()).
  double Cost(const double* x) const;
  int NumVariables() const { return 3 * (N_ + 1) + 2 * N_; }
  int NumConstraints() const;

 private:
  int StateIndex(int k) const { return 3 * k; }
  int InputIndex(int k) const { return 3 * (N_ + 1) + 2 * k; }
  // Start of the Hessian entries of state k (4 of them) and of input k (3 of them).
  int HessStateEntry(int k) const { return 4 * k; }
  int HessInputEntry(int k) const { return 4 * (N_ + 1) + 3 * k; }

  const MpcConfig& mpc_;
  const CbfConfig& cbf_;
  const RobotConfig& robot_;
  const NmpcProblem& problem_;
  const NmpcWarmStart* warm_;
  NmpcSolution* solution_;
  int N_;
  double goal_theta_rad_;  // The goal heading nearest to x_0's.
  bool use_reference_;
};

// Maps Ipopt's return code to ours.
SolveStatus ToSolveStatus(Ipopt::ApplicationReturnStatus status);

}  // namespace pccbf::pipeline::internal
