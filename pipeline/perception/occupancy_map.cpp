#include "pipeline/perception/occupancy_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "common/error.hpp"
#include "pipeline/perception/voxel_filter.hpp"
#include "pipeline/perception/voxel_raycast.hpp"

namespace pccbf::pipeline {
namespace {

// The ring-buffer slot of grid index `index` along an axis of `size` slots.
int SlotOf(int index, int size) { return ((index % size) + size) % size; }

// Adds one to a frame's hit or miss count, saturating.
void CountUp(std::uint16_t* count) {
  if (*count < std::numeric_limits<std::uint16_t>::max()) ++*count;
}

}  // namespace

double LogOdds(double probability) { return std::log(probability / (1.0 - probability)); }

Box3 FreeRegionOfBox(const MovingBox& moving, const OccupancyMapConfig& config) {
  const Box3& box = moving.box;
  Eigen::Vector3d back = Eigen::Vector3d::Zero();
  back.head<2>() = -config.free_sweep_s * moving.velocity_mps;
  const Eigen::Vector3d margin(config.free_margin_x_m, config.free_margin_y_m, 0.0);
  const Eigen::Vector3d lo = box.min_m().cwiseMin(box.min_m() + back) - margin;
  // Upstream measures the top from the box's centre with the box's full height.
  const double over_cover_m = config.upstream_free_region ? 0.5 * (box.max_m().z() - box.min_m().z()) : 0.0;
  const Eigen::Vector3d hi = box.max_m().cwiseMax(box.max_m() + back) + margin +
                             Eigen::Vector3d(0.0, 0.0, config.free_margin_z_m + over_cover_m);
  return BoxFromCorners({lo.x(), lo.y(), std::min(0.0, lo.z())}, hi);
}

OccupancyMap::OccupancyMap(const OccupancyMapConfig& config) : config_(config) {
  const double res = config.resolution_m;
  dims_ = Eigen::Vector3i(static_cast<int>(std::ceil(config.size_x_m / res - 1e-9)),
                          static_cast<int>(std::ceil(config.size_y_m / res - 1e-9)),
                          static_cast<int>(std::ceil(config.size_z_m / res - 1e-9)));
  const double count = double(dims_.x()) * dims_.y() * dims_.z();
  PCCBF_THROW_UNLESS(count <= double(std::numeric_limits<std::int32_t>::max()), kConfig,
                     "map.size_*_m / map.resolution_m: the map would hold " + std::to_string(count) +
                         " voxels; at most 2^31 are allowed");
  // A window's grid is anchored at the world origin, whatever its size; a fixed box's at its
  // own corner (upstream's arithmetic).
  if (config.follow_robot) {
    origin_m_ = Eigen::Vector3d(0.0, 0.0, config.ground_height_m);
    window_min_ = Eigen::Vector3i(-dims_.x() / 2, -dims_.y() / 2, 0);
    window_slot_ = Eigen::Vector3i(SlotOf(window_min_.x(), dims_.x()), SlotOf(window_min_.y(), dims_.y()), 0);
  } else {
    origin_m_ = Eigen::Vector3d(-0.5 * dims_.x() * res, -0.5 * dims_.y() * res, config.ground_height_m);
  }
  l_hit_ = static_cast<float>(LogOdds(config.p_hit));
  l_miss_ = static_cast<float>(LogOdds(config.p_miss));
  l_min_ = static_cast<float>(LogOdds(config.p_min));
  l_max_ = static_cast<float>(LogOdds(config.p_max));
  l_occ_ = static_cast<float>(LogOdds(config.p_occ));
  l_unknown_ = l_min_ - 0.01f;
  const std::size_t n = static_cast<std::size_t>(count);
  std::memcpy(&unknown_bits_, &l_unknown_, sizeof unknown_bits_);
  voxel_count_ = n;
  voxels_.reset(static_cast<Voxel*>(std::calloc(n, sizeof(Voxel))));
  cleared_frames_.reset(static_cast<std::uint32_t*>(std::calloc(n, sizeof(std::uint32_t))));
  PCCBF_THROW_UNLESS(voxels_ != nullptr && cleared_frames_ != nullptr, kConfig,
                     "map.size_*_m / map.resolution_m: cannot allocate " +
                         std::to_string(n * (sizeof(Voxel) + sizeof(std::uint32_t))) + " bytes for the map");
  occupied_in_row_.assign(static_cast<std::size_t>(dims_.y()) * dims_.z(), 0);
  explored_min_ = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  explored_max_ = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
}

void OccupancyMap::FollowCamera(const Eigen::Vector3i& camera_voxel) {
  const int recentre = static_cast<int>(std::floor(config_.recentre_distance_m / config_.resolution_m));
  for (int axis = 0; axis < 2; ++axis) {
    const int size = dims_[axis];
    const int old_min = window_min_[axis];
    const int new_min = camera_voxel[axis] - size / 2;
    if (std::abs(camera_voxel[axis] - (old_min + size / 2)) <= recentre) continue;
    // The slab of the old window that the new one leaves out, across the other axes' extent.
    Eigen::Vector3i lo = window_min_, hi = window_min_ + dims_;
    lo[axis] = new_min > old_min ? old_min : std::max(old_min, new_min + size);
    hi[axis] = new_min > old_min ? std::min(old_min + size, new_min) : old_min + size;
    ForgetVoxels(lo, hi);
    window_min_[axis] = new_min;
    window_slot_[axis] = SlotOf(new_min, size);
  }
  explored_min_ = explored_min_.cwiseMax(window_min_);
  explored_max_ = explored_max_.cwiseMin(WindowMax());
}

void OccupancyMap::ForgetVoxels(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
  for (int z = lo.z(); z < hi.z(); ++z)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int x = lo.x(); x < hi.x(); ++x) {
        const std::int64_t index = IndexOf({x, y, z});
        const Voxel& voxel = voxels_[index];
        // Voxels never touched are left alone, so that their pages stay unallocated.
        if (voxel.log_odds_key == 0 && voxel.frame == 0) continue;
        StoreLogOdds(index, l_unknown_);
        voxels_[index] = Voxel{};
        if (cleared_frames_[index] != 0) cleared_frames_[index] = 0;
      }
}

