#pragma once

/// @file
/// The static occupancy voxel map (paper §III-A, P_static; upstream-algorithms.md §2.2, §3.11).
///
/// A box of cubic voxels in W (z from map.ground_height_m up) stored as flat arrays of
/// log-odds l = log(p / (1 - p)). With map.follow_robot (issue 15) the box is a window that
/// follows the robot: before each frame, when the camera is more than map.recentre_distance_m
/// from the window's centre in x or y, the window moves (in whole voxels) to centre on the
/// camera, and every voxel that leaves it is forgotten: it reads as unknown should it enter
/// the window again. The voxels live in a ring buffer (a voxel's slot is its grid index modulo
/// the window's size), so a move writes only the voxels that leave. Without it the box is fixed,
/// centred on the world origin (upstream). Voxel indices are those of one grid anchored at
/// origin_m() whatever the window, so an index names the same place before and after a move.
/// Per depth frame:
/// 1. Each ray end from the depth projection that lies inside a recent free region of a
///    dynamic obstacle is dropped. A hit below map.ground_height_m is the floor: it becomes a
///    free end (see "Floor" below). An end outside the window is pulled back along its ray to
///    just inside; a ray longer than map.raycast_max_m is cut to it; both make the end free.
/// 2. The end voxel counts a hit (hit ends) and every voxel from the end back to the camera
///    (the camera's voxel excluded) a miss, walked with Amanatides–Woo. A ray whose end voxel
///    already ended another ray this frame is not walked again, and a walk stops at a voxel
///    another ray of this frame has crossed (upstream's shortcut; the remaining voxels to the
///    camera are shared). With map.upstream_ray_counting a free end counts a miss of its own
///    and the voxel where a walk stops takes the walk's miss too, as upstream counts.
/// 3. Once per touched voxel inside the local update box (± map.local_update_*_m around the
///    camera): "hit" if hits >= misses and hits >= the voxel filter's minimum (1 when
///    map.use_voxel_filter is false), "miss" if it has no hits; with fewer hits than the
///    filter asks, no change, or with map.voxel_filter_partial_hits and hits >= misses, that
///    share of a hit (l_hit x hits / minimum: thin and oblique surfaces). Then
///    l <- clamp(l + l_hit or l_miss, l_min, l_max); a miss on an unknown voxel makes it free
///    (l_min); a voxel inside a recent free region is set free. A voxel where a held return
///    of the scan lies (DepthPoints::held_W, above the floor, within map.raycast_max_m, in
///    the window) takes its hits but no miss.
/// States: occupied iff l >= l_occ, free iff l_min <= l < l_occ, unknown iff l < l_min (the
/// initial value is l_min - 0.01); outside the window is occupied.
///
/// Floor: the map box begins at map.ground_height_m above the floor (z = 0 in W). Returns
/// below it are floor (with a real camera's noise, a few centimetres either side of z = 0)
/// and only clear the space their ray crossed, so the floor never becomes an obstacle, while
/// anything that rises above ground_height_m (a 0.15 m step, a chair's legs) is hit. An
/// obstacle lower than ground_height_m is not mapped: choose it just above the floor noise.
///
/// Memory: 16 bytes per voxel, 4 of them the free-space evidence (20 x 20 x 3 m at 0.1 m:
/// 1.2 M voxels, 19 MB; upstream's fixed 40 x 40 x 3 m: 77 MB), 4 per row of x; the voxel
/// arrays are allocated zeroed, so only the pages of voxels ever touched are resident. A run
/// of any length needs no more than that.
/// Move-only; not thread-safe.

#include <Eigen/Core>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <memory>
#include <vector>

#include "pipeline/occupancy_map_config.hpp"
#include "pipeline/perception/depth_projection.hpp"
#include "pipeline/perception/perception_types.hpp"

