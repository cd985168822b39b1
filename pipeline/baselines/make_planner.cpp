#include "pipeline/baselines/make_planner.hpp"

#include "pipeline/baselines/dcbf_nmpc.hpp"
#include "pipeline/baselines/depth_cbf_qp.hpp"

namespace pccbf::pipeline {

std::unique_ptr<Planner> MakePlanner(const PlannerConfigs& configs) {
  switch (configs.planner.method) {
    case PlannerMethod::kDcbfNmpc:
      return std::make_unique<DcbfNmpc>(configs.planning, configs.dcbf_nmpc);
    case PlannerMethod::kDepthCbfQp:
      return std::make_unique<DepthCbfQp>(configs.planning, configs.depth_cbf_qp);
    case PlannerMethod::kPccbf:
      break;
  }
  return std::make_unique<PlanningStage>(configs.planning);
}

}  // namespace pccbf::pipeline