Eigen::Vector3i OccupancyMap::VoxelOf(const Eigen::Vector3d& p_W) const {
  return pipeline::VoxelOf(p_W, origin_m_, config_.resolution_m);
}

Eigen::Vector3i OccupancyMap::ClampedVoxelOf(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d lo = origin_m_ + window_min_.cast<double>() * config_.resolution_m;
  const Eigen::Vector3d hi = lo + dims_.cast<double>() * config_.resolution_m;
  const Eigen::Vector3i v = VoxelOf(p_W.cwiseMax(lo).cwiseMin(hi));
  return ClampToWindow(v);
}

Eigen::Vector3d OccupancyMap::CentreOf(const Eigen::Vector3i& voxel) const {
  return origin_m_ + (voxel.cast<double>().array() + 0.5).matrix() * config_.resolution_m;
}

VoxelState OccupancyMap::StateOf(const Eigen::Vector3i& voxel) const {
  if (!Contains(voxel)) return VoxelState::kOccupied;
  const float l = LogOddsAt(IndexOf(voxel));
  if (l >= l_occ_) return VoxelState::kOccupied;
  if (l >= l_min_) return VoxelState::kFree;
  return VoxelState::kUnknown;
}

float OccupancyMap::LogOddsOf(const Eigen::Vector3i& voxel) const {
  PCCBF_DEMAND(Contains(voxel));
  return LogOddsAt(IndexOf(voxel));
}

int OccupancyMap::FramesSinceClearedAt(std::int64_t index) const {
  const std::uint32_t cleared = cleared_frames_[index];
  return cleared == 0 ? -1 : static_cast<int>(frame_ - cleared);
}

int OccupancyMap::FramesSinceCleared(const Eigen::Vector3i& voxel) const {
  return Contains(voxel) ? FramesSinceClearedAt(IndexOf(voxel)) : -1;
}

