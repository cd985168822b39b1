#include "pipeline/perception/depth_projection.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "common/error.hpp"

namespace pccbf::pipeline {
namespace {

const float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

CameraIntrinsics Intrinsics() {
  CameraIntrinsics k;
  k.width_px = 5;
  k.height_px = 1;
  k.fx_px = k.fy_px = 10.0;
  k.cx_px = 2.0;
  k.cy_px = 0.0;
  return k;
}

// One row: +inf, -inf, NaN, 2 m, 0.1 m (nearer than min_depth_m 0.3).
DepthFrame Row() {
  DepthFrame frame;
  frame.width_px = 5;
  frame.height_px = 1;
  frame.depth_m = {kInf, -kInf, kNaN, 2.0f, 0.1f};
  frame.frame_id = "optical";
  return frame;
}

DepthSampling EveryPixel() {
  DepthSampling s;
  s.margin_px = 0;
  s.skip_px = 1;
  s.free_ray_length_m = 4.5;
  return s;
}

TEST(ProjectDepth, PlusInfinityIsAFreeRayToTheRaycastLength) {
  const DepthPoints points = ProjectDepth(Row(), Intrinsics(), Eigen::Isometry3d::Identity(), EveryPixel());
  ASSERT_GE(points.size(), 1u);
  EXPECT_EQ(points.pixel_u[0], 0);
  EXPECT_EQ(points.is_hit[0], 0);
  EXPECT_FLOAT_EQ(points.depth_m[0], 4.5f);
}

TEST(ProjectDepth, MinusInfinityNeverCastsAFreeRay) {
  for (DepthPixelRule too_near : {DepthPixelRule::kSkip, DepthPixelRule::kFreeRay}) {
    DepthSampling s = EveryPixel();
    s.too_near = too_near;
    const DepthPoints points = ProjectDepth(Row(), Intrinsics(), Eigen::Isometry3d::Identity(), s);
    for (std::size_t i = 0; i < points.size(); ++i) EXPECT_NE(points.pixel_u[i], 1) << "too_near " << static_cast<int>(too_near);
  }
  // Under clamp it is a hit at min_depth_m, as a finite too-near pixel is.
  DepthSampling clamp = EveryPixel();
  clamp.too_near = DepthPixelRule::kClamp;
  const DepthPoints points = ProjectDepth(Row(), Intrinsics(), Eigen::Isometry3d::Identity(), clamp);
  ASSERT_GE(points.size(), 2u);
  EXPECT_EQ(points.pixel_u[1], 1);
  EXPECT_EQ(points.is_hit[1], 1);
  EXPECT_FLOAT_EQ(points.depth_m[1], 0.3f);
}

TEST(ProjectDepth, NoReturnAndFinitePixelsKeepTheirRules) {
  const DepthPoints points = ProjectDepth(Row(), Intrinsics(), Eigen::Isometry3d::Identity(), EveryPixel());
  // +inf (free), NaN (free, no_return), 2 m (hit); -inf and 0.1 m skipped by too_near skip.
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points.pixel_u[1], 2);
  EXPECT_EQ(points.is_hit[1], 0);
  EXPECT_EQ(points.pixel_u[2], 3);
  EXPECT_EQ(points.is_hit[2], 1);
  EXPECT_FLOAT_EQ(points.depth_m[2], 2.0f);
}

TEST(ProjectDepth, DistortedIntrinsicsAreRefused) {
  CameraIntrinsics k = Intrinsics();
  k.distortion_model = "plumb_bob";
  k.distortion = {0.1, 0.0, 0.0, 0.0, 0.0};
  EXPECT_TRUE(HasDistortion(k));
  try {
    ProjectDepth(Row(), k, Eigen::Isometry3d::Identity(), EveryPixel());
    FAIL() << "expected an input error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_EQ(std::string(e.what()),
              "depth frame 'optical': the camera model has plumb_bob distortion, and depth projection takes "
              "rectified (undistorted) images only");
  }
  k.distortion.assign(5, 0.0);
  EXPECT_FALSE(HasDistortion(k));
}

}  // namespace
}  // namespace pccbf::pipeline
