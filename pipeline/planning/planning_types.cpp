#include "pipeline/planning/planning_types.hpp"

namespace pccbf::pipeline {

const char* RiskSourceName(RiskSource source) {
  switch (source) {
    case RiskSource::kForward:
      return "forward";
    case RiskSource::kInverse:
      return "inverse";
    case RiskSource::kNearestStep1:
      return "nearest_step1";
    case RiskSource::kOccupiedState:
      return "occupied_state";
    case RiskSource::kHistory:
      return "history";
    case RiskSource::kDynamicCloud:
      return "dynamic_cloud";
    case RiskSource::kDynamicTrack:
      return "dynamic_track";
    case RiskSource::kKfCentre:
      return "kf_centre";
    case RiskSource::kEllipse:
      return "ellipse";
    case RiskSource::kDepthPoint:
      return "depth_point";
  }
  return "unknown";
}

const char* SolveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kNotRun:
      return "not_run";
    case SolveStatus::kSucceeded:
      return "succeeded";
    case SolveStatus::kAcceptable:
      return "acceptable";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kTimeBudget:
      return "time_budget";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

}  // namespace pccbf::pipeline