MapEvidence OccupancyMap::EvidenceOf(const std::vector<Eigen::Vector3d>& points_W, int max_age_frames,
                                     const Eigen::Vector3d& camera_W, double slack_m) const {
  MapEvidence evidence;
  evidence.num_points = static_cast<int>(points_W.size());
  // Samples at most a voxel apart up to slack_m: num_steps of slack_m / num_steps.
  const int num_steps = slack_m > 0.0 ? static_cast<int>(std::ceil(slack_m / config_.resolution_m - 1e-9)) : 0;
  for (const Eigen::Vector3d& p : points_W) {
    const Eigen::Vector3i voxel = VoxelOf(p);
    if (!Contains(voxel)) continue;
    const std::int64_t index = IndexOf(voxel);
    if (LogOddsAt(index) >= l_occ_) {
      ++evidence.num_occupied;
      continue;
    }
    const int age = FramesSinceClearedAt(index);
    if (age >= 0 && age <= max_age_frames) ++evidence.num_recently_free;
    if (num_steps == 0) continue;
    const Eigen::Vector3d step = (slack_m / num_steps) * (p - camera_W).normalized();
    for (int k = 1; k <= num_steps; ++k) {
      const Eigen::Vector3i behind = VoxelOf(p + k * step);
      if (Contains(behind) && LogOddsAt(IndexOf(behind)) >= l_occ_) {
        ++evidence.num_in_front_of_occupied;
        break;
      }
    }
  }
  return evidence;
}

bool OccupancyMap::InFreeRegion(const Eigen::Vector3d& p_W) const {
  if ((p_W.array() < free_lo_.array()).any() || (p_W.array() > free_hi_.array()).any()) return false;
  for (const auto& regions : free_history_) {
    for (const Box3& region : regions) {
      if (region.Contains(p_W)) return true;
    }
  }
  return false;
}

float OccupancyMap::LogOddsAt(std::int64_t index) const {
  const std::uint32_t bits = voxels_[index].log_odds_key ^ unknown_bits_;
  float l;
  std::memcpy(&l, &bits, sizeof l);
  return l;
}

void OccupancyMap::StoreLogOdds(std::int64_t index, float l) {
  const bool was_occupied = LogOddsAt(index) >= l_occ_, occupied = l >= l_occ_;
  std::uint32_t bits;
  std::memcpy(&bits, &l, sizeof bits);
  voxels_[index].log_odds_key = bits ^ unknown_bits_;
  if (was_occupied != occupied) occupied_in_row_[index / dims_.x()] += occupied ? 1 : -1;
}

std::uint32_t OccupancyMap::AddTouched(std::int64_t index, const Eigen::Vector3i& voxel) {
  Voxel& v = voxels_[index];
  v.frame = frame_;
  v.slot = static_cast<std::uint32_t>(touched_.size());
  touched_.push_back({index, voxel, 0, 0, false, false, false, false});
  return v.slot;
}

namespace {

// Shortens the segment cam -> *end so that *end lies inside the box [lo, hi] (cam is inside).
// Returns true if it had to.
bool ClipToBox(const Eigen::Vector3d& cam, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Eigen::Vector3d* end) {
  const Eigen::Vector3d d = *end - cam;
  double t = 1.0;
  for (int k = 0; k < 3; ++k) {
    if ((*end)[k] < lo[k] && d[k] < 0) t = std::min(t, (lo[k] - cam[k]) / d[k]);
    if ((*end)[k] > hi[k] && d[k] > 0) t = std::min(t, (hi[k] - cam[k]) / d[k]);
  }
  if (t >= 1.0) return false;
  *end = cam + std::max(t, 0.0) * d;
  return true;
}

}  // namespace

