#pragma once

/// @file
/// The detector's voxel filter (the paper's filter of [Leveraging]; upstream-algorithms.md
/// §3.2): thins the projected depth points to at most one representative per voxel, and only
/// for voxels that collected enough points, which removes isolated noise.
///
/// Voxels of edge voxel_size_m tile the cube of half-size range_half_m around the camera.
/// A point is considered if it lies in the cube, at or above ground_height_m, with depth at most
/// max_depth_m; the point that brings its voxel's count to exactly min_points is emitted.
/// The result depends on point order (the projection's row-major order), as upstream.

#include <vector>

#include "pipeline/perception/depth_projection.hpp"

namespace pccbf::pipeline {

/// Settings of the voxel filter (detector.* keys and camera.max_depth_m).
struct VoxelFilterSettings {
  double range_half_m = 5.0;     ///< Half-size of the cube around the camera, m (> 0).
  double ground_height_m = 0.1;  ///< Points below this z in W are floor, m.
  double voxel_size_m = 0.1;     ///< Voxel edge, m (> 0).
  int min_points = 15;           ///< Points a voxel needs to emit one, >= 1.
  double max_depth_m = 5.0;      ///< Points deeper than this are ignored, m.
};

/// Indices into `points` of the emitted points, in input order. Free ray ends are ignored.
std::vector<int> VoxelFilterIndices(const DepthPoints& points, const VoxelFilterSettings& settings);

}  // namespace pccbf::pipeline
