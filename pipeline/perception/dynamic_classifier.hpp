#pragma once

/// @file
/// Dynamic classification of tracks (paper §III-A, §IV; upstream-algorithms.md §3.9) and the
/// dynamic obstacles with their points, P_dyn,0.
///
/// Per track, on its newest entry:
/// - Case I: a YOLO-confirmed person (classifier.dynamic_from_yolo) is dynamic at once.
/// - A detection kept only because it continues a dynamic track (DetectedBox::continues_mover,
///   detector.movers_confirm_single_depth_box) stays dynamic.
/// - Force-dynamic: a track with more than force_dynamic_range entries of which at least
///   force_dynamic_frames of entries 1..range were dynamic stays dynamic.
/// - Point voting (VotePointVelocities): each point of the current cluster is compared with
///   the nearest point of the cluster g = min(frame_gap, history - 1) entries back. A point
///   not in the old camera's view, without an old point within match_radius_m, or moving
///   against the box's motion is skipped, and so is one that would vote but that the old
///   frame saw hidden behind another surface (ours: classifier.voting_skips_hidden_points);
///   the others vote if faster than V_dyn (ours: after
///   taking off what the depth noise at the point's depth explains). The track is
///   a candidate if votes / remaining >= V_vote, the filter speed >= V_dyn and skipped /
///   remaining < T_ratio; a candidate with at least consistency_threshold entries is dynamic.
///   Voting decides only when classifier.dynamic_from_voting (paper); upstream never lets it.
/// - Ours (issue 15), given the static map: free-space evidence (classifier.dynamic_from_free_space)
///   makes a track dynamic when its points kept landing in space rays had just cleared; a voting
///   candidate mostly on occupied map voxels, or just in front of them along the camera's rays
///   (classifier.voting_static_map_max_ratio, voting_static_map_slack_m), is not.
/// The points of the frame's voxel-filtered cloud inside a dynamic box are that obstacle's
/// points; the box is then re-shaped to their bounding box (upstream: box 0 only, to all
/// dynamic points), and the size filter keeps boxes near the target size.

#include <vector>

#include <Eigen/Geometry>

#include "pipeline/classifier_config.hpp"
#include "pipeline/perception/depth_history.hpp"
#include "pipeline/perception/obstacle_tracker.hpp"
#include "pipeline/perception/occupancy_map.hpp"
#include "pipeline/perception/perception_types.hpp"
#include "pipeline/tracker_config.hpp"

namespace pccbf::pipeline {

/// The outcome of point voting for one track.
struct VotingResult {
  int num_points = 0;   ///< Current cluster points considered.
  int num_votes = 0;    ///< Points faster than V_dyn.
  int num_skipped = 0;  ///< Points out of view, unmatched, hidden then or moving against the box.
  int num_hidden = 0;   ///< Of the skipped, points the old frame saw hidden behind another surface.
  bool is_candidate = false;
};

/// True if p_W is in the view of a camera at X_WC: depth in (0, fov_max_depth_m) and inside
/// the half angles fov_half_h_rad / fov_half_v_rad.
bool InCameraView(const Eigen::Vector3d& p_W, const Eigen::Isometry3d& X_WC,
                  const ClassifierConfig& config);

/// Point voting between the cluster `current_W` and the cluster `old_W` seen `interval_s`
/// earlier from X_WC_old; `box_displacement_m` is the box centre's motion over the interval
/// and `filter_speed_mps` the track's Kalman speed; `old_depth`, the old frame's depth, tells
/// which points it saw hidden (null: none is).
VotingResult VotePointVelocities(const std::vector<Eigen::Vector3d>& current_W,
                                 const std::vector<Eigen::Vector3d>& old_W,
                                 const Eigen::Isometry3d& X_WC_old, double interval_s,
                                 const Eigen::Vector2d& box_displacement_m,
                                 double filter_speed_mps, const ClassifierConfig& config,
                                 const SampledDepthImage* old_depth = nullptr);

/// True if `box` passes the size filter (or the filter is off).
bool PassesSizeFilter(const Box3& box, const ClassifierConfig& config);

/// Classifies every track's newest entry (setting its is_dynamic and free_space_evidence) and
/// returns the dynamic obstacles, with their points taken from `filtered_W` (this frame's
/// voxel-filtered points), in track order. `tracker` gives the time base of the voting
/// interval; `map`, the static map with this frame integrated, the free-space evidence and the
/// static-map veto (without it, neither applies); `depth_history`, the recent frames' depth
/// that voting asks which points were hidden (without it, none was).
std::vector<DynamicObstacle> ClassifyTracks(std::vector<Track>* tracks,
                                            const std::vector<Eigen::Vector3d>& filtered_W,
                                            const ClassifierConfig& config, const TrackerConfig& tracker,
                                            const OccupancyMap* map = nullptr,
                                            const DepthHistory* depth_history = nullptr);

}  // namespace pccbf::pipeline
