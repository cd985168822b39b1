#include "analysis/near_collision.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pccbf::analysis {
namespace {

double SecondsBetween(TimeNs from_ns, TimeNs to_ns) { return 1e-9 * static_cast<double>(to_ns - from_ns); }

double Clearance(const TickRecord& r) { return std::min(r.static_clearance_m, r.dynamic_clearance_m); }

bool InEvent(const TickRecord& r, const ReportConfig& config) {
  return r.fallback || Clearance(r) < config.near_collision_distance_m;
}

// The causes of the event over records[first..last] with its worst tick `worst`.
std::vector<EventCause> CausesOf(const std::vector<TickRecord>& records, std::size_t first, std::size_t last,
                                 const TickRecord& worst, const NearCollisionEvent& event, const ReportConfig& config) {
  std::vector<EventCause> causes;
  if (event.obstacle == "dynamic") {
    const double age_s = SecondsBetween(worst.nearest_track_first_ns, worst.time_ns);
    if (age_s < config.late_track_s) {
      causes.push_back({"late_track", fmt::format("track #{} was first tracked {:.2f} s before the closest approach "
                                                  "(report.late_track_s = {:g} s)",
                                                  worst.nearest_track_id, age_s, config.late_track_s)});
    }
  }
  for (std::size_t i = first + 1; i <= last; ++i) {
    const TickRecord& before = records[i - 1];
    const TickRecord& after = records[i];
    if (before.nearest_track_id >= 0 && after.nearest_track_id >= 0 &&
        before.nearest_track_id != after.nearest_track_id && after.nearest_track_first_ns > before.time_ns) {
      causes.push_back({"track_reborn",
                        fmt::format("the nearest obstacle's track #{} was lost after {:.3f} s and #{} was born in its "
                                    "place at {:.3f} s",
                                    before.nearest_track_id, 1e-9 * before.time_ns, after.nearest_track_id,
                                    1e-9 * after.nearest_track_first_ns)});
      break;
    }
  }
  int fallbacks = 0;
  double max_diff = 0.0;
  for (std::size_t i = first; i <= last; ++i) {
    fallbacks += records[i].fallback;
    if (std::isfinite(records[i].field_diff)) max_diff = std::max(max_diff, records[i].field_diff);
  }
  if (fallbacks > 0) {
    causes.push_back(
        {"fallback", fmt::format("the planner failed and the fallback command drove at {} of the event's {} ticks",
                                 fallbacks, last - first + 1)});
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

TickRecorder::TickRecorder(const Parameters& parameters)
    : footprint_radius_m_(parameters.robot.circumscribed_radius_m()) {}

void TickRecorder::Record(const PlannerTick& tick) {
  TickRecord r;
  r.time_ns = tick.time_ns;
  r.tick = tick.index;
  r.planned = tick.planned;
  r.fallback = tick.planned && tick.plan.fallback_used;
  if (tick.planned) {
    r.static_clearance_m = tick.figures.static_distance_m - footprint_radius_m_;
    r.dynamic_clearance_m = tick.figures.dynamic_distance_m - footprint_radius_m_;
  }
  if (tick.perception != nullptr) {
    for (const pipeline::DynamicObstacle& obstacle : tick.perception->dynamic_obstacles) {
      first_seen_.emplace(obstacle.track_id, tick.time_ns);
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

std::vector<NearCollisionEvent> FindNearCollisions(const std::vector<TickRecord>& records, const ReportConfig& config) {
  // Runs of ticks in an event, merged across gaps shorter than event_merge_gap_s.
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!InEvent(records[i], config)) continue;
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
      if (Clearance(records[i]) < Clearance(records[worst])) worst = i;
    }
    const TickRecord& w = records[worst];
    NearCollisionEvent event;
    event.start_ns = records[first].time_ns;
    event.end_ns = records[last].time_ns;
    event.worst_ns = w.time_ns;
    event.worst_tick = w.tick;
    event.min_clearance_m = Clearance(w);
    const bool dynamic = w.dynamic_clearance_m < w.static_clearance_m;
    event.obstacle = dynamic ? "dynamic" : "static";
    event.track_id = dynamic ? w.nearest_track_id : -1;
    event.causes = CausesOf(records, first, last, w, event, config);
    events.push_back(std::move(event));
  }
  return events;
}

}  // namespace pccbf::analysis
