#include "pipeline/perception/voxel_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "common/error.hpp"
#include "pipeline/perception/voxel_raycast.hpp"

namespace pccbf::pipeline {

VoxelFilterSettings DetectorVoxelFilterSettings(const DetectorConfig& detector, const CameraConfig& camera) {
  VoxelFilterSettings filter;
  filter.range_half_m = detector.range_half_m;
  filter.ground_height_m = detector.ground_height_m;
  filter.voxel_size_m = detector.voxel_size_m;
  filter.min_points = detector.voxel_min_points;
  filter.max_depth_m = camera.max_depth_m;
  filter.representative = detector.voxel_representative;
  filter.range_fraction = detector.voxel_range_fraction;
  return filter;
}

int VoxelCountThreshold(int min_points, double range_fraction, double voxel_m, double distance_m,
                        double samples_per_radian) {
  if (range_fraction <= 0.0 || distance_m <= 0.0) return min_points;
  const double face = voxel_m * samples_per_radian / distance_m;
  const int scaled = static_cast<int>(std::ceil(range_fraction * face * face));
  return std::max(1, std::min(min_points, scaled));
}

FilteredPoints FilterVoxels(const DepthPoints& points, const VoxelFilterSettings& s) {
  PCCBF_DEMAND(s.range_half_m > 0 && s.voxel_size_m > 0 && s.min_points >= 1);
  const int n = static_cast<int>(std::ceil(2.0 * s.range_half_m / s.voxel_size_m - 1e-9));
  // Per voxel: its count while >= 0; once kept, -(slot + 1) into the output. A million cells
  // per frame: one zeroed buffer per thread, and each call resets only the cells it touched.
  thread_local std::vector<std::int32_t> state;
  const std::size_t num_cells = static_cast<std::size_t>(n) * n * n;
  if (state.size() != num_cells) state.assign(num_cells, 0);
  std::vector<std::int32_t> voxel_of(points.size(), -1);
  Eigen::Vector3d lo = points.camera_W - Eigen::Vector3d::Constant(s.range_half_m);
  if (s.representative == VoxelRepresentative::kCentroid) {
    lo = (lo / s.voxel_size_m).array().floor().matrix() * s.voxel_size_m;  // Fixed in W.
  }
  const double inv = 1.0 / s.voxel_size_m;
  FilteredPoints out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points.is_hit[i] || points.depth_m[i] > s.max_depth_m) continue;
    const Eigen::Vector3d& p = points.points_W[i];
    if (p.z() < s.ground_height_m) continue;
    const Eigen::Vector3d q = (p - lo) * inv;
    const int x = FloorToInt(q.x()), y = FloorToInt(q.y()), z = FloorToInt(q.z());
    if (x < 0 || y < 0 || z < 0 || x >= n || y >= n || z >= n) continue;
    const std::int32_t key = (z * n + y) * n + x;
    voxel_of[i] = key;
    std::int32_t& c = state[key];
    if (c < 0) continue;
    const int needed = VoxelCountThreshold(s.min_points, s.range_fraction, s.voxel_size_m,
                                           (p - points.camera_W).norm(), points.samples_per_radian);
    if (++c >= needed) {
      c = -static_cast<std::int32_t>(out.indices.size()) - 1;
      out.indices.push_back(static_cast<int>(i));
      out.points_W.push_back(p);
    }
  }
  if (s.representative == VoxelRepresentative::kCentroid) {
    std::vector<Eigen::Vector3d> sums(out.size(), Eigen::Vector3d::Zero());
    std::vector<int> counts(out.size(), 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (voxel_of[i] < 0 || state[voxel_of[i]] >= 0) continue;
      const std::size_t slot = static_cast<std::size_t>(-state[voxel_of[i]] - 1);
      sums[slot] += points.points_W[i];
      ++counts[slot];
    }
    for (std::size_t k = 0; k < out.size(); ++k) out.points_W[k] = sums[k] / counts[k];
  }
  for (const std::int32_t key : voxel_of) {
    if (key >= 0) state[key] = 0;
  }
  return out;
}

}  // namespace pccbf::pipeline
