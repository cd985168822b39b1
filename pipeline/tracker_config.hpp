#pragma once

/// @file
/// Configuration of data association and Kalman tracking of detected boxes
/// (upstream-algorithms.md §3.7-§3.8): a Kalman filter on (x, y, vx, vy, ax, ay) per track,
/// constant velocity (paper §III-B) or constant acceleration (upstream), with
/// pseudo-measurements of velocity and acceleration from the box history.

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// What the tracker's Kalman step dt is.
enum class KalmanTimeBase {
  kStamps,  ///< The difference of the depth frames' header stamps (paper profile).
  kFixed,   ///< A fixed step (upstream: the 0.033 s timer period, whatever the real interval).
};

/// The motion model of the tracker's Kalman filter.
enum class TrackMotionModel {
  /// p += v dt; the acceleration stays zero and its pseudo-measurement has no effect (paper
  /// §III-B: "a constant velocity model"). A track starting on a walker does not overshoot.
  kConstantVelocity,
  /// p += v dt + a dt^2 / 2, v += a dt (upstream §3.8). The acceleration pseudo-measurement of
  /// a new track (from zero to walking speed) drives the velocity past the walker's for ~1 s.
  kConstantAcceleration,
};

/// Section `tracker`.
struct TrackerConfig {
  static constexpr const char* kSection = "tracker";

