#pragma once

/// @file
/// Depth projection (paper §III-A; upstream-algorithms.md §2.2 and §3.1): pinhole
/// back-projection of a sampled depth image into world points, with the per-pixel rules for
/// pixels without a usable return.
///
/// A pixel (u, v) with depth d (metres along the optical axis) is the camera point
/// p_C = ((u - cx) d / fx, (v - cy) d / fy, d), and the world point p_W = X_WC p_C.
/// Pixels are sampled at u, v = margin, margin + skip, ... < size - margin.
/// Each output point is a ray end: a *hit* (a surface was seen there) or a *free* end (space
/// up to it is empty, nothing is known beyond it: a no-return pixel, a too-far pixel).
///
/// Per-pixel rules (DepthSampling): NaN, 0 or negative depth follows `no_return`; +inf (the
/// ZED's "farther than its range") follows `too_far`, so the map's default free ray clears the
/// ray up to map.raycast_max_m; -inf (the ZED's "nearer than its range") follows `too_near`
/// except that it never casts a free ray, which would clear space through the near surface:
/// it gives a hit at min_depth_m under `clamp` and is skipped otherwise.
///
/// Only rectified images are projected: intrinsics with a non-zero distortion vector D are
/// refused (the replay refuses such a camera_info earlier, naming its topic).
///
/// Usage:
///   DepthSampling s = MapDepthSampling(depth_cfg, camera_cfg, map_cfg);
///   DepthPoints pts = ProjectDepth(frame, intrinsics, X_WC, s);

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/camera_config.hpp"
#include "pipeline/depth_projection_config.hpp"
#include "pipeline/detector_config.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/occupancy_map_config.hpp"

namespace pccbf::pipeline {

/// The sampling and per-pixel rules of one projection (the map's and the detector's differ).
struct DepthSampling {
  int margin_px = 2;          ///< Border skipped on every side, px, >= 0.
  int skip_px = 2;            ///< Row and column step, px, >= 1.
  double min_depth_m = 0.3;   ///< Nearer returns follow too_near.
  double max_depth_m = 5.0;   ///< Farther returns follow too_far.
  DepthPixelRule no_return = DepthPixelRule::kFreeRay;  ///< NaN, 0 or negative depth.
  DepthPixelRule too_near = DepthPixelRule::kSkip;       ///< Nearer than min, and -inf (never a free ray).
  DepthPixelRule too_far = DepthPixelRule::kFreeRay;     ///< Farther than max, and +inf.
  double free_ray_length_m = 5.0;  ///< Depth given to a free-ray pixel, m (> 0).
  /// Quantisation, counts per metre: d <- round(d * scale) / scale before the rules; 0 = none.
  double depth_scale = 0.0;
  /// Fill DepthPoints::surface_depth_m (what voting's DepthHistory keeps); the map needs none.
  bool keep_surface_depth = false;
};

/// d rounded to whole counts of a depth_scale (counts per metre; 0: d as it is), as a uint16
/// depth image at that scale would hold it.
inline double QuantiseDepth(double depth_m, double depth_scale) {
  return depth_scale > 0.0 ? std::round(depth_m * depth_scale) / depth_scale : depth_m;
}

/// The map's sampling: depth.* rules, camera.* range and map quantisation, map.raycast_max_m.
DepthSampling MapDepthSampling(const DepthProjectionConfig& depth, const CameraConfig& camera,
                               const OccupancyMapConfig& map);

/// The detector's sampling: detector.margin_px/skip_px/too_far, camera.* range and detector
/// quantisation; pixels without a return and too-near pixels are skipped (upstream §3.1). It
/// keeps the surface depth image.
DepthSampling DetectorDepthSampling(const DetectorConfig& detector, const CameraConfig& camera);

/// What a projection looked at: the pyramid from the camera through its sampled pixel area.
struct ImageView {
  Eigen::Isometry3d X_CW = Eigen::Isometry3d::Identity();  ///< World to optical frame.
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  double u_min_px = 0.0, u_max_px = -1.0;  ///< Sampled columns, pixel centres at integers.
  double v_min_px = 0.0, v_max_px = -1.0;  ///< Sampled rows.
  /// Nearer than this (optical z) the camera returns nothing: the sampling's min_depth_m when
  /// its too_near rule skips such pixels, else 0. m.
  double min_depth_m = 0.0;

