#pragma once

/// @file
/// Which planner runs at the planner ticks (pipeline/planning/planner.hpp): the paper's
/// CBF-NMPC on the FTD map's risk points, or one of the two baselines of its Table I
/// (pipeline/baselines/). Every method gets the same perception output, robot limits and goal;
/// the baselines' own settings are in sections `dcbf_nmpc` and `depth_cbf_qp`.

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// The planning method.
enum class PlannerMethod {
  kPccbf,       ///< The paper's CBF-NMPC on point-cloud risk points (planning_stage.hpp).
  kDcbfNmpc,    ///< DCBF-NMPC on ellipses (baselines/dcbf_nmpc.hpp).
  kDepthCbfQp,  ///< One-step CBF-QP safety filter on the depth frame (baselines/depth_cbf_qp.hpp).
};

/// Section `planner`.
struct PlannerConfig {
  static constexpr const char* kSection = "planner";

  PlannerMethod method = PlannerMethod::kPccbf;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("method", &method,
             {{"pccbf", PlannerMethod::kPccbf},
              {"dcbf_nmpc", PlannerMethod::kDcbfNmpc},
              {"depth_cbf_qp", PlannerMethod::kDepthCbfQp}},
             "Planner: the paper's CBF-NMPC (pccbf) or a Table I baseline (dcbf_nmpc, depth_cbf_qp)");
  }

  /// No cross-field rule.
  void Validate() const {}
};

/// "pccbf", "dcbf_nmpc" or "depth_cbf_qp".
const char* PlannerMethodName(PlannerMethod method);

}  // namespace pccbf::pipeline
