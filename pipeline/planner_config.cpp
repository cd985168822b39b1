#include "pipeline/planner_config.hpp"

namespace pccbf::pipeline {

const char* PlannerMethodName(PlannerMethod method) {
  switch (method) {
    case PlannerMethod::kPccbf:
      return "pccbf";
    case PlannerMethod::kDcbfNmpc:
      return "dcbf_nmpc";
    case PlannerMethod::kDepthCbfQp:
      return "depth_cbf_qp";
  }
  return "unknown";
}

}  // namespace pccbf::pipeline
