#pragma once

/// @file
/// YOLO-Fusion (paper §III-A, Fig. 3; upstream-algorithms.md §3.1, §3.5): lifts 2-D person
/// boxes to 3-D boxes. The voxel-filtered depth points whose pixel lies inside a person box
/// (shrunk by detector.yolo_box_shrink_px or _ratio on every side; a later box wins a pixel) are
/// clustered with DBSCAN (detector.yolo_dbscan_*). The person is the largest cluster (paper),
/// or with detector.yolo_cluster_top_ratio the nearest one whose top reaches the box's top, as
/// a head does; its axis-aligned box (x, y widths floored at detector.min_box_width_m) is the
/// detection. A box with no point or no cluster yields nothing, and neither does one whose
/// person lies mostly in voxels the static map holds occupied
/// (detector.yolo_static_map_max_ratio). With detector.yolo_merge_duplicate_people, of two
/// boxes whose persons' points touch (within the DBSCAN radius) only the one with more points
/// stays.

#include <vector>

#include "pipeline/detector_config.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/perception/depth_projection.hpp"
#include "pipeline/perception/occupancy_map.hpp"
#include "pipeline/perception/perception_types.hpp"
#include "pipeline/perception/voxel_filter.hpp"

namespace pccbf::pipeline {

/// Index of the person box (in `people`) containing pixel (u, v) after shrinking, or -1.
/// Boxes are in depth-image pixels. Each side moves in by shrink_px or by shrink_ratio of the
/// box's width (left, right) or height (top, bottom), whichever is more.
int PersonBoxAt(const std::vector<Detection2D>& people, double u_px, double v_px,
                double shrink_px, double shrink_ratio = 0.0);

/// The boxes of detector.person_class_id in `people`, given on a color_width_px x
/// color_height_px image, in the pixels of the depth image (same optical frame, K = C); pass 0
/// for both colour sizes when the boxes are already in depth pixels.
std::vector<Detection2D> PersonBoxesInDepthPixels(const Detections2D& people, int depth_width_px,
                                                  int depth_height_px, int color_width_px,
                                                  int color_height_px, int person_class_id);

/// The 3-D person boxes. `points` is the detector's projection of the depth frame and
/// `filtered` the voxel filter's output for it: a kept voxel belongs to a box by its filling
/// point's pixel and contributes its representative. Person boxes are given in colour-image pixels
/// of a color_width_px x color_height_px image and scaled to the depth image (same optical
/// frame, K = C); pass 0 for both when the two images have the same size. Only boxes of
/// detector.person_class_id are used. `static_map` is the map before this frame's person
/// boxes (null: no static-map test).
std::vector<DetectedBox> DetectYoloFusionBoxes(const Detections2D& people,
                                               const DepthPoints& points,
                                               const FilteredPoints& filtered,
                                               int depth_width_px, int depth_height_px,
                                               int color_width_px, int color_height_px,
                                               const DetectorConfig& config,
                                               const OccupancyMap* static_map = nullptr);

}  // namespace pccbf::pipeline
