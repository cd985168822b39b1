#include "pipeline/perception/obstacle_tracker.hpp"

#include <algorithm>

#include "pipeline/perception/data_association.hpp"

namespace pccbf::pipeline {
namespace {

// The stamp of the track's newest detected (not coasted) entry.
TimeNs LastSeenNs(const Track& track) {
  for (const TrackEntry& e : track.history) {
    if (!e.coasting) return e.stamp_ns;
  }
  return track.history.back().stamp_ns;
}

// True when the box's footprint corners, at the camera's height, all lie in the view: then a
// detector could have seen what the box holds. Heights are left out, as a standing person is
// taller than the view up close.
bool FootprintInView(const Box3& box, const ImageView& view, double camera_z_m) {
  const Eigen::Vector3d half = 0.5 * box.size_m;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const Eigen::Vector3d corner(box.center_m.x() + sx * half.x(), box.center_m.y() + sy * half.y(), camera_z_m);
      if (!view.Contains(corner)) return false;
    }
  }
  return true;
}

// Makes `entry` the track's newest, keeping the points only on it and at most history_size entries.
void PushEntry(TrackEntry entry, int history_size, Track* track) {
  track->history.front().dynamic_points_W.clear();
  track->history.push_front(std::move(entry));
  while (static_cast<int>(track->history.size()) > history_size) track->history.pop_back();
}

}  // namespace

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

Box3 ObstacleTracker::Propagated(const Track& track, TimeNs stamp_ns) const {
  const TrackEntry& last = track.history.front();
  Box3 box = last.box;
  box.center_m.head<2>() += track.filter.velocity_mps() * KalmanStep(last.stamp_ns, stamp_ns, config_);
  return box;
}

std::vector<Box3> ObstacleTracker::MoverBoxesInView(TimeNs stamp_ns, const ImageView& view, double camera_z_m,
                                                   double min_unnamed_speed_mps) const {
  std::vector<Box3> boxes;
  for (const Track& track : tracks_) {
    if (!track.history.front().is_dynamic) continue;
    const bool named = std::any_of(track.history.begin(), track.history.end(),
                                   [](const TrackEntry& e) { return e.detection.is_human; });
    if (!named && track.filter.velocity_mps().norm() < min_unnamed_speed_mps) continue;
    const Box3 box = Propagated(track, stamp_ns);
    if (FootprintInView(box, view, camera_z_m)) boxes.push_back(box);
  }
  return boxes;
}

void ObstacleTracker::MissedTick() {
  if (config_.clear_on_missed_tick) tracks_.clear();
}

void ObstacleTracker::Coast(TimeNs stamp_ns, const Eigen::Isometry3d& X_WC, Track* track) const {
  const TrackEntry& last = track->history.front();
  // Leaving the view, the edge of the image cut the body and pulled the box centre sideways:
  // the track walks on with the velocity it had when last wholly in view.
  if (!last.coasting) {
    for (const TrackEntry& e : track->history) {
      if (e.coasting || !e.box_in_view) continue;
      track->filter.SetVelocity(e.velocity_mps);
      break;
    }
  }
  track->filter.Predict(KalmanStep(last.stamp_ns, stamp_ns, config_));
  TrackEntry entry = last;
  const Eigen::Vector2d moved = track->filter.position_m() - last.box.center_m.head<2>();
  entry.stamp_ns = stamp_ns;
  entry.coasting = true;
  entry.X_WC = X_WC;
  entry.box.center_m.head<2>() = track->filter.position_m();
  entry.velocity_mps = track->filter.velocity_mps();
  entry.detection.box.center_m.head<2>() += moved;
  entry.detection.point_mean_m.head<2>() += moved;
  for (Eigen::Vector3d& p : entry.detection.points_W) p.head<2>() += moved;
  for (Eigen::Vector3d& p : entry.dynamic_points_W) p.head<2>() += moved;
  entry.detection.is_human = false;  // Nothing confirmed it this frame.
  entry.free_space_evidence = false;
  PushEntry(std::move(entry), config_.history_size, track);
}

void ObstacleTracker::Update(TimeNs stamp_ns, const std::vector<DetectedBox>& detections,
                             const Eigen::Isometry3d& X_WC, const ImageView& view) {
  const Eigen::Vector3d camera_W = X_WC.translation();
  // Each track's last box moved by its velocity over the frame step.
  std::vector<DetectedBox> propagated;
  propagated.reserve(tracks_.size());
  for (const Track& track : tracks_) {
    DetectedBox p = track.history.front().detection;
    p.box = Propagated(track, stamp_ns);
    propagated.push_back(std::move(p));
  }
  const std::vector<int> match = AssociateBoxes(detections, propagated, camera_W, config_);
  std::vector<Track> next;
  next.reserve(detections.size());
  std::vector<bool> taken(tracks_.size(), false);
  // How many boxes still continue each track: the last one takes it over, the others copy it.
  std::vector<int> uses_left(tracks_.size(), 0);
  for (const int m : match) {
    if (m >= 0) ++uses_left[m];
  }
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const DetectedBox& detection = detections[i];
    if (match[i] < 0) {
      next.push_back(StartTrack(stamp_ns, detection, X_WC));
      next.back().history.front().box_in_view = FootprintInView(detection.box, view, camera_W.z());
      continue;
    }
    // A second box continuing an already continued track gets a copy under a new id.
    Track track = --uses_left[match[i]] == 0 ? std::move(tracks_[match[i]]) : tracks_[match[i]];
    if (taken[match[i]]) track.id = next_id_++;
    taken[match[i]] = true;
    track.unseen = false;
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
                      TrackPseudoMeasurement(center, stamp_ns, previous, config_),
                      VelocityNoiseScale(previous.size(), config_));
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
    entry.box_in_view = FootprintInView(entry.box, view, camera_W.z());
    PushEntry(std::move(entry), config_.history_size, &track);
    next.push_back(std::move(track));
  }
  const TimeNs coast_ns = static_cast<TimeNs>(config_.coast_out_of_view_s * 1e9);
  for (std::size_t t = 0; t < tracks_.size() && coast_ns > 0; ++t) {
    Track& track = tracks_[t];
    if (taken[t] || !track.history.front().is_dynamic || stamp_ns - LastSeenNs(track) > coast_ns ||
        FootprintInView(propagated[t].box, view, camera_W.z())) {
      continue;
    }
    Coast(stamp_ns, X_WC, &track);
    track.unseen = false;
    next.push_back(std::move(track));
    taken[t] = true;
  }
  const TimeNs keep_ns = static_cast<TimeNs>(config_.keep_unseen_s * 1e9);
  for (std::size_t t = 0; t < tracks_.size() && keep_ns > 0; ++t) {
    Track& track = tracks_[t];
    if (taken[t] || stamp_ns - LastSeenNs(track) > keep_ns) continue;
    track.unseen = true;
    next.push_back(std::move(track));
  }
  tracks_ = std::move(next);
}

}  // namespace pccbf::pipeline
