#pragma once

/// @file
/// Configuration of dynamic classification (paper §III-A and §IV, upstream-algorithms.md §3.9):
/// point-velocity voting, the skip ratio, force-dynamic and consistency rules, which detectors
/// may make an obstacle dynamic, and the person size filter.

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// Section `classifier`.
struct ClassifierConfig {
  static constexpr const char* kSection = "classifier";

  double dynamic_velocity_mps = 0.1;  ///< V_dyn: a point/box faster than this moves, m/s (paper §IV).
  /// V_vote: fraction of voting points needed (the paper writes "0.8 m/s"; it is a ratio, upstream).
  double voting_ratio = 0.8;
  double max_skip_ratio = 0.5;   ///< T_ratio: maximum fraction of skipped points (paper §IV).
  int frame_gap = 5;             ///< Compare with the cluster this many frames back (frame_skip).
  double match_radius_m = 2.0;   ///< Nearest old point searched within this, m.
  int force_dynamic_frames = 10; ///< Dynamic if >= this many of the last force_dynamic_range were.
  int force_dynamic_range = 30;  ///< Window of the force-dynamic rule, frames.
  int consistency_threshold = 5; ///< Minimum history for a voting candidate to become dynamic.
  double fov_half_h_rad = 0.9599310885968813;  ///< Half horizontal FOV of the in-view test, rad (55 deg).
  double fov_half_v_rad = 0.6108652381980153;  ///< Half vertical FOV of the in-view test, rad (35 deg).
  double fov_max_depth_m = 5.0;  ///< In-view test depth limit, m.
  /// YOLO-confirmed persons become dynamic immediately (case I).
  bool dynamic_from_yolo = true;
  /// U-depth/DBSCAN tracks may become dynamic by voting: the paper's "universal" ensemble.
  /// Upstream never outputs them (§3.9): only YOLO-confirmed persons are dynamic.
  bool dynamic_from_voting = true;
  /// Free-space evidence (ours, issue 15): a track whose points, on each of its newest
  /// free_space_frames entries, land mostly (free_space_ratio) in voxels that rays cleared
  /// within free_space_max_age_frames map frames and that are not occupied is a mover, dynamic
  /// whatever voting says: a walker the person detector misses, or one who stood and walks on.
  /// Static structure lands in voxels rays stop at, never in space they crossed.
  bool dynamic_from_free_space = true;
  double free_space_ratio = 0.7;     ///< Share of a cluster's points in recently cleared voxels.
  int free_space_frames = 3;         ///< Consecutive entries with that evidence.
  int free_space_max_age_frames = 45;  ///< A voxel cleared at most this many map frames ago counts.
  int free_space_min_points = 10;    ///< A cluster with fewer points gives no evidence.
  /// Static-map veto (ours, issue 15): a voting candidate with more than this share of its
  /// points in voxels the static map holds occupied is mapped structure (a table seen from a
  /// new side), not a mover; 1 = no veto (the paper's voting alone).
  double voting_static_map_max_ratio = 0.5;
  /// A point counts as on mapped structure also when it lies at most this far in front of an
  /// occupied voxel along its camera ray, m: stereo puts a grazing face's points and an edge's
  /// flying points just in front of the surface, in space rays crossed. 0: its voxel only.
  double voting_static_map_slack_m = 0.2;
  /// Ours: a point votes only when its motion exceeds what depth noise explains, sigma_z =
  /// this * z^2 at its depth z (stereo: sigma_d / (fx B); the simulator's ZED2i measured
  /// sigma_d = 0.177 px, fx = 264 px, B = 0.12 m), 1/m; 0 = none (the paper). At 4.6 m the
  /// noise is 0.12 m, which over the 0.33 s voting interval reads 0.36 m/s: every point of a
  /// stereo-seen cylinder voted.
  double voting_depth_noise_per_m = 0.0056;
  /// Ours: a point that would vote but that the old frame saw hidden behind another surface
  /// (one at least voting_hidden_gap_m nearer along its ray and that far from every old point
  /// of the cluster) is skipped: a wall strip a walker uncovers would read as a surface sliding
  /// with him. The paper votes every point.
  bool voting_skips_hidden_points = true;
  double voting_hidden_gap_m = 0.3;  ///< Depth gap and distance from the old cluster of a hiding surface, m.
  /// Upstream quirk (§3.9): only box 0 is re-shaped to the dynamic points' AABB.
  bool reshape_first_box_only = false;
  bool use_size_filter = true;   ///< Keep only boxes near the target size (constrain_size).
  double target_size_x_m = 0.5;  ///< Target box size x, m (target_object_size).
  double target_size_y_m = 0.4;  ///< Target box size y, m.
  double target_size_z_m = 0.9;  ///< Target box size z, m.
  double size_tolerance_x_m = 0.5;  ///< Keep iff |w_x - target_x| < this, m.
  double size_tolerance_y_m = 0.7;  ///< Keep iff |w_y - target_y| < this, m.
  double size_tolerance_z_m = 1.4;  ///< Keep iff |w_z - target_z| < this, m.

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    const Range kSize = Range(0, 10);
    a->Visit("dynamic_velocity_mps", &dynamic_velocity_mps, Unit::kMps, Range(0, 10), "V_dyn: dynamic velocity threshold (paper 0.1 m/s)");
    a->Visit("voting_ratio", &voting_ratio, Unit::kRatio, Range(0, 1), "V_vote: fraction of voting points (paper 0.8)");
    a->Visit("max_skip_ratio", &max_skip_ratio, Unit::kRatio, Range(0, 1), "T_ratio: maximum skipped-point ratio (paper 0.5)");
    a->Visit("frame_gap", &frame_gap, Unit::kCount, Range(1, 1000), "Compare with the cluster this many frames back");
    a->Visit("match_radius_m", &match_radius_m, Unit::kMeters, Range::AboveTo(0, 100), "Old nearest point searched within this");
    a->Visit("force_dynamic_frames", &force_dynamic_frames, Unit::kCount, Range(0, 100000), "Force dynamic after this many dynamic frames");
    a->Visit("force_dynamic_range", &force_dynamic_range, Unit::kCount, Range(1, 100000), "Window of the force-dynamic rule");
    a->Visit("consistency_threshold", &consistency_threshold, Unit::kCount, Range(0, 100000), "History needed before a candidate is dynamic");
    a->Visit("fov_half_h_rad", &fov_half_h_rad, Unit::kRadians, Range::Open(0, 1.5707963267948966), "In-view test: half horizontal FOV");
    a->Visit("fov_half_v_rad", &fov_half_v_rad, Unit::kRadians, Range::Open(0, 1.5707963267948966), "In-view test: half vertical FOV");
    a->Visit("fov_max_depth_m", &fov_max_depth_m, Unit::kMeters, Range::AboveTo(0, 100), "In-view test: depth limit");
    a->Visit("dynamic_from_yolo", &dynamic_from_yolo, "YOLO-confirmed persons are dynamic");
    a->Visit("dynamic_from_voting", &dynamic_from_voting, "U-depth/DBSCAN tracks may become dynamic by voting (upstream: never)");
    a->Visit("dynamic_from_free_space", &dynamic_from_free_space, "Tracks whose points land in space rays recently cleared are dynamic");
    a->Visit("free_space_ratio", &free_space_ratio, Unit::kRatio, Range::AboveTo(0, 1), "Free-space evidence: share of a cluster's points in recently cleared voxels");
    a->Visit("free_space_frames", &free_space_frames, Unit::kCount, Range(1, 1000), "Free-space evidence: consecutive entries needed");
    a->Visit("free_space_max_age_frames", &free_space_max_age_frames, Unit::kCount, Range(0, 100000), "Free-space evidence: a voxel cleared at most this many map frames ago counts");
    a->Visit("free_space_min_points", &free_space_min_points, Unit::kCount, Range(1, 100000), "Free-space evidence: fewest points a cluster needs to give it");
    a->Visit("voting_static_map_max_ratio", &voting_static_map_max_ratio, Unit::kRatio, Range(0, 1), "A voting candidate mostly on occupied map voxels is static (1 = off)");
    a->Visit("voting_static_map_slack_m", &voting_static_map_slack_m, Unit::kMeters, Range(0, 2),
             "Static-map veto: a point this near in front of an occupied voxel along its ray is on it");
    a->Visit("voting_depth_noise_per_m", &voting_depth_noise_per_m, Unit::kPerMeter, Range(0, 1),
             "A point votes only beyond its depth noise sigma_z = this z^2; 0 = none (paper)");
    a->Visit("voting_skips_hidden_points", &voting_skips_hidden_points,
             "Voting skips a point the old frame saw hidden behind another surface (paper: votes it)");
    a->Visit("voting_hidden_gap_m", &voting_hidden_gap_m, Unit::kMeters, Range::AboveTo(0, 10),
             "A hiding surface lies this much nearer along the ray and this far from the old cluster");
    a->Visit("reshape_first_box_only", &reshape_first_box_only, "Upstream quirk: only box 0 is re-shaped to its points");
    a->Visit("use_size_filter", &use_size_filter, "Keep only dynamic boxes near the target size");
    a->Visit("target_size_x_m", &target_size_x_m, Unit::kMeters, kSize, "Target dynamic box size x");
    a->Visit("target_size_y_m", &target_size_y_m, Unit::kMeters, kSize, "Target dynamic box size y");
    a->Visit("target_size_z_m", &target_size_z_m, Unit::kMeters, kSize, "Target dynamic box size z");
    a->Visit("size_tolerance_x_m", &size_tolerance_x_m, Unit::kMeters, kSize, "Size filter tolerance x");
    a->Visit("size_tolerance_y_m", &size_tolerance_y_m, Unit::kMeters, kSize, "Size filter tolerance y");
    a->Visit("size_tolerance_z_m", &size_tolerance_z_m, Unit::kMeters, kSize, "Size filter tolerance z");
  }

  /// Rules: force_dynamic_frames <= force_dynamic_range; at least one of dynamic_from_yolo,
  /// dynamic_from_voting and dynamic_from_free_space (otherwise nothing can ever be dynamic).
  /// @throws pccbf::Error (kConfig).
  void Validate() const;
};

}  // namespace pccbf::pipeline
