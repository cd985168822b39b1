#pragma once

/// @file
/// Amanatides–Woo voxel traversal ("A fast voxel traversal algorithm", 1987): every voxel a
/// straight segment passes through, in order, on a grid of cubic voxels of edge
/// `resolution_m` whose voxel (0, 0, 0) has its lower corner at `origin_m`.

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace pccbf::pipeline {

/// floor(x) as an int, for x within int's range: the value of std::floor without its library
/// call (x86-64's baseline instruction set has no floor; this runs per voxel of every ray).
inline int FloorToInt(double x) {
  const int toward_zero = static_cast<int>(x);
  return toward_zero - (x < static_cast<double>(toward_zero) ? 1 : 0);
}

/// The voxel holding point p: floor((p - origin) / resolution) per axis.
inline Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p, const Eigen::Vector3d& origin_m,
                               double resolution_m) {
  const Eigen::Vector3d q = (p - origin_m) / resolution_m;
  return {FloorToInt(q.x()), FloorToInt(q.y()), FloorToInt(q.z())};
}

/// Calls visit(voxel) for each voxel the segment from `from` to `to` crosses, starting with
/// the voxel of `from` and ending with the voxel of `to` (both included). `visit` returns
/// false to stop the walk early. Voxels are face neighbours of each other (6-connected).
template <typename Visit>
void ForEachVoxelOnSegment(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                           const Eigen::Vector3d& origin_m, double resolution_m, Visit&& visit) {
  const Eigen::Vector3d a = (from - origin_m) / resolution_m;
  const Eigen::Vector3d b = (to - origin_m) / resolution_m;
  Eigen::Vector3i voxel(FloorToInt(a.x()), FloorToInt(a.y()), FloorToInt(a.z()));
  const Eigen::Vector3i last(FloorToInt(b.x()), FloorToInt(b.y()), FloorToInt(b.z()));
  const Eigen::Vector3d dir = b - a;
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (dir[k] > 0) {
      step[k] = 1;
      t_delta[k] = 1.0 / dir[k];
      t_max[k] = (voxel[k] + 1.0 - a[k]) * t_delta[k];
    } else if (dir[k] < 0) {
      step[k] = -1;
      t_delta[k] = -1.0 / dir[k];
      t_max[k] = (a[k] - voxel[k]) * t_delta[k];
    } else {
      step[k] = 0;
      t_delta[k] = kInf;
      t_max[k] = kInf;
    }
  }
  // At most the Manhattan distance between the two voxels, which bounds float round-off.
  const int max_steps = (last - voxel).cwiseAbs().sum();
  if (!visit(voxel)) return;
  for (int n = 0; n < max_steps; ++n) {
    int k = 0;
    if (t_max[1] < t_max[k]) k = 1;
    if (t_max[2] < t_max[k]) k = 2;
    voxel[k] += step[k];
    t_max[k] += t_delta[k];
    if (!visit(voxel)) return;
  }
}

/// The voxels on a segment as a list (ForEachVoxelOnSegment collected), for tests and tools.
inline std::vector<Eigen::Vector3i> VoxelsOnSegment(const Eigen::Vector3d& from,
                                                    const Eigen::Vector3d& to,
                                                    const Eigen::Vector3d& origin_m,
                                                    double resolution_m) {
  std::vector<Eigen::Vector3i> voxels;
  ForEachVoxelOnSegment(from, to, origin_m, resolution_m, [&](const Eigen::Vector3i& v) {
    voxels.push_back(v);
    return true;
  });
  return voxels;
}

}  // namespace pccbf::pipeline
