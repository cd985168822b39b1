#include "pipeline/perception/dynamic_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "pipeline/perception/kd_tree.hpp"

namespace pccbf::pipeline {

namespace {

// InCameraView for a point given in the camera's frame.
bool InView(const Eigen::Vector3d& p_C, const ClassifierConfig& config) {
  if (!(p_C.z() > 0.0 && p_C.z() < config.fov_max_depth_m)) return false;
  return std::abs(p_C.x() / p_C.z()) < std::tan(config.fov_half_h_rad) &&
         std::abs(p_C.y() / p_C.z()) < std::tan(config.fov_half_v_rad);
}

}  // namespace

bool InCameraView(const Eigen::Vector3d& p_W, const Eigen::Isometry3d& X_WC,
                  const ClassifierConfig& config) {
  return InView(X_WC.inverse() * p_W, config);
}

VotingResult VotePointVelocities(const std::vector<Eigen::Vector3d>& current_W,
                                 const std::vector<Eigen::Vector3d>& old_W,
                                 const Eigen::Isometry3d& X_WC_old, double interval_s,
                                 const Eigen::Vector2d& box_displacement_m,
                                 double filter_speed_mps, const ClassifierConfig& config,
                                 const SampledDepthImage* old_depth) {
  VotingResult result;
  result.num_points = static_cast<int>(current_W.size());
  if (current_W.empty() || old_W.empty() || interval_s <= 0.0) return result;
  const KdTree3 old_tree(old_W);
  const Eigen::Isometry3d X_CW_old = X_WC_old.inverse();
  for (const Eigen::Vector3d& p : current_W) {
    const Eigen::Vector3d p_C = X_CW_old * p;
    if (!InView(p_C, config)) {
      ++result.num_skipped;
      continue;
    }
    const KdTree3::Nearest nearest = old_tree.FindNearest(p);
    if (nearest.index < 0 || nearest.distance_m > config.match_radius_m) {
      ++result.num_skipped;
      continue;
    }
    Eigen::Vector3d v = (p - old_W[nearest.index]) / interval_s;
    v.z() = 0.0;
    if (v.head<2>().dot(box_displacement_m) < 0.0) {
      ++result.num_skipped;
      continue;
    }
    const double noise_mps = config.voting_depth_noise_per_m * p_C.z() * p_C.z() / interval_s;
    if (v.norm() - noise_mps <= config.dynamic_velocity_mps) continue;
    // A vote from a point hidden then by another surface, not by the cluster's own old points
    // (a walker walking away stands where his old self stood in front of him), is no motion.
    if (old_depth != nullptr && config.voting_skips_hidden_points) {
      const std::optional<Eigen::Vector3d> seen = old_depth->SeenAlong(p);
      if (seen && p_C.z() - (X_CW_old * *seen).z() > config.voting_hidden_gap_m &&
          old_tree.FindNearest(*seen).distance_m > config.voting_hidden_gap_m) {
        ++result.num_skipped;
        ++result.num_hidden;
        continue;
      }
    }
    ++result.num_votes;
  }
  const int remaining = result.num_points - result.num_skipped;
  result.is_candidate = remaining > 0 &&
                        result.num_votes >= config.voting_ratio * remaining &&
                        filter_speed_mps >= config.dynamic_velocity_mps &&
                        result.num_skipped < config.max_skip_ratio * remaining;
  return result;
}

bool PassesSizeFilter(const Box3& box, const ClassifierConfig& c) {
  if (!c.use_size_filter) return true;
  return std::abs(box.size_m.x() - c.target_size_x_m) < c.size_tolerance_x_m &&
         std::abs(box.size_m.y() - c.target_size_y_m) < c.size_tolerance_y_m &&
         std::abs(box.size_m.z() - c.target_size_z_m) < c.size_tolerance_z_m;
}

namespace {

// Whether the newest classifier.free_space_frames entries all carry free-space evidence.
bool MovesThroughFreeSpace(const Track& track, const ClassifierConfig& config) {
  const int frames = config.free_space_frames;
  if (static_cast<int>(track.history.size()) < frames) return false;
  for (int k = 0; k < frames; ++k) {
    if (!track.history[k].free_space_evidence) return false;
  }
  return true;
}

// Classifies the newest entry of one track; `evidence` is where its points land in the static
// map after this frame, or null without a map.
bool IsDynamic(const Track& track, const ClassifierConfig& config, const TrackerConfig& tracker,
               const MapEvidence* evidence, const DepthHistory* depth_history) {
  const TrackEntry& now = track.history.front();
  if (now.detection.is_human && config.dynamic_from_yolo) return true;
  if (now.detection.continues_mover) return true;
  if (config.dynamic_from_free_space && MovesThroughFreeSpace(track, config)) return true;
  if (!config.dynamic_from_voting) return false;
  const int size = static_cast<int>(track.history.size());
  if (size > config.force_dynamic_range) {
    int dynamic = 0;
    for (int k = 1; k <= config.force_dynamic_range; ++k) dynamic += track.history[k].is_dynamic;
    if (dynamic >= config.force_dynamic_frames) return true;
  }
  const int gap = std::min(config.frame_gap, size - 1);
  if (gap < 1 || size < config.consistency_threshold) return false;
  const TrackEntry& old = track.history[gap];
  const double interval_s = tracker.time_base == KalmanTimeBase::kFixed
                                ? tracker.fixed_dt_s * gap
                                : static_cast<double>(now.stamp_ns - old.stamp_ns) * 1e-9;
  const Eigen::Vector2d displacement =
      now.detection.box.center_m.head<2>() - old.detection.box.center_m.head<2>();
  const SampledDepthImage* old_depth = depth_history != nullptr ? depth_history->At(old.stamp_ns) : nullptr;
  const bool candidate = VotePointVelocities(now.detection.points_W, old.detection.points_W, old.X_WC, interval_s,
                                             displacement, track.filter.velocity_mps().norm(), config, old_depth)
                             .is_candidate;
  if (!candidate || evidence == nullptr || config.voting_static_map_max_ratio >= 1.0) return candidate;
  return evidence->StaticShare() <= config.voting_static_map_max_ratio;
}

std::vector<Eigen::Vector3d> PointsInside(const Box3& box,
                                          const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> inside;
  for (const Eigen::Vector3d& p : points) {
    if (box.Contains(p)) inside.push_back(p);
  }
  return inside;
}

Box3 BoundsOf(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return BoxFromCorners(lo, hi);
}

}  // namespace

std::vector<DynamicObstacle> ClassifyTracks(std::vector<Track>* tracks,
                                            const std::vector<Eigen::Vector3d>& filtered_W,
                                            const ClassifierConfig& config, const TrackerConfig& tracker,
                                            const OccupancyMap* map, const DepthHistory* depth_history) {
  std::vector<DynamicObstacle> obstacles;
  for (Track& track : *tracks) {
    if (track.unseen) continue;  // Its newest entry is an earlier frame's, classified then.
    TrackEntry& now = track.history.front();
    const std::vector<Eigen::Vector3d>& points = now.detection.points_W;
    // One pass over the map serves both rules: the occupied count does not depend on the age.
    const bool with_evidence = map != nullptr && !now.coasting &&
                               (config.dynamic_from_free_space || config.voting_static_map_max_ratio < 1.0);
    MapEvidence evidence;
    if (with_evidence) {
      evidence = map->EvidenceOf(points, config.free_space_max_age_frames, now.X_WC.translation(),
                                 config.voting_static_map_slack_m);
    }
    if (with_evidence && config.dynamic_from_free_space &&
        static_cast<int>(points.size()) >= config.free_space_min_points) {
      now.free_space_evidence = evidence.RecentlyFreeShare() >= config.free_space_ratio;
    }
    now.is_dynamic = now.coasting ||  // Only dynamic tracks coast.
                     IsDynamic(track, config, tracker, with_evidence ? &evidence : nullptr, depth_history);
    if (!now.is_dynamic) continue;
    DynamicObstacle o;
    o.track_id = track.id;
    o.box = now.box;
    o.position_m = track.filter.position_m();
    o.velocity_mps = track.filter.velocity_mps();
    o.velocity_covariance = track.filter.velocity_covariance();
    o.detectors = now.detection.detectors;
    o.is_human = now.detection.is_human;
    o.coasting = now.coasting;
    // Upstream collects the points inside the tracked box; the paper profile inside the
    // detected box, where this frame's points are (the filter position lags a walker). Out of
    // view, the last points seen, moved along.
    if (now.coasting) {
      o.points_W = now.dynamic_points_W;
    } else {
      o.points_W = PointsInside(config.reshape_first_box_only ? now.box : now.detection.box, filtered_W);
      now.dynamic_points_W = o.points_W;
    }
    obstacles.push_back(std::move(o));
  }
  if (config.reshape_first_box_only) {
    // Upstream: every dynamic point goes to box 0, which becomes their bounding box; without
    // any point box 0 is dropped (upstream's garbage box fails the size filter).
    std::vector<Eigen::Vector3d> all;
    for (const DynamicObstacle& o : obstacles) all.insert(all.end(), o.points_W.begin(), o.points_W.end());
    if (!obstacles.empty()) {
      if (all.empty()) {
        obstacles.erase(obstacles.begin());
      } else {
        obstacles.front().box = BoundsOf(all);
        obstacles.front().points_W = all;
        for (std::size_t k = 1; k < obstacles.size(); ++k) obstacles[k].points_W.clear();
      }
    }
  } else {
    for (DynamicObstacle& o : obstacles) {
      if (!o.points_W.empty()) o.box = BoundsOf(o.points_W);
    }
  }
  obstacles.erase(std::remove_if(obstacles.begin(), obstacles.end(),
                                 [&](const DynamicObstacle& o) {
                                   return !PassesSizeFilter(o.box, config);
                                 }),
                  obstacles.end());
  return obstacles;
}

}  // namespace pccbf::pipeline