namespace pccbf::pipeline {

/// Occupancy of one voxel.
enum class VoxelState : std::uint8_t { kUnknown, kFree, kOccupied };

/// Log-odds of a probability: log(p / (1 - p)), p in (0, 1).
double LogOdds(double probability);

/// The free region that keeps a dynamic obstacle out of the static map (upstream §3.11): the
/// smallest box holding the box and its copy moved back by velocity x map.free_sweep_s (where
/// the mover was), grown by map.free_margin_x_m / free_margin_y_m on each side in x and y, from
/// the floor (z = 0) up to the box top plus map.free_margin_z_m. The sweep trusts the tracker's
/// velocity: a wrong one frees static voxels behind the box.
Box3 FreeRegionOfBox(const MovingBox& moving, const OccupancyMapConfig& config);

/// Where a cluster's points land in the map (OccupancyMap::EvidenceOf).
struct MapEvidence {
  int num_points = 0;
  int num_occupied = 0;       ///< In occupied voxels inside the window.
  int num_recently_free = 0;  ///< In voxels not occupied that a ray cleared recently.
  /// In voxels not occupied with an occupied voxel right behind them along the camera's ray
  /// (EvidenceOf's slack_m): as far as depth noise goes, on the mapped surface.
  int num_in_front_of_occupied = 0;
  double OccupiedShare() const { return num_points > 0 ? double(num_occupied) / num_points : 0.0; }
  /// Share on mapped structure: occupied voxels, or just in front of one.
  double StaticShare() const {
    return num_points > 0 ? double(num_occupied + num_in_front_of_occupied) / num_points : 0.0;
  }
  double RecentlyFreeShare() const { return num_points > 0 ? double(num_recently_free) / num_points : 0.0; }
};

/// What one Integrate() call did, for diagnostics and tests.
struct IntegrateSummary {
  bool camera_in_map = false;       ///< False: the camera was outside the map and nothing changed.
  int num_rays = 0;                 ///< Ray ends used.
  int num_dropped_free_region = 0;  ///< Ends dropped inside a recent free region.
  int num_floor_ends = 0;           ///< Hits below the map floor turned into free ends.
  int num_voxels_updated = 0;       ///< Voxels whose log-odds were (re)computed.
};

class OccupancyMap {
 public:
  /// Allocates the map, every voxel unknown. The config must have passed Validate().
  /// @throws pccbf::Error (kConfig) when the map would hold more than 2^31 voxels.
  explicit OccupancyMap(const OccupancyMapConfig& config);

  /// Integrates one projected depth frame (its ray ends and camera centre, in W).
  IntegrateSummary Integrate(const DepthPoints& scan);

  /// Removes dynamic obstacles from the map (upstream §3.11): each box becomes a free region
  /// (FreeRegionOfBox) whose voxels are set free now, and the list stays in force for the next
  /// map.free_history_frames calls of this function (ends inside are dropped, voxels forced free).
  void AddDynamicBoxes(const std::vector<MovingBox>& boxes_W);

  /// Unknown, free or occupied; occupied outside the window.
  VoxelState StateOf(const Eigen::Vector3i& voxel) const;
  VoxelState StateAt(const Eigen::Vector3d& p_W) const { return StateOf(VoxelOf(p_W)); }
  /// Log-odds of a voxel inside the window (demanded).
  float LogOddsOf(const Eigen::Vector3i& voxel) const;
  /// Free-space evidence: how many Integrate() calls ago a ray last cleared the voxel (a miss
  /// applied, 0 for the latest call); -1 when no ray has cleared it since it entered the window,
  /// or it lies outside. Free regions (AddDynamicBoxes) are not rays and leave no evidence, nor,
  /// with map.evidence_from_measured_rays, do the free rays of pixels without depth.
  int FramesSinceCleared(const Eigen::Vector3i& voxel) const;
  /// Counts the points in occupied voxels and in voxels not occupied whose FramesSinceCleared
  /// is in [0, max_age_frames]. Points outside the window count in neither. With slack_m > 0,
  /// a point in a voxel not occupied also counts in num_in_front_of_occupied when its ray from
  /// camera_W meets an occupied voxel within slack_m beyond it (sampled at most a voxel apart).
  MapEvidence EvidenceOf(const std::vector<Eigen::Vector3d>& points_W, int max_age_frames,
                         const Eigen::Vector3d& camera_W = Eigen::Vector3d::Zero(), double slack_m = 0.0) const;

  /// Centres of all occupied voxels in the window, in index order.
  std::vector<Eigen::Vector3d> OccupiedCentres() const;
  /// Same, restricted to voxels whose centre lies in [min_m, max_m].
  std::vector<Eigen::Vector3d> OccupiedCentresIn(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) const;

  Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d CentreOf(const Eigen::Vector3i& voxel) const;
  /// True when the voxel is inside the window.
  bool Contains(const Eigen::Vector3i& voxel) const {
    const Eigen::Vector3i offset = voxel - window_min_;
    return (offset.array() >= 0).all() && (offset.array() < dims_.array()).all();
  }
  /// The grid's anchor: the corner of voxel (0, 0, 0), and of the window before it first moves.
  const Eigen::Vector3d& origin_m() const { return origin_m_; }
  /// The window's size in voxels, and the index of its lowest voxel.
  const Eigen::Vector3i& num_voxels() const { return dims_; }
  const Eigen::Vector3i& window_min_voxel() const { return window_min_; }
  double resolution_m() const { return config_.resolution_m; }
  const OccupancyMapConfig& config() const { return config_; }
  /// The recent free regions, newest first.
  const std::deque<std::vector<Box3>>& free_regions() const { return free_history_; }