IntegrateSummary OccupancyMap::Integrate(const DepthPoints& scan) {
  IntegrateSummary summary;
  const Eigen::Vector3d& cam = scan.camera_W;
  const Eigen::Vector3i cam_voxel = VoxelOf(cam);
  if (config_.follow_robot) FollowCamera(cam_voxel);
  if (!Contains(cam_voxel)) return summary;
  summary.camera_in_map = true;
  ++frame_;
  if (frame_ == 0) {  // The counter wrapped: forget old frame marks.
    for (std::size_t i = 0; i < voxel_count_; ++i) voxels_[i].frame = cleared_frames_[i] = 0;
    frame_ = 1;
  }
  touched_.clear();
  const double res = config_.resolution_m;
  // A hair inside the box so the clipped end's voxel is inside the map.
  const double inset = 1e-6 * res;
  const Eigen::Vector3d window_lo = origin_m_ + window_min_.cast<double>() * res;
  const Eigen::Vector3d lo = window_lo + Eigen::Vector3d::Constant(inset);
  const Eigen::Vector3d hi = window_lo + dims_.cast<double>() * res - Eigen::Vector3d::Constant(inset);
  const double max_len = config_.raycast_max_m;
  const bool upstream_counting = config_.upstream_ray_counting;
  const bool measured_only = config_.evidence_from_measured_rays;
  for (const Eigen::Vector3d& held : scan.held_W) {
    const Eigen::Vector3i v = VoxelOf(held);
    if (held.z() < config_.ground_height_m || (held - cam).norm() > max_len || !Contains(v)) continue;
    touched_[Touch(IndexOf(v), v)].held = true;
  }
  for (std::size_t i = 0; i < scan.size(); ++i) {
    Eigen::Vector3d end = scan.points_W[i];
    bool hit = scan.is_hit[i] != 0;
    const bool measured = scan.is_assumed_free.empty() || scan.is_assumed_free[i] == 0;
    if (!free_history_.empty() && InFreeRegion(end)) {
      ++summary.num_dropped_free_region;
      continue;
    }
    if (hit && end.z() < config_.ground_height_m) {
      hit = false;
      ++summary.num_floor_ends;
    }
    if (ClipToBox(cam, lo, hi, &end)) hit = false;
    const double len = (end - cam).norm();
    if (len > max_len) {
      end = cam + (end - cam) * (max_len / len);
      hit = false;
    }
    ++summary.num_rays;
    // Clipped, the end lies in the window but for round-off, which the clamp takes back.
    const Eigen::Vector3i end_voxel = ClampToWindow(VoxelOf(end));
    const std::uint32_t end_slot = Touch(IndexOf(end_voxel), end_voxel);
    if (hit) {
      CountUp(&touched_[end_slot].hits);
    } else if (upstream_counting) {
      CountUp(&touched_[end_slot].misses);
    }
    if (touched_[end_slot].ended) continue;
    touched_[end_slot].ended = true;
    bool first = true;
    // Past where a walk stops counting, a measured ray only marks the voxels that assumed-free
    // rays alone had crossed, so that the miss counts stay those of the walks.
    bool marking = false;
    ForEachVoxelOnSegment(end, cam, origin_m_, res, [&](const Eigen::Vector3i& v) {
      if (v == cam_voxel || !Contains(v)) return false;
      const std::int64_t index = IndexOf(v);
      if (marking) {
        if (voxels_[index].frame != frame_) return false;
        Touched& t = touched_[voxels_[index].slot];
        if (!t.crossed || t.crossed_measured) return false;
        t.crossed_measured = true;
        return true;
      }
      Touched& t = touched_[Touch(index, v)];
      bool stop = false;
      if (upstream_counting) {
        CountUp(&t.misses);
        stop = t.crossed;
      } else if (!first && t.crossed) {
        stop = true;
      } else {
        CountUp(&t.misses);
      }
      first = false;
      if (stop) {
        if (!measured || !measured_only || t.crossed_measured) return false;
        t.crossed_measured = true;
        marking = true;
        return true;
      }
      t.crossed = true;
      t.crossed_measured = t.crossed_measured || measured;
      return true;
    });
  }
  // Log-odds update of the touched voxels inside the local update box.
  const Eigen::Vector3d half(config_.local_update_x_m, config_.local_update_y_m, config_.local_update_z_m);
  const Eigen::Vector3d box_lo = cam - half, box_hi = cam + half;
  // The returns a voxel at c needs this frame (the voxel filter); asked only of voxels hit.
  const auto min_hits_at = [&](const Eigen::Vector3d& c) {
    if (!config_.use_voxel_filter) return 1;
    return VoxelCountThreshold(config_.voxel_filter_min_points, config_.voxel_filter_range_fraction, res,
                               (c - cam).norm(), scan.samples_per_radian);
  };
  const double near_margin_m = 0.5 * std::sqrt(3.0) * res;  // A voxel's half diagonal.
  const float l_confirmed = l_occ_ + l_hit_;
  for (const Touched& t : touched_) {
    const Eigen::Vector3d c = CentreOf(t.voxel);
    if ((c.array() < box_lo.array()).any() || (c.array() > box_hi.array()).any()) continue;
    float l = LogOddsAt(t.index);
    const bool has_hits = t.hits > 0;
    if (!free_history_.empty() && InFreeRegion(c)) {
      l = l_min_;
    } else if (const int min_hits = has_hits ? min_hits_at(c) : 0; has_hits && t.hits < min_hits) {
      // Too few returns to trust either way (the voxel filter), or as a share of a hit.
      if (!config_.voxel_filter_partial_hits || t.hits < t.misses) continue;
      if (l < l_max_)
        l = std::clamp(l + l_hit_ * static_cast<float>(t.hits) / static_cast<float>(min_hits), l_min_, l_max_);
    } else if (has_hits && t.hits >= t.misses) {
      if (l < l_max_) l = std::clamp(l + l_hit_, l_min_, l_max_);
    } else if (t.held) {
      continue;  // What the people mask hides may stand here: the rays beside it cannot tell.
    } else if (config_.clear_only_in_view && !scan.view.Contains(c, -scan.view.min_depth_m)) {
      continue;  // Cut by the edge of the view: the ray may have passed beside what the voxel holds.
    } else if (config_.clear_only_in_view && l >= l_confirmed && !scan.view.Contains(c, near_margin_m)) {
      // Partly nearer than the camera sees, what the voxel holds could not have returned the ray
      // that passed beside it. Kept only when hit more than once: a voxel a single noisy frame
      // made occupied (stereo mismatches by the floor) would stay behind the robot for good.
      continue;
    } else {
      // A miss on an unknown voxel makes it free.
      l = l < l_min_ ? l_min_ : std::max(l_min_, l + l_miss_);
      if (t.crossed_measured || !measured_only) cleared_frames_[t.index] = frame_;
    }
    StoreLogOdds(t.index, l);
    ++summary.num_voxels_updated;
    explored_min_ = explored_min_.cwiseMin(t.voxel);
    explored_max_ = explored_max_.cwiseMax(t.voxel);
  }
  return summary;
}

