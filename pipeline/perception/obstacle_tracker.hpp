#pragma once

/// @file
/// The obstacle tracker (upstream-algorithms.md §3.7–§3.8): keeps one track per obstacle,
/// continues tracks through data association (data_association.hpp), and runs a Kalman filter
/// per track (track_kalman_filter.hpp).
///
/// Per detection frame: each track's last box is propagated by its filter velocity over the
/// frame step; the frame's fused boxes are associated; a matched box continues its track
/// (history pushed front, filter stepped with a pseudo-measurement), an unmatched one starts a
/// new track, and tracks no box continued end (as upstream), except a dynamic one whose box is
/// not wholly in the view: it coasts (tracker.coast_out_of_view_s), its filter predicting
/// from the velocity of its newest entry wholly in view (TrackEntry::box_in_view), and its
/// last box and points moved along, until a box continues it or the time is up.
/// The tracked box takes x, y from
/// the filter and z and size from the detection; after tracker.fix_size_history frames, a
/// size that changed by at most tracker.fix_size_ratio per dimension keeps the previous size.
///
/// Usage, per frame: tracker.Update(stamp, fused_boxes, X_WC); then read tracks().

#include <deque>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/perception/depth_projection.hpp"
#include "pipeline/perception/perception_types.hpp"
#include "pipeline/perception/track_kalman_filter.hpp"
#include "pipeline/tracker_config.hpp"

namespace pccbf::pipeline {

/// One frame of a track.
struct TrackEntry {
  TimeNs stamp_ns = 0;
  DetectedBox detection;     ///< What the detectors reported (points in W).
  Box3 box;                  ///< Tracked box: filter x, y; detection z and (sticky) size.
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  ///< Filter velocity after this frame.
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  ///< Camera pose of this frame.
  bool is_dynamic = false;   ///< Set by the classifier for this frame.
  /// Set by the classifier: the detection's points landed in space rays had recently cleared
  /// (classifier.free_space_*).
  bool free_space_evidence = false;
  /// Predicted, not detected: the track coasted through this frame out of view; `detection`
  /// is the last one seen, moved with the filter.
  bool coasting = false;
  /// The tracked box's footprint lay wholly in the detector's view this frame: its centre was
  /// not pulled by the edge of the image cutting the body.
  bool box_in_view = false;
  /// The dynamic obstacle's points this frame (set by the classifier; kept on the newest
  /// entry only): what a coasting track carries on.
  std::vector<Eigen::Vector3d> dynamic_points_W;
};

/// One tracked obstacle.
struct Track {
  int id = -1;                     ///< Unique over the tracker's life, from 0.
  std::deque<TrackEntry> history;  ///< Newest first; at most tracker.history_size entries.
  TrackKalmanFilter filter;
  /// No box continued it this frame and it was kept as it was (tracker.keep_unseen_s):
  /// its newest entry is an earlier frame's.
  bool unseen = false;
};

class ObstacleTracker {
 public:
  explicit ObstacleTracker(const TrackerConfig& config) : config_(config) {}

  /// Integrates one frame's fused detections, seen from camera pose X_WC at stamp_ns by a
  /// detector that looked at `view` (what a track must be wholly inside to end unseen).
  void Update(TimeNs stamp_ns, const std::vector<DetectedBox>& detections,
              const Eigen::Isometry3d& X_WC, const ImageView& view);

  /// The boxes of the tracks that were dynamic at their newest entry, moved on to stamp_ns as
  /// Update moves them, whose footprint lies wholly in `view` from a camera at camera_z_m:
  /// the movers a detector could see whole this frame. A track no person box ever named counts
  /// only while its filter speed is at least min_unnamed_speed_mps.
  std::vector<Box3> MoverBoxesInView(TimeNs stamp_ns, const ImageView& view, double camera_z_m,
                                     double min_unnamed_speed_mps) const;

  /// A tracking tick that found no fresh detection: upstream (tracker.clear_on_missed_tick)
  /// forgets every track; otherwise nothing happens.
  void MissedTick();

  const std::vector<Track>& tracks() const { return tracks_; }
  std::vector<Track>& mutable_tracks() { return tracks_; }
  const TrackerConfig& config() const { return config_; }

 private:
  Track StartTrack(TimeNs stamp_ns, const DetectedBox& detection, const Eigen::Isometry3d& X_WC);
  // The track's newest box moved by its filter velocity to stamp_ns.
  Box3 Propagated(const Track& track, TimeNs stamp_ns) const;
  // Moves `track` on to stamp_ns without a detection, as seen from X_WC.
  void Coast(TimeNs stamp_ns, const Eigen::Isometry3d& X_WC, Track* track) const;

  TrackerConfig config_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
};

}  // namespace pccbf::pipeline
