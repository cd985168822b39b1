#include "pipeline/perception/depth_projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.hpp"

namespace pccbf::pipeline {

DepthSampling MapDepthSampling(const DepthProjectionConfig& depth, const CameraConfig& camera,
                               const OccupancyMapConfig& map) {
  DepthSampling s;
  s.margin_px = depth.margin_px;
  s.skip_px = depth.skip_px;
  s.min_depth_m = camera.min_depth_m;
  s.max_depth_m = camera.max_depth_m;
  s.no_return = depth.no_return;
  s.too_near = depth.too_near;
  s.too_far = depth.too_far;
  s.free_ray_length_m = map.raycast_max_m;
  s.depth_scale = camera.map_depth_scale;
  return s;
}

DepthSampling DetectorDepthSampling(const DetectorConfig& detector, const CameraConfig& camera) {
  DepthSampling s;
  s.margin_px = detector.margin_px;
  s.skip_px = detector.skip_px;
  s.min_depth_m = camera.min_depth_m;
  s.max_depth_m = camera.max_depth_m;
  s.no_return = DepthPixelRule::kSkip;
  s.too_near = DepthPixelRule::kSkip;
  s.too_far = detector.too_far;
  s.free_ray_length_m = camera.max_depth_m;
  s.depth_scale = camera.detector_depth_scale;
  s.keep_surface_depth = true;
  return s;
}

namespace {

constexpr double kTooFar = std::numeric_limits<double>::infinity();
constexpr double kTooClose = -std::numeric_limits<double>::infinity();

// Applies `rule` to a pixel whose depth is unusable; returns false to skip the pixel.
bool ApplyRule(DepthPixelRule rule, double clamp_to_m, const DepthSampling& s, double* depth_m,
               bool* is_hit) {
  switch (rule) {
    case DepthPixelRule::kSkip:
      return false;
    case DepthPixelRule::kFreeRay:
      *depth_m = s.free_ray_length_m;
      *is_hit = false;
      return true;
    case DepthPixelRule::kClamp:
      *depth_m = clamp_to_m;
      *is_hit = true;
      return true;
  }
  return false;
}

}  // namespace

bool HasDistortion(const CameraIntrinsics& intrinsics) {
  for (double d : intrinsics.distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

DepthPoints ProjectDepth(const DepthFrame& frame, const CameraIntrinsics& intrinsics,
                         const Eigen::Isometry3d& X_WC, const DepthSampling& s) {
  PCCBF_THROW_UNLESS(frame.width_px == intrinsics.width_px &&
                         frame.height_px == intrinsics.height_px,
                     kInput,
                     "depth frame '" + frame.frame_id + "' is " + std::to_string(frame.width_px) +
                         "x" + std::to_string(frame.height_px) + " but the camera model is " +
                         std::to_string(intrinsics.width_px) + "x" +
                         std::to_string(intrinsics.height_px));
  PCCBF_THROW_UNLESS(frame.depth_m.size() ==
                         static_cast<std::size_t>(frame.width_px) * frame.height_px,
                     kInput,
                     "depth frame '" + frame.frame_id + "': expected " +
                         std::to_string(frame.width_px * frame.height_px) + " pixels, got " +
                         std::to_string(frame.depth_m.size()));
  PCCBF_THROW_UNLESS(!HasDistortion(intrinsics), kInput,
                     "depth frame '" + frame.frame_id + "': the camera model has " +
                         intrinsics.distortion_model +
                         " distortion, and depth projection takes rectified (undistorted) images only");
  PCCBF_DEMAND(s.skip_px >= 1 && s.margin_px >= 0 && intrinsics.fx_px > 0 && intrinsics.fy_px > 0);
  DepthPoints out;
  out.camera_W = X_WC.translation();
  out.samples_per_radian = std::sqrt(intrinsics.fx_px * intrinsics.fy_px) / s.skip_px;
  out.view.X_CW = X_WC.inverse();
  out.view.fx_px = intrinsics.fx_px;
  out.view.fy_px = intrinsics.fy_px;
  out.view.cx_px = intrinsics.cx_px;
  out.view.cy_px = intrinsics.cy_px;
  out.view.u_min_px = s.margin_px - 0.5;
  out.view.u_max_px = frame.width_px - s.margin_px - 0.5;
  out.view.v_min_px = s.margin_px - 0.5;
  out.view.v_max_px = frame.height_px - s.margin_px - 0.5;
  if (s.too_near == DepthPixelRule::kSkip) out.view.min_depth_m = s.min_depth_m;
  const int cols = (frame.width_px - 2 * s.margin_px + s.skip_px - 1) / s.skip_px;
  const int rows = (frame.height_px - 2 * s.margin_px + s.skip_px - 1) / s.skip_px;
  // Written by index into buffers sized for every sampled pixel, then cut to the points kept:
  // five push_backs a pixel cost as much as the projection itself.
  const std::size_t capacity = cols > 0 && rows > 0 ? static_cast<std::size_t>(cols) * rows : 0;
  out.points_W.resize(capacity);
  out.is_hit.resize(capacity);
  out.is_assumed_free.resize(capacity);
  out.depth_m.resize(capacity);
  out.pixel_u.resize(capacity);
  out.pixel_v.resize(capacity);
  out.sampled_columns = std::max(cols, 0);
  if (s.keep_surface_depth) out.surface_depth_m.assign(capacity, std::numeric_limits<float>::quiet_NaN());
  float* surface_depth = s.keep_surface_depth ? out.surface_depth_m.data() : nullptr;
  std::size_t n = 0;
  std::size_t sample = 0;  // The pixel's index among the sampled ones.
  const Eigen::Matrix3d R = X_WC.rotation();
  const Eigen::Vector3d t = X_WC.translation();
  const double inv_fx = 1.0 / intrinsics.fx_px, inv_fy = 1.0 / intrinsics.fy_px;
  for (int v = s.margin_px; v < frame.height_px - s.margin_px; v += s.skip_px) {
    const double ry = (v - intrinsics.cy_px) * inv_fy;
    for (int u = s.margin_px; u < frame.width_px - s.margin_px; u += s.skip_px, ++sample) {
      double d = frame.at(u, v);
      bool hit = true;
      bool no_depth = false;
      if (d == kTooFar) {
        if (!ApplyRule(s.too_far, s.max_depth_m, s, &d, &hit)) continue;
      } else if (d == kTooClose) {
        // Something is nearer than the sensor can measure: a free ray would clear space
        // through it, so only a clamped hit is drawn.
        if (s.too_near != DepthPixelRule::kClamp) continue;
        ApplyRule(s.too_near, s.min_depth_m, s, &d, &hit);
      } else if (!std::isfinite(d) || d <= 0.0) {
        if (!ApplyRule(s.no_return, 0.0, s, &d, &hit)) continue;
        no_depth = true;
      } else {
        d = QuantiseDepth(d, s.depth_scale);
        if (d <= 0.0) {
          if (!ApplyRule(s.no_return, 0.0, s, &d, &hit)) continue;
          no_depth = true;
        } else if (d < s.min_depth_m) {
          if (!ApplyRule(s.too_near, s.min_depth_m, s, &d, &hit)) continue;
        } else if (d > s.max_depth_m) {
          if (!ApplyRule(s.too_far, s.max_depth_m, s, &d, &hit)) continue;
        }
      }
      const Eigen::Vector3d p_C((u - intrinsics.cx_px) * inv_fx * d, ry * d, d);
      out.points_W[n] = R * p_C + t;
      out.is_hit[n] = hit ? 1 : 0;
      out.is_assumed_free[n] = no_depth ? 1 : 0;
      out.depth_m[n] = static_cast<float>(d);
      if (hit && surface_depth != nullptr) surface_depth[sample] = static_cast<float>(d);
      out.pixel_u[n] = u;
      out.pixel_v[n] = v;
      ++n;
    }
  }
  out.points_W.resize(n);
  out.is_hit.resize(n);
  out.is_assumed_free.resize(n);
  out.depth_m.resize(n);
  out.pixel_u.resize(n);
  out.pixel_v.resize(n);
  return out;
}

Eigen::Isometry3d ExtrinsicToIsometry(const CameraExtrinsicConfig& e) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(e.yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(e.pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(e.roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(e.x_m, e.y_m, e.z_m);
  return X;
}

}  // namespace pccbf::pipeline
