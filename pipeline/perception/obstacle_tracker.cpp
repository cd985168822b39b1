#include "pipeline/perception/obstacle_tracker.hpp"

#include <algorithm>

#include "pipeline/perception/data_association.hpp"

namespace pccbf::pipeline {

Track ObstacleTracker::StartTrack(TimeNs stamp_ns, const DetectedBox& detection,
                                  const Eigen::Isometry3d& X_WC) {
  Track track{next_id_++, {}, TrackKalmanFilter(config_, detection.box.center_m.head<2>())};
  TrackEntry entry;
  entry.stamp_ns = stamp_ns;
  entry.detection = detection;
  entry.box = detection.box;
  entry.X_WC = X_WC;
  track.history.push_front(std::move(entry));
  return track;
}

void ObstacleTracker::MissedTick() {
  if (config_.clear_on_missed_tick) tracks_.clear();
}

void ObstacleTracker::Update(TimeNs stamp_ns, const std::vector<DetectedBox>& detections,
                             const Eigen::Isometry3d& X_WC) {
  const Eigen::Vector3d camera_W = X_WC.translation();
  // Each track's last box moved by its velocity over the frame step.
  std::vector<DetectedBox> propagated;
  propagated.reserve(tracks_.size());
  for (const Track& track : tracks_) {
    const TrackEntry& last = track.history.front();
    DetectedBox p = last.detection;
    p.box = last.box;
    const double dt = KalmanStep(last.stamp_ns, stamp_ns, config_);
    p.box.center_m.head<2>() += track.filter.velocity_mps() * dt;
    propagated.push_back(std::move(p));
  }
  const std::vector<int> match = AssociateBoxes(detections, propagated, camera_W,
                                                config_.similarity_threshold,
                                                config_.max_match_distance_m);
  std::vector<Track> next;
  next.reserve(detections.size());
  std::vector<bool> taken(tracks_.size(), false);
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const DetectedBox& detection = detections[i];
    if (match[i] < 0) {
      next.push_back(StartTrack(stamp_ns, detection, X_WC));
      continue;
    }
    // A second box continuing an already continued track gets a copy under a new id.
    Track track = tracks_[match[i]];
    if (taken[match[i]]) track.id = next_id_++;
    taken[match[i]] = true;
    const TrackEntry& last = track.history.front();
    std::vector<TrackSample> previous;
    previous.reserve(std::min<std::size_t>(track.history.size(), config_.averaging_frames));
    for (std::size_t k = 0; k < track.history.size() &&
                            static_cast<int>(k) < config_.averaging_frames;
         ++k) {
      const TrackEntry& e = track.history[k];
      previous.push_back({e.stamp_ns, e.detection.box.center_m.head<2>(), e.velocity_mps});
    }
    const Eigen::Vector2d center = detection.box.center_m.head<2>();
    track.filter.Step(KalmanStep(last.stamp_ns, stamp_ns, config_),
                      TrackPseudoMeasurement(center, stamp_ns, previous, config_));
    TrackEntry entry;
    entry.stamp_ns = stamp_ns;
    entry.detection = detection;
    entry.box = detection.box;
    entry.box.center_m.head<2>() = track.filter.position_m();
    entry.velocity_mps = track.filter.velocity_mps();
    entry.X_WC = X_WC;
    if (static_cast<int>(track.history.size()) >= config_.fix_size_history) {
      const Eigen::Vector3d old_size = last.box.size_m;
      const Eigen::Vector3d change = (entry.box.size_m - old_size).cwiseAbs();
      if ((change.array() <= config_.fix_size_ratio * old_size.array()).all()) {
        entry.box.size_m = old_size;
      }
    }
    track.history.push_front(std::move(entry));
    while (static_cast<int>(track.history.size()) > config_.history_size) track.history.pop_back();
    next.push_back(std::move(track));
  }
  tracks_ = std::move(next);
}

}  // namespace pccbf::pipeline
