#pragma once

/// @file
/// The U-depth detector (Xu et al.'s onboard_detector `uvDetector`; upstream-algorithms.md
/// §3.4): obstacles as blobs in a U-depth map, a column-by-depth histogram of the depth image.
///
/// 0. Depths are quantised as the other detectors' are (depth_scale, counts per metre; 0 =
///    none: camera.detector_depth_scale).
/// 1. The depth image is resized to detector.uv_col_scale of its width (nearest neighbour, or
///    upstream's linear under uv_resize_linear).
/// 2. U-map: rows are depth bins over [uv_min_depth_m, uv_max_depth_m] (image rows /
///    uv_row_downsample bins), columns the image columns; each pixel with a depth inside the
///    range adds one (saturating at 255). A Gaussian blur follows.
/// 3. Per U-map row, runs of cells counting at least uv_threshold_point^2 become line segments
///    if longer than uv_min_line_length and their sum exceeds uv_threshold_line x their max.
///    Segments overlapping one in the previous row join it; each group's bounding rectangle
///    with an area (uv_area_from_edges) of at least uv_min_box_area is an obstacle.
/// 4. Its depth range [near, far] (far = near + uv_occlusion_factor x extent) selects, in the
///    resized image, the topmost and bottommost rows where a pixel and the uv_vertical_run_px
///    pixels below it all lie in range. Back-projected at the mid depth, that gives a box in
///    the camera frame (its bottom at the run's last row, or its first under
///    !uv_bottom_below_run), whose 8 corners moved to W give the axis-aligned world box. A box
///    whose top lies below detector.ground_height_m is the floor near the camera and dropped.

#include <vector>

#include <Eigen/Geometry>

#include "pipeline/detector_config.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/perception/perception_types.hpp"

namespace pccbf::pipeline {

/// A blob of the U-map, in U-map cells (inclusive bounds).
struct UMapBox {
  int col_min = 0, col_max = 0;  ///< Columns of the resized depth image.
  int bin_min = 0, bin_max = 0;  ///< Depth bins (0 = nearest).
};

/// Steps 1-3: the U-map blobs of a depth frame. `bin_size_m` receives the depth-bin size.
std::vector<UMapBox> FindUMapBoxes(const DepthFrame& depth, const DetectorConfig& config,
                                   double depth_scale, double* bin_size_m);

/// All steps: world boxes of the obstacles in `depth` seen with `intrinsics` from X_WC.
/// The boxes carry no points (the ensemble takes DBSCAN's).
std::vector<DetectedBox> DetectUDepthBoxes(const DepthFrame& depth,
                                           const CameraIntrinsics& intrinsics,
                                           const Eigen::Isometry3d& X_WC,
                                           const DetectorConfig& config,
                                           double depth_scale);

}  // namespace pccbf::pipeline
