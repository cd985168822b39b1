#include "analysis/near_collision.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "pipeline/perception/kd_tree.hpp"

namespace pccbf::analysis {
namespace {

double SecondsBetween(TimeNs from_ns, TimeNs to_ns) { return 1e-9 * static_cast<double>(to_ns - from_ns); }

// What was nearest at a tick under a clearance source.
struct Nearest {
  double clearance_m = std::numeric_limits<double>::infinity();
  bool dynamic = false;
  int track_id = -1;
  TimeNs track_first_ns = 0;
  std::string name;  // Ground truth only.
};

Nearest NearestOf(const TickRecord& r, ClearanceSource source) {
  Nearest n;
  if (source == ClearanceSource::kGroundTruth) {
    n.dynamic = r.truth_pedestrian_clearance_m < r.truth_static_clearance_m;
    n.clearance_m = n.dynamic ? r.truth_pedestrian_clearance_m : r.truth_static_clearance_m;
    n.track_id = n.dynamic ? r.truth_track_id : -1;
    n.track_first_ns = r.truth_track_first_ns;
    n.name = n.dynamic ? r.truth_pedestrian : r.truth_static;
  } else {
    n.dynamic = r.dynamic_clearance_m < r.static_clearance_m;
    n.clearance_m = std::min(r.static_clearance_m, r.dynamic_clearance_m);
    n.track_id = n.dynamic ? r.nearest_track_id : -1;
    n.track_first_ns = r.nearest_track_first_ns;
  }
  return n;
}

// What the fallback did, for the cause's evidence.
const char* FallbackCommandText(FallbackCommand command) {
  switch (command) {
    case FallbackCommand::kPreviousPlan:
      return "drove the last plan's inputs on (mpc.fallback previous_plan)";
    case FallbackCommand::kBrake:
      return "stopped the robot, keeping the last plan's turn (mpc.fallback brake)";
    case FallbackCommand::kZero:
      return "stood still, no plan having been found yet";
    case FallbackCommand::kNone:
      break;
  }
  return "did nothing";
}

bool InEvent(const TickRecord& r, ClearanceSource source, const ReportConfig& config) {
  return r.fell_back() || ClearanceOf(r, source) < config.near_collision_distance_m;
}

// The perception's share: the obstacle untracked, tracked late, or its track re-born.
void PerceptionCauses(const std::vector<TickRecord>& records, std::size_t first, std::size_t last,
                      const TickRecord& worst, ClearanceSource source, const ReportConfig& config,
                      std::vector<EventCause>* causes) {
  const Nearest at_worst = NearestOf(worst, source);
  if (at_worst.dynamic && at_worst.track_id < 0 && source == ClearanceSource::kGroundTruth) {
    int matched_ticks = 0;
    for (std::size_t i = first; i <= last; ++i) {
      matched_ticks += records[i].truth_pedestrian == worst.truth_pedestrian && records[i].truth_track_id >= 0;
    }
    causes->push_back(
        {"not_tracked", fmt::format("ground truth puts pedestrian {} {:.3f} m from the footprint at the worst tick, "
                                    "but no tracked obstacle lay within {:g} m of it (report.track_match_m); a track "
                                    "matched it at {} of the event's {} ticks",
                                    worst.truth_pedestrian, at_worst.clearance_m, config.track_match_m, matched_ticks,
                                    last - first + 1)});
  }
  if (at_worst.dynamic && at_worst.track_id >= 0) {
    const double age_s = SecondsBetween(at_worst.track_first_ns, worst.time_ns);
    if (age_s < config.late_track_s) {
      causes->push_back({"late_track", fmt::format("track #{} was first tracked {:.2f} s before the closest approach "
                                                   "(report.late_track_s = {:g} s)",
                                                   at_worst.track_id, age_s, config.late_track_s)});
    }
  }
  for (std::size_t i = first + 1; i <= last; ++i) {
    const Nearest before = NearestOf(records[i - 1], source);
    const Nearest after = NearestOf(records[i], source);
    if (before.track_id >= 0 && after.track_id >= 0 && before.track_id != after.track_id &&
        after.track_first_ns > records[i - 1].time_ns) {
      causes->push_back(
          {"track_reborn",
           fmt::format("the nearest obstacle's track #{} was lost after {:.3f} s and #{} was born in its "
                       "place at {:.3f} s",
                       before.track_id, 1e-9 * records[i - 1].time_ns, after.track_id, 1e-9 * after.track_first_ns)});
      break;
    }
  }
}

// The planner's share: its prediction of the nearest track, and map points it left out.
void PlannerCauses(const std::vector<TickRecord>& records, std::size_t first, std::size_t last, std::size_t worst_index,
                   ClearanceSource source, const ReportConfig& config, std::vector<EventCause>* causes) {
  const TickRecord& worst = records[worst_index];
  const Nearest at_worst = NearestOf(worst, source);
  if (at_worst.dynamic && at_worst.track_id >= 0) {
    // The latest tick at least prediction_lookback_s before the worst one that had the track.
    for (std::size_t i = worst_index; i-- > 0;) {
      const double lead_s = SecondsBetween(records[i].time_ns, worst.time_ns);
      if (lead_s < config.prediction_lookback_s) continue;
      const auto track = records[i].tracks.find(at_worst.track_id);
      if (track == records[i].tracks.end()) break;
      const Eigen::Vector2d predicted = track->second.first + lead_s * track->second.second;
      const bool truth = source == ClearanceSource::kGroundTruth;
      const Eigen::Vector2d actual =
          truth ? worst.truth_pedestrian_position_m : worst.tracks.at(at_worst.track_id).first;
      const double error_m = (predicted - actual).norm();
      if (error_m > config.prediction_error_m) {
        causes->push_back(
            {"prediction_off", fmt::format("the prediction of track #{} made {:.2f} s before the worst tick put it at "
                                           "({:.2f}, {:.2f}) m; {} it was at ({:.2f}, {:.2f}) m, {:.2f} m off "
                                           "(report.prediction_error_m = {:g} m)",
                                           at_worst.track_id, lead_s, predicted.x(), predicted.y(),
                                           truth ? "ground truth says" : "its track says", actual.x(), actual.y(),
                                           error_m, config.prediction_error_m)});
      }
      break;
    }
  }
  for (std::size_t i = first; i <= last; ++i) {
    const TickRecord& r = records[i];
    if (!std::isfinite(r.unrisked_point_distance_m)) continue;
    causes->push_back({"unrisked_map_point",
                       fmt::format("at {:.2f} s (tick {}) the map point ({:.2f}, {:.2f}) m lay {:.3f} m from the "
                                   "robot, within delta_s, but no static risk point covered it",
                                   1e-9 * static_cast<double>(r.time_ns), r.tick, r.unrisked_point_m.x(),
                                   r.unrisked_point_m.y(), r.unrisked_point_distance_m)});
    break;
  }
}

// The causes of the event over records[first..last] with its worst tick records[worst_index].
std::vector<EventCause> CausesOf(const std::vector<TickRecord>& records, std::size_t first, std::size_t last,
                                 std::size_t worst_index, ClearanceSource source, const ReportConfig& config) {
  std::vector<EventCause> causes;
  PerceptionCauses(records, first, last, records[worst_index], source, config, &causes);
  PlannerCauses(records, first, last, worst_index, source, config, &causes);
  std::map<FallbackCommand, int> fallbacks;
  double max_diff = 0.0;
  for (std::size_t i = first; i <= last; ++i) {
    if (records[i].fell_back()) ++fallbacks[records[i].fallback];
    if (std::isfinite(records[i].field_diff)) max_diff = std::max(max_diff, records[i].field_diff);
  }
  if (!fallbacks.empty()) {
    int failed = 0;
    std::vector<std::string> commands;
    for (const auto& [command, ticks] : fallbacks) {
      failed += ticks;
      commands.push_back(fmt::format("{} at {}", FallbackCommandText(command), ticks));
    }
    causes.push_back({"fallback", fmt::format("the planner failed at {} of the event's {} ticks; the fallback {}",
                                              failed, last - first + 1, fmt::join(commands, ", "))});
  }
  if (max_diff > config.field_divergence_tolerance) {
    causes.push_back({"field_divergence",
                      fmt::format("the bag's /cmd_vel differed from the replayed command by up to {:.3g} during the "
                                  "event",
                                  max_diff)});
  }
  return causes;
}

}  // namespace

const char* ClearanceSourceName(ClearanceSource source) {
  return source == ClearanceSource::kGroundTruth ? "ground_truth" : "map";
}

ClearanceSource ClearanceSourceOf(const std::vector<TickRecord>& records) {
  const bool truth = std::any_of(records.begin(), records.end(), [](const TickRecord& r) { return r.has_truth; });
  return truth ? ClearanceSource::kGroundTruth : ClearanceSource::kMap;
}

double ClearanceOf(const TickRecord& record, ClearanceSource source) {
  return source == ClearanceSource::kGroundTruth
             ? std::min(record.truth_static_clearance_m, record.truth_pedestrian_clearance_m)
             : std::min(record.static_clearance_m, record.dynamic_clearance_m);
}

TickRecorder::TickRecorder(const Parameters& parameters)
    : footprint_radius_m_(parameters.robot.circumscribed_radius_m()),
      track_match_m_(parameters.report.track_match_m),
      delta_s_m_(parameters.cbf.delta_s_m),
      voxel_m_(parameters.map.resolution_m),
      fallback_rule_(parameters.mpc.fallback) {}

void TickRecorder::Record(const PlannerTick& tick) {
  TickRecord r;
  r.time_ns = tick.time_ns;
  r.tick = tick.index;
  r.planned = tick.planned;
  if (tick.planned && tick.plan.fallback_used) {
    if (tick.plan.command_source == pipeline::CommandSource::kNoSolution) {
      r.fallback = FallbackCommand::kZero;
    } else {
      r.fallback =
          fallback_rule_ == pipeline::FallbackRule::kBrake ? FallbackCommand::kBrake : FallbackCommand::kPreviousPlan;
    }
  }
  if (tick.planned) {
    r.static_clearance_m = tick.figures.static_distance_m - footprint_radius_m_;
    r.dynamic_clearance_m = tick.figures.dynamic_distance_m - footprint_radius_m_;
  }
  if (tick.perception != nullptr) {
    for (const pipeline::DynamicObstacle& obstacle : tick.perception->dynamic_obstacles) {
      first_seen_.emplace(obstacle.track_id, tick.time_ns);
      r.tracks[obstacle.track_id] = {obstacle.position_m, obstacle.velocity_mps};
    }
  }
  if (tick.planned && tick.pose != nullptr && tick.perception != nullptr) {
    const Eigen::Vector2d x0 = tick.pose->X_WB.translation().head<2>();
    double nearest = std::numeric_limits<double>::infinity();
    for (const pipeline::DynamicObstacle& obstacle : tick.perception->dynamic_obstacles) {
      for (const Eigen::Vector3d& p : obstacle.points_W) {
        const double d = (p.head<2>() - x0).norm();
        if (d < nearest) {
          nearest = d;
          r.nearest_track_id = obstacle.track_id;
        }
      }
    }
    if (r.nearest_track_id >= 0) r.nearest_track_first_ns = first_seen_.at(r.nearest_track_id);
  }
  if (tick.planned && tick.pose != nullptr && tick.stage != nullptr) {
    RecordUnriskedPoint(tick, tick.pose->X_WB.translation().head<2>(), &r);
  }
  if (tick.pose != nullptr) {
    r.has_pose = true;
    r.position_m = tick.pose->X_WB.translation().head<2>();
  }
  if (tick.truth != nullptr) RecordTruth(*tick.truth, tick.perception, &r);
  if (tick.field_command != nullptr) {
    r.field_diff = std::max(std::abs(tick.command.linear_mps - tick.field_command->linear_mps),
                            std::abs(tick.command.angular_radps - tick.field_command->angular_radps));
  }
  r.status = tick.planned ? pipeline::SolveStatusName(tick.plan.status) : tick.skip_reason;
  r.v_mps = tick.command.linear_mps;
  r.omega_radps = tick.command.angular_radps;
  r.min_cbf_margin = tick.figures.min_cbf_margin;
  r.solve_ms = 1e3 * tick.plan.solve_wall_s;
  records_.push_back(r);
}

void TickRecorder::RecordUnriskedPoint(const PlannerTick& tick, const Eigen::Vector2d& x0, TickRecord* r) const {
  const pipeline::KdTree3& tree = tick.stage->ftd_map().static_tree();
  if (tree.size() == 0) return;
  const pipeline::KdTree3::Nearest nearest = tree.FindNearest({x0.x(), x0.y(), 0.0});
  if (nearest.distance_m >= delta_s_m_) return;
  const Eigen::Vector2d point = tree.points()[nearest.index].head<2>();
  for (const pipeline::RiskPoint& risk : tick.plan.risk_points) {
    if (risk.kind == pipeline::RiskKind::kStatic && (risk.position_m - point).norm() <= voxel_m_) return;
  }
  r->unrisked_point_distance_m = nearest.distance_m;
  r->unrisked_point_m = point;
}

void TickRecorder::RecordTruth(const TruthClearance& truth, const pipeline::PerceptionOutput* perception,
                               TickRecord* r) const {
  r->has_truth = true;
  r->truth_static_clearance_m = truth.static_m;
  r->truth_static = truth.static_name;
  r->truth_pedestrian_clearance_m = truth.pedestrian_m;
  r->truth_pedestrian = truth.pedestrian_name;
  r->truth_pedestrian_position_m = truth.pedestrian_position_m;
  if (perception == nullptr || truth.pedestrian_name.empty()) return;
  double nearest_m = std::numeric_limits<double>::infinity();
  for (const pipeline::DynamicObstacle& obstacle : perception->dynamic_obstacles) {
    const double error_m = (obstacle.position_m - truth.pedestrian_position_m).norm();
    if (error_m <= track_match_m_ && error_m < nearest_m) {
      nearest_m = error_m;
      r->truth_track_id = obstacle.track_id;
      r->truth_track_first_ns = first_seen_.at(obstacle.track_id);
    }
  }
}

std::vector<NearCollisionEvent> FindNearCollisions(const std::vector<TickRecord>& records, const ReportConfig& config) {
  // Runs of ticks in an event, merged across gaps shorter than event_merge_gap_s.
  const ClearanceSource source = ClearanceSourceOf(records);
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!InEvent(records[i], source, config)) continue;
    if (!runs.empty() &&
        SecondsBetween(records[runs.back().second].time_ns, records[i].time_ns) < config.event_merge_gap_s) {
      runs.back().second = i;
    } else {
      runs.emplace_back(i, i);
    }
  }
  std::vector<NearCollisionEvent> events;
  for (const auto& [first, last] : runs) {
    std::size_t worst = first;
    for (std::size_t i = first; i <= last; ++i) {
      if (ClearanceOf(records[i], source) < ClearanceOf(records[worst], source)) worst = i;
    }
    const TickRecord& w = records[worst];
    const Nearest nearest = NearestOf(w, source);
    NearCollisionEvent event;
    event.start_ns = records[first].time_ns;
    event.end_ns = records[last].time_ns;
    event.worst_ns = w.time_ns;
    event.worst_tick = w.tick;
    event.min_clearance_m = nearest.clearance_m;
    event.clearance_source = source;
    event.obstacle = nearest.dynamic ? "dynamic" : "static";
    event.track_id = nearest.track_id;
    event.name = nearest.name;
    event.causes = CausesOf(records, first, last, worst, source, config);
    events.push_back(std::move(event));
  }
  return events;
}

}  // namespace pccbf::analysis
