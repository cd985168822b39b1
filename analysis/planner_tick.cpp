#include "analysis/planner_tick.hpp"

#include <algorithm>

namespace pccbf::analysis {

PlanFigures MeasurePlan(const pipeline::PlanResult& plan, const pipeline::Planner& stage,
                        const OdometrySample& pose) {
  PlanFigures figures;
  for (const pipeline::RiskPoint& point : plan.risk_points) {
    if (point.kind == pipeline::RiskKind::kStatic) {
      ++figures.num_static_risk_points;
    } else {
      ++figures.num_dynamic_risk_points;
    }
  }
  figures.num_cbf_rows = static_cast<int>(plan.cbf_values.size());
  for (const pipeline::CbfValue& value : plan.cbf_values) {
    figures.min_cbf_margin = std::min(figures.min_cbf_margin, value.margin);
  }
  // The trees hold (x, y, 0), so the query drops the robot's height.
  const Eigen::Vector3d x0(pose.X_WB.translation().x(), pose.X_WB.translation().y(), 0.0);
  const pipeline::FtdMap& ftd = stage.ftd_map();
  if (ftd.static_tree().size() > 0) figures.static_distance_m = ftd.static_tree().FindNearest(x0).distance_m;
  if (ftd.num_steps() > 0 && ftd.dynamic_tree(0).size() > 0) {
    figures.dynamic_distance_m = ftd.dynamic_tree(0).FindNearest(x0).distance_m;
  }
  return figures;
}

}  // namespace pccbf::analysis
