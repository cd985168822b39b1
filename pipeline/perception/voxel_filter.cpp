#include "pipeline/perception/voxel_filter.hpp"

#include <cmath>
#include <cstdint>

#include "common/error.hpp"

namespace pccbf::pipeline {

std::vector<int> VoxelFilterIndices(const DepthPoints& points, const VoxelFilterSettings& s) {
  PCCBF_DEMAND(s.range_half_m > 0 && s.voxel_size_m > 0 && s.min_points >= 1);
  const int n = static_cast<int>(std::ceil(2.0 * s.range_half_m / s.voxel_size_m - 1e-9));
  std::vector<std::uint16_t> counts(static_cast<std::size_t>(n) * n * n, 0);
  const Eigen::Vector3d lo = points.camera_W - Eigen::Vector3d::Constant(s.range_half_m);
  const double inv = 1.0 / s.voxel_size_m;
  std::vector<int> emitted;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points.is_hit[i] || points.depth_m[i] > s.max_depth_m) continue;
    const Eigen::Vector3d& p = points.points_W[i];
    if (p.z() < s.ground_height_m) continue;
    const Eigen::Vector3d q = (p - lo) * inv;
    const int x = static_cast<int>(std::floor(q.x()));
    const int y = static_cast<int>(std::floor(q.y()));
    const int z = static_cast<int>(std::floor(q.z()));
    if (x < 0 || y < 0 || z < 0 || x >= n || y >= n || z >= n) continue;
    std::uint16_t& c = counts[(static_cast<std::size_t>(z) * n + y) * n + x];
    if (c < 65535) ++c;
    if (c == s.min_points) emitted.push_back(static_cast<int>(i));
  }
  return emitted;
}

}  // namespace pccbf::pipeline
