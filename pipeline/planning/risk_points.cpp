#include "pipeline/planning/risk_points.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "common/error.hpp"

namespace pccbf::pipeline {
namespace {

Eigen::Vector3d Lift(const Eigen::Vector2d& p) { return {p.x(), p.y(), 0.0}; }

RiskPoint StaticPoint(RiskSource source, int step, const Eigen::Vector2d& p, double cell_m) {
  return RiskPoint{RiskKind::kStatic, source, step, p, p, CellKey(p, cell_m)};
}

// Upstream writes the colliding robot position truncated toward zero to a 0.05 m grid.
double TruncateToGrid(double value_m, double grid_m) { return std::trunc(value_m / grid_m) * grid_m; }

// The point of P_dyn,k nearest p, and the index of its track (-1: none).
struct NearestDynamic {
  int index = -1;
  int track = -1;
  double distance_m = 0.0;
};

NearestDynamic NearestDynamicPoint(const FtdMap& ftd, int k, const Eigen::Vector2d& p) {
  const KdTree3::Nearest n = ftd.dynamic_tree(k).FindNearest(Lift(p));
  NearestDynamic out;
  if (n.index < 0) return out;
  out.index = n.index;
  out.track = ftd.dynamic_cloud(k).track_index[n.index];
  out.distance_m = n.distance_m;
  return out;
}

// Eq. (11) fails: |p_k - q|^2 - delta_d^2 < 0.
bool BreaksEq11(const NearestDynamic& n, const CbfConfig& cbf) {
  return n.distance_m * n.distance_m - cbf.delta_d_m * cbf.delta_d_m < 0.0;
}

// A dynamic risk point at step k; it moves with its track to step k + 1 (a point of no track stays).
RiskPoint DynamicPoint(RiskSource source, int k, const Eigen::Vector2d& p, int track,
                       const std::vector<PredictedTrack>& tracks) {
  if (track < 0) return RiskPoint{RiskKind::kDynamic, source, k, p, p, -1};
  const PredictedTrack& t = tracks[track];
  return RiskPoint{RiskKind::kDynamic, source, k, p, p + t.centres_m[k + 1] - t.centres_m[k], t.track_id};
}

}  // namespace

std::int64_t CellKey(const Eigen::Vector2d& p, double cell_m) {
  const auto ix = static_cast<std::int64_t>(std::floor(p.x() / cell_m));
  const auto iy = static_cast<std::int64_t>(std::floor(p.y() / cell_m));
  return static_cast<std::int64_t>((static_cast<std::uint64_t>(ix) << 32) ^
                                   (static_cast<std::uint64_t>(iy) & 0xffffffffULL));
}

std::vector<RiskPoint> DetectStaticRiskPoints(const std::vector<Eigen::Vector2d>& previous,
                                              const KdTree3& static_tree,
                                              const RiskPointsConfig& risk, const CbfConfig& cbf,
                                              double voxel_size_m) {
  PCCBF_DEMAND(previous.size() >= 2);
  std::vector<RiskPoint> found;
  if (static_tree.size() == 0) return found;
  const int N = static_cast<int>(previous.size()) - 1;
  const int last = risk.use_last_step ? N : N - 1;
  std::vector<KdTree3::Nearest> nearest(last + 1);
  std::vector<Eigen::Vector2d> point(last + 1);
  for (int k = 0; k <= last; ++k) {
    nearest[k] = static_tree.FindNearest(Lift(previous[k]));
    point[k] = static_tree.points()[nearest[k].index].head<2>();
  }
  const bool barrier = risk.static_detection == StaticDetection::kBarrier;
  const double ds = cbf.delta_s_m;
  // Eq. (9): h = d^2 - delta_s^2 <= 0, i.e. d <= delta_s; upstream compares strict thresholds.
  auto forward_hit = [&](int k) {
    return barrier ? nearest[k].distance_m * nearest[k].distance_m - ds * ds <= 0.0
                   : nearest[k].distance_m < risk.forward_threshold_m;
  };
  auto inverse_hit = [&](int k) {
    return barrier ? nearest[k].distance_m * nearest[k].distance_m - ds * ds <= 0.0
                   : nearest[k].distance_m < risk.inverse_threshold_m;
  };
  const double cell = risk.history_dedup_cell_m;

  if (risk.use_occupied_state_point) {
    const double half = 0.5 * voxel_size_m;
    for (int k = 0; k <= last; ++k) {
      // On a voxel grid the nearest centre is the voxel holding the position.
      const Eigen::Vector2d d = (point[k] - previous[k]).cwiseAbs();
      if (d.x() <= half && d.y() <= half) {
        const Eigen::Vector2d p(TruncateToGrid(previous[k].x(), half), TruncateToGrid(previous[k].y(), half));
        found.push_back(StaticPoint(RiskSource::kOccupiedState, k, p, cell));
        break;
      }
    }
  }
  int forward = -1;
  for (int k = 0; k <= last && forward < 0; ++k) {
    if (forward_hit(k)) forward = k;
  }
  if (forward >= 0) found.push_back(StaticPoint(RiskSource::kForward, forward, point[forward], cell));
  // Upstream's inverse search runs j = N - i while j > i: only the horizon's second half.
  const int first_inverse = risk.inverse_second_half_only ? N / 2 + 1 : 0;
  for (int k = last; k >= first_inverse; --k) {
    if (!inverse_hit(k)) continue;
    if (k != forward) found.push_back(StaticPoint(RiskSource::kInverse, k, point[k], cell));
    break;
  }
  if (risk.use_nearest_step1_point && forward != 0 && forward != 1 && last >= 1) {
    found.push_back(StaticPoint(RiskSource::kNearestStep1, 1, point[1], cell));
  }
  return found;
}

std::vector<RiskPoint> DetectDynamicRiskPoints(const std::vector<Eigen::Vector2d>& previous,
                                               const FtdMap& ftd, int horizon,
                                               const RiskPointsConfig& risk, const CbfConfig& cbf,
                                               const std::vector<std::int64_t>& held_tracks) {
  PCCBF_DEMAND(static_cast<int>(previous.size()) == horizon + 1 && horizon <= ftd.num_steps());
  std::vector<RiskPoint> found;
  const std::vector<PredictedTrack>& tracks = ftd.tracks();
  if (risk.dynamic_source == DynamicRiskSource::kKfCentre) {
    for (const PredictedTrack& track : tracks) {
      for (int k = 0; k + 1 < horizon; ++k) {
        RiskPoint r;
        r.kind = RiskKind::kDynamic;
        r.source = RiskSource::kKfCentre;
        r.step = k;
        r.position_m = track.centres_m[k + 1];
        r.next_position_m = track.centres_m[k + 2];
        r.key = track.track_id;
        found.push_back(r);
      }
    }
    return found;
  }
  std::vector<std::int64_t> whole_tracks;
  if (risk.dynamic_rows == DynamicRows::kWholeTrack) {
    const std::vector<std::int64_t> breaking = TracksBreakingEq11(previous, ftd, horizon, cbf);
    std::set_union(breaking.begin(), breaking.end(), held_tracks.begin(), held_tracks.end(),
                   std::back_inserter(whole_tracks));
  }
  const auto whole = [&](int t) {
    return t >= 0 && std::binary_search(whole_tracks.begin(), whole_tracks.end(), tracks[t].track_id);
  };
  for (int k = 0; k < horizon; ++k) {
    const NearestDynamic n = NearestDynamicPoint(ftd, k, previous[k]);
    if (n.index < 0 || !BreaksEq11(n, cbf) || whole(n.track)) continue;
    const DynamicCloud& cloud = ftd.dynamic_cloud(k);
    found.push_back(DynamicPoint(RiskSource::kDynamicCloud, k, cloud.points_m[n.index].head<2>(), n.track, tracks));
  }
  for (int t = 0; t < static_cast<int>(tracks.size()); ++t) {
    if (!whole(t)) continue;
    for (int k = 0; k < horizon; ++k) {
      const DynamicCloud& cloud = ftd.dynamic_cloud(k);
      int best = -1;
      double best_m2 = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
        if (cloud.track_index[i] != t) continue;
        const double d2 = (cloud.points_m[i].head<2>() - previous[k]).squaredNorm();
        if (d2 < best_m2) {
          best_m2 = d2;
          best = static_cast<int>(i);
        }
      }
      if (best >= 0) found.push_back(DynamicPoint(RiskSource::kDynamicTrack, k, cloud.points_m[best].head<2>(), t, tracks));
    }
  }
  return found;
}

