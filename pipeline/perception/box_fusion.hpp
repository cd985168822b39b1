#pragma once

/// @file
/// The detector ensemble (upstream-algorithms.md §3.6, `filterBBoxes`): U-depth and DBSCAN
/// boxes confirm each other, then YOLO-Fusion boxes mark people.
///
/// 1. A U-depth box and a DBSCAN box pair up when each is the other's best 3-D IoU match and
///    the IoU exceeds detector.iou_threshold; the pair becomes one box, the union of both,
///    carrying the DBSCAN cluster's points. Unpaired boxes are dropped.
/// 2. Each YOLO-Fusion box centred within detector.yolo_max_distance_m of the camera is
///    matched the same way against the fused boxes. A mutual match replaces the fused box by
///    the union, flagged human. A YOLO box overlapping nothing is added as a new human box if
///    at least detector.yolo_overwrite_distance_m away (farther than the depth detectors see),
///    and dropped as a likely false positive if nearer, unless
///    detector.yolo_confirms_single_depth_box and it mutually matches a U-depth or DBSCAN box
///    left unpaired in step 1 (DBSCAN's first): then that person is added (upstream: dropped).
///
/// Between the two steps, with detector.movers_confirm_single_depth_box, a DBSCAN box left
/// unpaired that mutually matches one of `mover_boxes` (the dynamic tracks' boxes moved on to
/// this frame) and whose footprint is at most detector.mover_box_margin_m larger than its along
/// x and y is kept too.

#include <vector>

#include "pipeline/detector_config.hpp"
#include "pipeline/perception/perception_types.hpp"

namespace pccbf::pipeline {

/// Volume IoU of two boxes in [0, 1]; 0 when they do not overlap on some axis or have no volume.
double Iou3D(const Box3& a, const Box3& b);

/// The smallest box holding both.
Box3 UnionBox(const Box3& a, const Box3& b);

/// Index of the box in `candidates` with the largest IoU with `box` (> 0), or -1.
int BestIouMatch(const Box3& box, const std::vector<DetectedBox>& candidates);

/// Fuses one frame's detections; see the file comment. The output keeps the DBSCAN points of
/// each pair and the YOLO-Fusion points of YOLO-only boxes.
std::vector<DetectedBox> FuseDetections(const std::vector<DetectedBox>& u_depth_boxes,
                                        const std::vector<DetectedBox>& dbscan_boxes,
                                        const std::vector<DetectedBox>& yolo_boxes,
                                        const Eigen::Vector3d& camera_W,
                                        const DetectorConfig& config,
                                        const std::vector<Box3>& mover_boxes = {});

}  // namespace pccbf::pipeline
