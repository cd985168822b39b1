#pragma once

// Test helper: renders exact depth images of axis-aligned boxes standing on a floor, through
// the same pinhole model the pipeline assumes, so that perception tests know the truth.

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "pipeline/perception/perception_types.hpp"

namespace pccbf::pipeline::testing {

// A camera at `camera_height_m` above the floor, looking along +x of the base (the standard
// optical rotation), with an atypical image size.
inline CameraModel TestCamera(int width_px = 384, int height_px = 216, double f_px = 200.0,
                              double camera_height_m = 0.5) {
  CameraModel camera;
  camera.intrinsics.width_px = width_px;
  camera.intrinsics.height_px = height_px;
  camera.intrinsics.fx_px = f_px;
  camera.intrinsics.fy_px = f_px;
  camera.intrinsics.cx_px = 0.5 * width_px;
  camera.intrinsics.cy_px = 0.5 * height_px;
  Eigen::Matrix3d R_BC;
  R_BC << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z -> base x, x -> -y, y -> -z.
  camera.X_BC.linear() = R_BC;
  camera.X_BC.translation() = Eigen::Vector3d(0, 0, camera_height_m);
  return camera;
}

// Ray parameter of the first intersection of p + t d (t > 0) with the box, or +inf.
inline double IntersectBox(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Box3& box) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d lo = box.min_m(), hi = box.max_m();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (p[k] < lo[k] || p[k] > hi[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (lo[k] - p[k]) / d[k], b = (hi[k] - p[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 && t0 > 0 ? t0 : std::numeric_limits<double>::infinity();
}

// Depth (optical z) of boxes and the z = 0 floor seen from X_WC; NaN where nothing is hit
// within max_range_m. Gaussian noise of sigma `noise_m` (seeded) is added to valid depths.
inline DepthFrame RenderDepth(const CameraModel& camera, const Eigen::Isometry3d& X_WC,
                              const std::vector<Box3>& boxes, TimeNs stamp_ns = 0,
                              double noise_m = 0.0, unsigned seed = 1,
                              double max_range_m = 20.0) {
  const CameraIntrinsics& k = camera.intrinsics;
  DepthFrame frame;
  frame.stamp_ns = stamp_ns;
  frame.width_px = k.width_px;
  frame.height_px = k.height_px;
  frame.frame_id = "test_optical";
  frame.depth_m.assign(static_cast<std::size_t>(k.width_px) * k.height_px,
                       std::numeric_limits<float>::quiet_NaN());
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m > 0 ? noise_m : 1.0);
  const Eigen::Vector3d p = X_WC.translation();
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      // Direction with optical z = 1, so the ray parameter is the depth.
      const Eigen::Vector3d d_C((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0);
      const Eigen::Vector3d d = X_WC.linear() * d_C;
      double t = std::numeric_limits<double>::infinity();
      if (d.z() < -1e-12) t = -p.z() / d.z();
      for (const Box3& box : boxes) t = std::min(t, IntersectBox(p, d, box));
      if (t * d.norm() > max_range_m) continue;
      if (noise_m > 0) t += noise(rng);
      frame.depth_m[static_cast<std::size_t>(v) * k.width_px + u] = static_cast<float>(t);
    }
  }
  return frame;
}

}  // namespace pccbf::pipeline::testing
