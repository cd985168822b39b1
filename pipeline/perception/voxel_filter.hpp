#pragma once

/// @file
/// The detector's voxel filter (the paper's filter of [Leveraging]; upstream-algorithms.md
/// §3.2): thins the projected depth points to at most one representative per voxel, and only
/// for voxels that collected enough points, which removes isolated noise.
///
/// Voxels of edge voxel_size_m tile the cube of half-size range_half_m around the camera.
/// A point is considered if it lies in the cube, at or above ground_height_m, with depth at most
/// max_depth_m. A voxel is kept once its count reaches VoxelCountThreshold; voxels are listed
/// in the order they reach it (the projection's row-major order), as upstream. With the
/// centroid representative the grid is aligned to W instead of the camera (see
/// VoxelRepresentative).

#include <vector>

#include <Eigen/Core>

#include "pipeline/camera_config.hpp"
#include "pipeline/detector_config.hpp"
#include "pipeline/perception/depth_projection.hpp"

namespace pccbf::pipeline {

/// Settings of the voxel filter (detector.* keys and camera.max_depth_m).
struct VoxelFilterSettings {
  double range_half_m = 5.0;     ///< Half-size of the cube around the camera, m (> 0).
  double ground_height_m = 0.1;  ///< Points below this z in W are floor, m.
  double voxel_size_m = 0.1;     ///< Voxel edge, m (> 0).
  int min_points = 15;           ///< Points a voxel needs to be kept, >= 1.
  double max_depth_m = 5.0;      ///< Points deeper than this are ignored, m.
  VoxelRepresentative representative = VoxelRepresentative::kFillingPoint;
  /// Range-normalised count, [0, 1]; 0 = min_points everywhere (upstream). See VoxelCountThreshold.
  double range_fraction = 0.0;
};

/// The detector's settings: detector.* and camera.max_depth_m.
VoxelFilterSettings DetectorVoxelFilterSettings(const DetectorConfig& detector, const CameraConfig& camera);

/// The points a voxel of edge `voxel_m` at `distance_m` from the camera needs to count as a
/// surface: min_points, or, where a face of it squarely in view gives fewer than that, the
/// fraction `range_fraction` of what such a face gives; never below 1. A fixed count alone
/// would act as a range cut (15 points per 0.1 m voxel end at about 3.4 m for fx 264, skip 2)
/// rather than a noise filter; isolated noise gives a voxel 1 or 2 points at any range.
int VoxelCountThreshold(int min_points, double range_fraction, double voxel_m, double distance_m,
                        double samples_per_radian);

/// The kept voxels, one entry each, in the order they reached min_points.
struct FilteredPoints {
  std::vector<int> indices;               ///< Into the input: the point that filled the voxel.
  std::vector<Eigen::Vector3d> points_W;  ///< The voxel's representative, in W.

  std::size_t size() const { return indices.size(); }
};

/// Filters `points`; free ray ends are ignored.
FilteredPoints FilterVoxels(const DepthPoints& points, const VoxelFilterSettings& settings);

}  // namespace pccbf::pipeline