std::vector<std::int64_t> TracksBreakingEq11(const std::vector<Eigen::Vector2d>& previous,
                                             const FtdMap& ftd, int horizon, const CbfConfig& cbf) {
  PCCBF_DEMAND(static_cast<int>(previous.size()) == horizon + 1 && horizon <= ftd.num_steps());
  std::vector<std::int64_t> ids;
  for (int k = 0; k < horizon; ++k) {
    const NearestDynamic n = NearestDynamicPoint(ftd, k, previous[k]);
    if (n.index >= 0 && n.track >= 0 && BreaksEq11(n, cbf)) ids.push_back(ftd.tracks()[n.track].track_id);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

bool IsHistoryPointValid(const Eigen::Vector2d& o, const UnicycleState& robot,
                         const RiskPointsConfig& risk) {
  if (risk.history_removal == HistoryRemoval::kXAhead) return o.x() >= robot.x_m + risk.history_margin_m;
  const Eigen::Vector2d d = o - robot.position_m();
  const Eigen::Vector2d heading(std::cos(robot.theta_rad), std::sin(robot.theta_rad));
  return d.norm() <= risk.history_max_range_m && d.dot(heading) >= -risk.history_margin_m;
}

RiskHistory::RiskHistory(const RiskPointsConfig& risk) : risk_(risk) {}

void RiskHistory::Add(const std::vector<RiskPoint>& detected) {
  for (RiskPoint& p : points_) {
    p.source = RiskSource::kHistory;
    p.step = -1;
  }
  for (const RiskPoint& p : detected) {
    const bool enters = p.source == RiskSource::kForward || p.source == RiskSource::kInverse ||
                        p.source == RiskSource::kOccupiedState;
    if (!enters) continue;
    if (risk_.history_dedup &&
        std::any_of(points_.begin(), points_.end(), [&](const RiskPoint& h) { return h.key == p.key; })) {
      continue;
    }
    points_.push_back(p);
  }
}

void RiskHistory::Prune(const UnicycleState& robot) {
  const auto gone = [&](const RiskPoint& p) { return !IsHistoryPointValid(p.position_m, robot, risk_); };
  points_.erase(std::remove_if(points_.begin(), points_.end(), gone), points_.end());
}

DynamicTrackMemory::DynamicTrackMemory(const RiskPointsConfig& risk)
    : hold_ns_(static_cast<TimeNs>(std::llround(risk.dynamic_hold_s * 1e9))) {}

void DynamicTrackMemory::Note(const std::vector<std::int64_t>& track_ids, TimeNs now_ns) {
  for (const std::int64_t id : track_ids) last_noted_ns_[id] = now_ns;
  for (auto it = last_noted_ns_.begin(); it != last_noted_ns_.end();) {
    it = now_ns - it->second > hold_ns_ ? last_noted_ns_.erase(it) : std::next(it);
  }
}

std::vector<std::int64_t> DynamicTrackMemory::Held(TimeNs now_ns) const {
  std::vector<std::int64_t> ids;
  for (const auto& [id, noted_ns] : last_noted_ns_) {
    if (now_ns - noted_ns <= hold_ns_) ids.push_back(id);
  }
  return ids;
}

}  // namespace pccbf::pipeline
