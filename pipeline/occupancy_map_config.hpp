#pragma once

/// @file
/// Configuration of the occupancy voxel map (paper §III-A, upstream-algorithms.md §2): the grid,
/// the log-odds sensor model, ray casting, the floor, and the free regions that keep confirmed
/// dynamic obstacles out of the static map (upstream §3.11). Probabilities are stored as
/// log-odds by the map: l = log(p / (1 - p)).

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// Section `map`.
struct OccupancyMapConfig {
  static constexpr const char* kSection = "map";

  double resolution_m = 0.1;    ///< Voxel edge, m, (0, 2] (paper §IV: 0.1 m).
  /// The map follows the robot: size_x_m x size_y_m is a window that is re-centred on the
  /// camera whenever the camera is more than recentre_distance_m from its centre in x or y,
  /// and what leaves the window is forgotten. Memory is bounded by the window, not by the
  /// distance driven. false: a fixed box centred on the world origin (upstream, 40 x 40 m).
  bool follow_robot = true;
  double recentre_distance_m = 2.0;  ///< Camera offset from the window centre that moves it, m.
  double size_x_m = 20.0;       ///< Map extent in x (the window, or the fixed box), m.
  double size_y_m = 20.0;       ///< Map extent in y, m.
  double size_z_m = 3.0;        ///< Map extent in z above ground_height_m, m.
  /// Floor handling: the map starts at this height, so returns below it (the floor) only
  /// clear space on their way (upstream ground_height 0.1 m).
  double ground_height_m = 0.1;
  double local_update_x_m = 5.0;  ///< Half-size in x of the update box around the camera, m (±5 m).
  double local_update_y_m = 5.0;  ///< Half-size in y of the update box, m.
  double local_update_z_m = 5.0;  ///< Half-size in z of the update box, m.
  double raycast_max_m = 5.0;   ///< Rays longer than this are cut and end free, m.
  double p_hit = 0.70;          ///< P(occupied | hit), (0.5, 1).
  /// P(occupied | miss), (0, 0.5). 0.4 is OctoMap's sensor model: six missed frames clear a
  /// saturated voxel, so the few wrong rays a stereo frame casts past a depth edge or along a
  /// grazing surface cannot clear what hits held for seconds. Upstream 0.25: two frames.
  double p_miss = 0.4;
  double p_min = 0.12;          ///< Lower clamp; also the "free" level.
  double p_max = 0.97;          ///< Upper clamp.
  double p_occ = 0.80;          ///< A voxel at or above this is occupied.
  double inflation_radius_m = 0.0;     ///< Obstacle inflation, m (upstream robot_size 0: none).
  double local_bound_inflation_m = 3.0;  ///< Extra x,y margin of the inflation box, m.
  bool clean_outside_local = false;    ///< Reset voxels outside the local box (upstream false).
  /// Paper §III-A: a voxel filter removes noise before the map ("[Leveraging]"); upstream applies
  /// it only in the detector (upstream §3.2). A voxel takes a hit only when at least
  /// voxel_filter_min_points projected points fall in it this frame.
  bool use_voxel_filter = true;
  int voxel_filter_min_points = 15;   ///< Points per voxel per frame, [1, 10000] (upstream 15).
  /// Beyond the range where a face squarely in view gives voxel_filter_min_points, a voxel
  /// needs this fraction of what it gives instead, [0, 1]; 0 = the fixed count.
  double voxel_filter_range_fraction = 0.3;
  /// A voxel with fewer returns than the filter asks, and no more misses, takes that share of
  /// a hit instead of none: a table top seen edge-on or a 3 cm leg gives a voxel one or two
  /// returns a frame, every frame, where a fixed share of nothing starves it. false: no update.
  bool voxel_filter_partial_hits = true;
  /// A miss clears a voxel only when its centre is in the camera's view and no part of it is
  /// nearer than the camera sees (camera.min_depth_m, when depth.too_near skips). A voxel cut
  /// by the edge of the view, or reaching into the blind depth, is crossed by rays beside what
  /// it holds, which could not return a ray (a table leg the robot turns past at 0.25 m);
  /// upstream clears every voxel a ray crosses.
  bool clear_only_in_view = true;
  /// Pixels inside the latest person boxes, when those are at most this old at the depth
  /// frame's stamp, are left out of the map: people are dynamic (paper §III-A), even where
  /// YOLO-Fusion cannot place them (too few points at the edge of the view), s. 0 = off (upstream).
  /// The voxels their returns land in are not cleared that frame: a false person
  /// box on a pillar must not let the rays grazing past it clear the pillar (and make it a
  /// mover by its free-space evidence).
  double people_mask_max_age_s = 0.2;
  /// A dynamic obstacle that coasts (tracker.coast_out_of_view_s) is partly out of view, not
  /// gone: the returns inside its free region, moved on by its velocity to the frame's stamp,
  /// are held (neither mapped nor cleared), as the people mask holds its pixels. A walker the
  /// detectors lose at the image's edge as the robot passes (only his legs in view) otherwise
  /// leaves them in the static map; holding, unlike freeing, erases nothing the map holds.
  /// false: a coasting obstacle keeps nothing out (no coasting upstream).
  bool hold_coasting_movers = true;
  /// Free-space evidence (FramesSinceCleared) comes only from measured rays: those that ended
  /// on a return, or at a pixel farther than the camera's range. The free ray of a pixel without
  /// depth only assumes the space empty, and stereo casts one through every plain surface it
  /// cannot match: a box matched late landed in space such rays had "cleared" and read as a
  /// mover. false: every miss counts.
  bool evidence_from_measured_rays = true;
  /// Ray counting (upstream occupancyMap.cpp 642-652, 858-888): every free ray end counts a
  /// miss of its own, also where another ray ended (its walk, if any, counts another), and a
  /// walk counts its miss on the voxel where it stops, the end voxel included. Ours: a free
  /// end's only miss is its walk's, and a walk stops before a voxel another ray crossed.
  bool upstream_ray_counting = false;
  /// Upstream §3.11's free region: its top is the box centre's height plus the box's full
  /// height plus free_margin_z_m (over-covering by half the height), and it frees every voxel
  /// it touches. Ours: the box top plus the margin, and voxels whose centre it holds.
  bool upstream_free_region = false;
  /// The free region also covers the box moved back along its velocity over this time, s,
  /// [0, 10]: where the mover was while the tracker took it for static or lagged behind it, so
  /// its trail leaves no footprint while a table or a wall beside it keeps its voxels. 0: the
  /// box only (upstream, which covers the lag with margins of 0.3 and 0.5 m instead).
  double free_sweep_s = 0.5;
  double free_margin_x_m = 0.1;  ///< Free region around a dynamic box, x margin, m (upstream §3.11: 0.3).
  double free_margin_y_m = 0.1;  ///< Free region y margin, m (upstream 0.3 + 2 resolution = 0.5).
  double free_margin_z_m = 0.3;  ///< Free region margin above the box, m.
  int free_history_frames = 6;   ///< How many past free-region lists stay in force, [0, 1000].

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    const Range kLength = Range::AboveTo(0, 1000);
    const Range kProbability = Range::Open(0, 1);
    a->Visit("resolution_m", &resolution_m, Unit::kMeters, Range::AboveTo(0, 2), "Voxel edge length (paper: 0.1 m)");
    a->Visit("follow_robot", &follow_robot, "The map is a window that follows the robot (false: a fixed box at the origin)");
    a->Visit("recentre_distance_m", &recentre_distance_m, Unit::kMeters, Range(0, 1000),
             "The window moves when the camera is this far from its centre in x or y");
    a->Visit("size_x_m", &size_x_m, Unit::kMeters, kLength, "Map extent in x: the window, or the box centred on the origin");
    a->Visit("size_y_m", &size_y_m, Unit::kMeters, kLength, "Map extent in y: the window, or the box centred on the origin");
    a->Visit("size_z_m", &size_z_m, Unit::kMeters, kLength, "Map extent in z above ground_height_m");
    a->Visit("ground_height_m", &ground_height_m, Unit::kMeters, Range(-10, 10), "Map floor: returns below it only clear space");
    a->Visit("local_update_x_m", &local_update_x_m, Unit::kMeters, kLength, "Half-size x of the update box around the camera");
    a->Visit("local_update_y_m", &local_update_y_m, Unit::kMeters, kLength, "Half-size y of the update box around the camera");
    a->Visit("local_update_z_m", &local_update_z_m, Unit::kMeters, kLength, "Half-size z of the update box around the camera");
    a->Visit("raycast_max_m", &raycast_max_m, Unit::kMeters, kLength, "Rays are cut to this length and end free");
    a->Visit("p_hit", &p_hit, Unit::kProbability, Range::Open(0.5, 1), "Occupancy probability of a hit");
    a->Visit("p_miss", &p_miss, Unit::kProbability, Range::Open(0, 0.5), "Occupancy probability of a miss");
    a->Visit("p_min", &p_min, Unit::kProbability, kProbability, "Lower clamp of the occupancy probability (free level)");
    a->Visit("p_max", &p_max, Unit::kProbability, kProbability, "Upper clamp of the occupancy probability");
    a->Visit("p_occ", &p_occ, Unit::kProbability, kProbability, "Occupied at or above this probability");
    a->Visit("inflation_radius_m", &inflation_radius_m, Unit::kMeters, Range(0, 10), "Obstacle inflation radius (upstream 0)");
    a->Visit("local_bound_inflation_m", &local_bound_inflation_m, Unit::kMeters, Range(0, 100), "Extra x,y margin of the inflation box");
    a->Visit("clean_outside_local", &clean_outside_local, "Reset voxels outside the local update box");
    a->Visit("use_voxel_filter", &use_voxel_filter, "Voxel noise filter before the map (paper III-A; upstream: detector only)");
    a->Visit("voxel_filter_min_points", &voxel_filter_min_points, Unit::kCount, Range(1, 10000), "Points per voxel per frame for a hit");
    a->Visit("voxel_filter_range_fraction", &voxel_filter_range_fraction, Unit::kRatio, Range(0, 1),
             "Far voxels need this fraction of a square-on face's points instead; 0 = fixed count");
    a->Visit("voxel_filter_partial_hits", &voxel_filter_partial_hits,
             "A voxel with too few returns for the filter takes that share of a hit (false: none)");
    a->Visit("clear_only_in_view", &clear_only_in_view, "A miss clears only voxels whose centre is in view (upstream: any voxel crossed)");
    a->Visit("people_mask_max_age_s", &people_mask_max_age_s, Unit::kSeconds, Range(0, 10),
             "Leave pixels in person boxes this recent out of the map; 0 = off (upstream)");
    a->Visit("hold_coasting_movers", &hold_coasting_movers,
             "Returns in a coasting dynamic obstacle's free region are held, neither mapped nor cleared");
    a->Visit("evidence_from_measured_rays", &evidence_from_measured_rays,
             "Free-space evidence only from rays ending on a return or beyond range, not at pixels without depth");
    a->Visit("upstream_ray_counting", &upstream_ray_counting,
             "Free ray ends count a miss of their own and a walk counts one where it stops (upstream)");
    a->Visit("upstream_free_region", &upstream_free_region,
             "Free region top at centre + height + margin, freeing every voxel it touches (upstream)");
    a->Visit("free_sweep_s", &free_sweep_s, Unit::kSeconds, Range(0, 10),
             "Free region: the box swept back along its velocity over this time");
    a->Visit("free_margin_x_m", &free_margin_x_m, Unit::kMeters, Range(0, 10), "Free region around a dynamic box: x margin");
    a->Visit("free_margin_y_m", &free_margin_y_m, Unit::kMeters, Range(0, 10), "Free region around a dynamic box: y margin");
    a->Visit("free_margin_z_m", &free_margin_z_m, Unit::kMeters, Range(0, 10), "Free region around a dynamic box: margin above");
    a->Visit("free_history_frames", &free_history_frames, Unit::kCount, Range(0, 1000), "Past free-region lists kept in force");
  }

  /// Rules: p_min < p_occ <= p_max; with follow_robot, 2 recentre_distance_m < size_x_m and
  /// size_y_m (the camera stays inside the window). The local update box is clipped to the
  /// map, not checked.
  /// @throws pccbf::Error (kConfig) naming the keys and values.
  void Validate() const;
};

}  // namespace pccbf::pipeline
