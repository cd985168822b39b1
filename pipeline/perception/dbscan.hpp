#pragma once

/// @file
/// DBSCAN clustering of 3-D points (Ester et al. 1996), with grid neighbour queries.
///
/// A point is a core point if at least `min_points` points (itself included) lie strictly
/// within `radius_m` of it. Clusters grow from core points; a non-core point within reach of a core
/// point joins its cluster (border point); the rest is noise. Points are visited in index
/// order, so the result is deterministic. Cost O(n log n) for bounded density.
///
/// The profiles differ only in the radius: `paper` takes the radius as a true distance;
/// upstream compared its epsilon with the *squared* distance, so upstream's eps 0.1 is a
/// radius of sqrt(0.1) = 0.316 m (UpstreamDbscanRadius).

#include <vector>

#include <Eigen/Core>

namespace pccbf::pipeline {

/// Label of a point that belongs to no cluster.
inline constexpr int kDbscanNoise = -1;

/// Cluster label per point: 0, 1, ... in order of discovery, or kDbscanNoise.
/// radius_m > 0, min_points >= 1 (demanded).
std::vector<int> DbscanLabels(const std::vector<Eigen::Vector3d>& points, double radius_m,
                              int min_points);

/// The clusters as lists of point indices, in label order (noise left out).
std::vector<std::vector<int>> DbscanClusters(const std::vector<Eigen::Vector3d>& points,
                                             double radius_m, int min_points);

/// The radius that upstream's squared-distance epsilon amounts to: sqrt(epsilon).
double UpstreamDbscanRadius(double epsilon_sq_m2);

}  // namespace pccbf::pipeline