 private:
  // The ring-buffer slot of a voxel inside the window: its index modulo the window's size,
  // found from its offset in the window and the window corner's own slot.
  std::int64_t IndexOf(const Eigen::Vector3i& v) const {
    int x = v.x() - window_min_.x() + window_slot_.x();
    int y = v.y() - window_min_.y() + window_slot_.y();
    if (x >= dims_.x()) x -= dims_.x();
    if (y >= dims_.y()) y -= dims_.y();
    return (static_cast<std::int64_t>(v.z() - window_min_.z()) * dims_.y() + y) * dims_.x() + x;
  }
  // Moves the window onto the camera when it has strayed (map.follow_robot).
  void FollowCamera(const Eigen::Vector3i& camera_voxel);
  // Forgets the window's voxels with index in [lo, hi) (both inside the window's bounds).
  void ForgetVoxels(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi);
  bool InFreeRegion(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3i ClampedVoxelOf(const Eigen::Vector3d& p_W) const;
  // The window's highest voxel, and `voxel` moved to the nearest voxel of the window.
  Eigen::Vector3i WindowMax() const { return window_min_ + dims_ - Eigen::Vector3i::Ones(); }
  Eigen::Vector3i ClampToWindow(const Eigen::Vector3i& voxel) const {
    return voxel.cwiseMax(window_min_).cwiseMin(WindowMax());
  }
  // The slot in touched_ of the voxel at `index` this frame, added on its first touch.
  std::uint32_t Touch(std::int64_t index, const Eigen::Vector3i& voxel) {
    const Voxel& v = voxels_[index];
    return v.frame == frame_ ? v.slot : AddTouched(index, voxel);
  }
  std::uint32_t AddTouched(std::int64_t index, const Eigen::Vector3i& voxel);
  // Every log-odds write goes here, to keep occupied_in_row_ true.
  void StoreLogOdds(std::int64_t index, float l);
  void SetFreeInBox(const Box3& region);

  OccupancyMapConfig config_;
  Eigen::Vector3d origin_m_;
  Eigen::Vector3i dims_;
  float l_hit_, l_miss_, l_min_, l_max_, l_occ_, l_unknown_;
  // A voxel's log-odds with this frame's bookkeeping beside it, so that a ray's visit is one
  // cache line: frame == frame_ means the voxel was touched this frame, at touched_[slot].
  // The log-odds is kept as its bits XOR those of the unknown value, so that zeroed memory is
  // an unknown voxel: the array comes from calloc, and pages no ray reaches are never written.
  struct Voxel {
    std::uint32_t log_odds_key;
    std::uint32_t frame;
    std::uint32_t slot;
  };
  struct FreeMemory {
    void operator()(void* memory) const { std::free(memory); }
  };
  float LogOddsAt(std::int64_t index) const;
  int FramesSinceClearedAt(std::int64_t index) const;  // FramesSinceCleared of a voxel in the window.
  std::unique_ptr<Voxel[], FreeMemory> voxels_;
  // Per voxel, the frame_ of the latest miss applied (0: none): free-space evidence. Apart from
  // voxels_, whose cache lines every ray walk reads, as only misses and EvidenceOf need it.
  std::unique_ptr<std::uint32_t[], FreeMemory> cleared_frames_;
  std::size_t voxel_count_ = 0;
  std::uint32_t unknown_bits_ = 0;
  // Occupied voxels per row of x (index z * ny + y): OccupiedCentresIn() passes over empty rows.
  std::vector<std::int32_t> occupied_in_row_;
  std::uint32_t frame_ = 0;
  struct Touched {
    std::int64_t index;
    Eigen::Vector3i voxel;
    std::uint16_t hits;
    std::uint16_t misses;
    bool ended;    // A ray of this frame ended here.
    bool crossed;  // A ray of this frame was walked through here.
    bool crossed_measured;  // ... a ray whose end was measured (DepthPoints::is_assumed_free).
    bool held;     // A held return of this frame lies here: hits count, misses do not.
  };
  std::vector<Touched> touched_;
  std::deque<std::vector<Box3>> free_history_;
  // Bounds of all of free_history_'s regions (empty: lo > hi), to pass over most points fast.
  Eigen::Vector3d free_lo_ = Eigen::Vector3d::Constant(1.0), free_hi_ = Eigen::Vector3d::Constant(-1.0);
  Eigen::Vector3i window_min_ = Eigen::Vector3i::Zero();   // Index of the window's lowest voxel.
  Eigen::Vector3i window_slot_ = Eigen::Vector3i::Zero();  // Its slot: window_min_ mod dims_.
  // Inclusive voxel bounds of all updates still in the window.
  Eigen::Vector3i explored_min_, explored_max_;
};

}  // namespace pccbf::pipeline