  double p0 = 0.25;      ///< Initial covariance P0 = p0 I (upstream e_p).
  double q_pos = 0.01;   ///< Process noise, position (e_q_pos).
  double q_vel = 0.05;   ///< Process noise, velocity (e_q_vel).
  double q_acc = 0.05;   ///< Process noise, acceleration (e_q_acc).
  double r_pos = 0.04;   ///< Measurement noise, position (e_r_pos).
  double r_vel = 0.3;    ///< Measurement noise, velocity pseudo-measurement (e_r_vel).
  double r_acc = 0.6;    ///< Measurement noise, acceleration pseudo-measurement (e_r_acc).
  TrackMotionModel motion_model = TrackMotionModel::kConstantVelocity;
  KalmanTimeBase time_base = KalmanTimeBase::kStamps;
  double fixed_dt_s = 0.033;    ///< Step when time_base is fixed, s (upstream time_difference).
  int history_size = 100;       ///< Boxes kept per track, [1, 100000].
  int averaging_frames = 10;    ///< Frames for the velocity pseudo-measurement (kalman_filter_averaging_frames).
  /// A young track's velocity pseudo-measurement is the difference of two box centres over
  /// k < averaging_frames frames, and its noise grows as 1 / k^2: r_vel and r_acc are scaled by
  /// (averaging_frames / k)^2 (and averaging_frames^2 with no earlier box). A box centre that
  /// shifts as a walker emerges from behind a pillar then no longer reads as 2 m/s. false:
  /// r_vel whatever the window (upstream).
  bool velocity_noise_by_window = true;
  double similarity_threshold = 0.02;  ///< Association needs a cosine similarity above this.
  /// A detection continues only tracks whose propagated centre is this near, m; 0 = any track
  /// (upstream). The cosine of the features ignores scale, so without a gate a chair met after
  /// a frame without it continued the track of a table 1.3 m away, which then looked dynamic.
  double max_match_distance_m = 0.6;
  /// Each track continues at most one box, its most similar; the other boxes start tracks of
  /// their own. Upstream (§3.7, false) lets several boxes continue one track, each copy with
  /// its whole history: a table's edge found beside a walker took the walker's dynamic
  /// entries, and with them force-dynamic.
  bool one_box_per_track = true;
  /// A box continues a track only if it overlaps the track's propagated box grown by this on
  /// every side, m; 0 = plain overlap (upstream). Boxes of voxel-filtered points have edges on
  /// a 0.1 m grid, and the propagated box sits at the filter's lagging position: a person at
  /// arm's length, seen as a 0.14 m patch that shifts each frame, overlapped nothing and started
  /// a new track every few frames.
  double overlap_margin_m = 0.1;
  int fix_size_history = 10;    ///< Sticky size applies after this many frames.
  double fix_size_ratio = 0.4;  ///< Keep the old size if every dimension changed <= this ratio.
  /// Upstream bug (§3.7, §7.2.12): a tracking tick without a fresh detection wipes all tracks.
  bool clear_on_missed_tick = false;
  /// A dynamic track that no box continued lives on for up to this long after its last
  /// detection while its predicted box is not wholly in the detector's view, s; 0 = it ends at
  /// once (paper, upstream). Beside the view, not being seen is no evidence of absence: a
  /// person the robot drives past leaves the image before the robot has passed them. It walks
  /// on with the velocity it had when its box was last wholly in view (and no acceleration):
  /// the frames the edge of the image cut the body pulled its box centre sideways.
  double coast_out_of_view_s = 1.0;
  /// A track that no box continued and that does not coast is kept, unseen, for up to this
  /// long after its last detection: it is neither classified nor output, and a box of a later
  /// frame may continue it; 0 = it ends at once (upstream). One frame a detector misses (the
  /// U-depth map at the edge of its reach) then no longer restarts a walker's young track.
  double keep_unseen_s = 0.15;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    const Range kVariance = Range::AboveTo(0, 1e6);
    a->Visit("p0", &p0, Unit::kNone, kVariance, "Initial state covariance P0 = p0 I");
    a->Visit("q_pos", &q_pos, Unit::kNone, kVariance, "Process noise Q, position");
    a->Visit("q_vel", &q_vel, Unit::kNone, kVariance, "Process noise Q, velocity");
    a->Visit("q_acc", &q_acc, Unit::kNone, kVariance, "Process noise Q, acceleration");
    a->Visit("r_pos", &r_pos, Unit::kNone, kVariance, "Measurement noise R, position");
    a->Visit("r_vel", &r_vel, Unit::kNone, kVariance, "Measurement noise R, velocity");
    a->Visit("r_acc", &r_acc, Unit::kNone, kVariance, "Measurement noise R, acceleration");
    a->Visit("motion_model", &motion_model,
             {{"constant_velocity", TrackMotionModel::kConstantVelocity},
              {"constant_acceleration", TrackMotionModel::kConstantAcceleration}},
             "Kalman motion model: constant_velocity (paper) or constant_acceleration (upstream)");
    a->Visit("time_base", &time_base, {{"stamps", KalmanTimeBase::kStamps}, {"fixed", KalmanTimeBase::kFixed}},
             "Kalman step: real frame stamps or fixed_dt_s (upstream)");
    a->Visit("fixed_dt_s", &fixed_dt_s, Unit::kSeconds, Range::AboveTo(0, 10), "Kalman step when time_base is fixed");
    a->Visit("history_size", &history_size, Unit::kCount, Range(1, 100000), "Boxes kept per track");
    a->Visit("averaging_frames", &averaging_frames, Unit::kCount, Range(1, 1000), "Frames for the velocity pseudo-measurement");
    a->Visit("velocity_noise_by_window", &velocity_noise_by_window,
             "A young track's velocity pseudo-measurement is trusted less (upstream: r_vel always)");
    a->Visit("similarity_threshold", &similarity_threshold, Unit::kRatio, Range(-1, 1), "Association needs cosine similarity above this");
    a->Visit("max_match_distance_m", &max_match_distance_m, Unit::kMeters, Range(0, 100),
             "A detection continues only tracks this near; 0 = any (upstream)");
    a->Visit("fix_size_history", &fix_size_history, Unit::kCount, Range(0, 100000), "Sticky box size after this many frames");
    a->Visit("fix_size_ratio", &fix_size_ratio, Unit::kRatio, Range(0, 10), "Sticky size if every dimension changed <= this");
    a->Visit("one_box_per_track", &one_box_per_track, "Each track continues at most its most similar box (upstream: several)");
    a->Visit("overlap_margin_m", &overlap_margin_m, Unit::kMeters, Range(0, 10),
             "A box continues a track only overlapping its predicted box grown by this; 0 = plain (upstream)");
    a->Visit("clear_on_missed_tick", &clear_on_missed_tick, "Upstream bug: a tick with no fresh detection wipes tracks");
    a->Visit("coast_out_of_view_s", &coast_out_of_view_s, Unit::kSeconds, Range(0, 10),
             "A dynamic track not wholly in view lives on, predicted, this long; 0 = ends at once");
    a->Visit("keep_unseen_s", &keep_unseen_s, Unit::kSeconds, Range(0, 10),
             "A track no box continued (and not coasting) is kept, unseen and not output, this long; 0 = ends at once");
  }

  /// Rule: averaging_frames <= history_size (the history must hold the averaging window).
  /// @throws pccbf::Error (kConfig).
  void Validate() const;
};

}  // namespace pccbf::pipeline