void OccupancyMap::SetFreeInBox(const Box3& region) {
  const Eigen::Vector3i lo = ClampedVoxelOf(region.min_m());
  const Eigen::Vector3i hi = ClampedVoxelOf(region.max_m());
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i v(x, y, z);
        if (config_.upstream_free_region || region.Contains(CentreOf(v))) StoreLogOdds(IndexOf(v), l_min_);
      }
}

void OccupancyMap::AddDynamicBoxes(const std::vector<MovingBox>& boxes_W) {
  std::vector<Box3> regions;
  regions.reserve(boxes_W.size());
  for (const MovingBox& mover : boxes_W) {
    regions.push_back(FreeRegionOfBox(mover, config_));
    SetFreeInBox(regions.back());
  }
  if (config_.free_history_frames <= 0) return;
  free_history_.push_front(std::move(regions));
  while (static_cast<int>(free_history_.size()) > config_.free_history_frames) {
    free_history_.pop_back();
  }
  // The bounds of every region, a hair wider than the boxes so that no point a box contains
  // (by its own rounding) falls outside them.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kPad_m = 1e-9;
  free_lo_ = Eigen::Vector3d::Constant(kInf);
  free_hi_ = Eigen::Vector3d::Constant(-kInf);
  for (const auto& frame_regions : free_history_) {
    for (const Box3& region : frame_regions) {
      free_lo_ = free_lo_.cwiseMin(region.min_m() - Eigen::Vector3d::Constant(kPad_m));
      free_hi_ = free_hi_.cwiseMax(region.max_m() + Eigen::Vector3d::Constant(kPad_m));
    }
  }
}

std::vector<Eigen::Vector3d> OccupancyMap::OccupiedCentresIn(const Eigen::Vector3d& min_m,
                                                             const Eigen::Vector3d& max_m) const {
  std::vector<Eigen::Vector3d> centres;
  const Eigen::Vector3i lo = explored_min_.cwiseMax(ClampedVoxelOf(min_m));
  const Eigen::Vector3i hi = explored_max_.cwiseMin(ClampedVoxelOf(max_m));
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y) {
      if (occupied_in_row_[IndexOf({window_min_.x(), y, z}) / dims_.x()] == 0) continue;
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i v(x, y, z);
        if (LogOddsAt(IndexOf(v)) < l_occ_) continue;
        const Eigen::Vector3d c = CentreOf(v);
        if ((c.array() >= min_m.array()).all() && (c.array() <= max_m.array()).all()) {
          centres.push_back(c);
        }
      }
    }
  return centres;
}

std::vector<Eigen::Vector3d> OccupancyMap::OccupiedCentres() const {
  constexpr double kBig = std::numeric_limits<double>::max();
  return OccupiedCentresIn(Eigen::Vector3d::Constant(-kBig), Eigen::Vector3d::Constant(kBig));
}

}  // namespace pccbf::pipeline