  /// Where p_W falls in the image (u_px, v_px, pixel centres at integers) and its optical depth
  /// z_m; false, with only z_m set, when it lies behind the camera.
  bool Project(const Eigen::Vector3d& p_W, double* u_px, double* v_px, double* z_m) const {
    const Eigen::Vector3d p_C = X_CW * p_W;
    *z_m = p_C.z();
    if (!(p_C.z() > 0.0)) return false;
    *u_px = fx_px * p_C.x() / p_C.z() + cx_px;
    *v_px = fy_px * p_C.y() / p_C.z() + cy_px;
    return true;
  }

  /// True when p_W lies at least min_depth_m + near_margin_m deep and projects inside the
  /// sampled pixel area. Inline: the map asks it of every voxel a frame's rays touch.
  bool Contains(const Eigen::Vector3d& p_W, double near_margin_m = 0.0) const {
    double u = 0.0, v = 0.0, z = 0.0;
    if (!Project(p_W, &u, &v, &z) || z < min_depth_m + near_margin_m) return false;
    return u >= u_min_px && u <= u_max_px && v >= v_min_px && v <= v_max_px;
  }
};

/// The projected points of one depth frame, in sampling order (row by row).
struct DepthPoints {
  Eigen::Vector3d camera_W = Eigen::Vector3d::Zero();  ///< Camera centre in W (every ray's start).
  /// Sampled pixels per radian of view, sqrt(fx fy) / skip: a surface squarely in view at
  /// distance d gives (this * edge / d)^2 points per square of that edge.
  double samples_per_radian = 0.0;
  ImageView view;                          ///< Where the rays can go.
  std::vector<Eigen::Vector3d> points_W;   ///< Ray ends in W.
  std::vector<std::uint8_t> is_hit;        ///< 1 for a surface return, 0 for a free ray end.
  /// 1 for a free ray end from a pixel without depth (NaN or 0): its ray only assumes the space
  /// empty, where a return or a pixel beyond the range measured it. Empty: no point is one.
  std::vector<std::uint8_t> is_assumed_free;
  std::vector<float> depth_m;              ///< Depth used for the point, m.
  std::vector<std::int32_t> pixel_u;       ///< Column of the point's pixel.
  std::vector<std::int32_t> pixel_v;       ///< Row of the point's pixel.
  /// The depth of every sampled pixel, row by row, sampled_columns a row: a hit's depth, NaN
  /// where the pixel gave no surface return. What the frame saw along each ray, m. Empty
  /// unless the sampling's keep_surface_depth.
  std::vector<float> surface_depth_m;
  int sampled_columns = 0;
  /// Returns taken out of the map (the people mask): they hit nothing, and the voxels they
  /// land in are not cleared this frame, so that rays grazing past what the mask hides cannot
  /// erase it.
  std::vector<Eigen::Vector3d> held_W;

  std::size_t size() const { return points_W.size(); }
};

/// True when `intrinsics` has a non-zero distortion coefficient (whatever its model).
bool HasDistortion(const CameraIntrinsics& intrinsics);

/// Back-projects the sampled pixels of `frame` with `intrinsics` and the camera pose X_WC.
/// @throws pccbf::Error (kInput) naming the frame id when the frame's size disagrees with the
/// intrinsics or with its own pixel count, or when the intrinsics have distortion.
DepthPoints ProjectDepth(const DepthFrame& frame, const CameraIntrinsics& intrinsics,
                         const Eigen::Isometry3d& X_WC, const DepthSampling& sampling);

/// The pose of the optical frame C in the base B given by a config extrinsic
/// (translation, then fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Isometry3d ExtrinsicToIsometry(const CameraExtrinsicConfig& extrinsic);

}  // namespace pccbf::pipeline
