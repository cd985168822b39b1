#pragma once

/// @file
/// The DBSCAN obstacle detector (upstream-algorithms.md §3.3) and the box of a point cluster
/// that it shares with YOLO-Fusion.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pipeline/detector_config.hpp"
#include "pipeline/perception/perception_types.hpp"

namespace pccbf::pipeline {

/// The DBSCAN neighbour radius in metres that an epsilon means under `metric`: epsilon itself
/// (kEuclidean) or sqrt(epsilon) (kSquared, upstream).
double DbscanRadius(DbscanMetric metric, double epsilon);

/// The axis-aligned box of `points` (non-empty) with x and y widths floored at min_width_m
/// (z unfloored), their mean and per-axis standard deviation, and the given detector flag.
DetectedBox BoxOfPoints(std::vector<Eigen::Vector3d> points, double min_width_m,
                        std::uint8_t detector);

/// Clusters the voxel-filtered points with DBSCAN (detector.dbscan_*) and returns one box per
/// cluster, in cluster order.
std::vector<DetectedBox> DetectDbscanBoxes(const std::vector<Eigen::Vector3d>& filtered_W,
                                           const DetectorConfig& config);

}  // namespace pccbf::pipeline
