#include "pipeline/perception/depth_history.hpp"

#include <gtest/gtest.h>

#include "tests/pipeline/perception/synthetic_depth.hpp"

namespace pccbf::pipeline {
namespace {

// A wall 3 m ahead of the test camera, and a walker 2 m ahead in front of its right half.
const Box3 kWall = BoxFromCorners({3.0, -2.0, 0.0}, {3.1, 2.0, 2.2});
const Box3 kWalker = BoxFromCorners({1.85, -0.6, 0.0}, {2.15, 0.0, 1.8});

// Every 2nd pixel, keeping the surface depth image as the detector's sampling does.
DepthSampling Sampling() {
  DepthSampling sampling;
  sampling.keep_surface_depth = true;
  return sampling;
}

SampledDepthImage ImageOf(const std::vector<Box3>& boxes, const DepthSampling& sampling) {
  const CameraModel camera = testing::TestCamera();
  const DepthFrame frame = testing::RenderDepth(camera, camera.X_BC, boxes);
  return SampledDepthImage(ProjectDepth(frame, camera.intrinsics, camera.X_BC, sampling), sampling);
}

TEST(SampledDepthImage, GivesTheSurfaceTheFrameSawAlongARay) {
  const DepthSampling sampling = Sampling();
  const SampledDepthImage image = ImageOf({kWall, kWalker}, sampling);
  // Behind the walker, the ray met him: his front face, within the two pixels of sampling.
  const std::optional<Eigen::Vector3d> hidden = image.SeenAlong({3.0, -0.3, 1.0});
  ASSERT_TRUE(hidden.has_value());
  EXPECT_NEAR(hidden->x(), 1.85, 1e-6);
  EXPECT_NEAR(hidden->y(), -0.3 * 1.85 / 3.0, 0.02);
  // Beside him, the wall itself.
  const std::optional<Eigen::Vector3d> open = image.SeenAlong({3.0, 0.5, 1.0});
  ASSERT_TRUE(open.has_value());
  EXPECT_NEAR(open->x(), 3.0, 1e-6);
  // Behind the camera, and beyond the image's edge, nothing.
  EXPECT_FALSE(image.SeenAlong({-1.0, 0.0, 0.5}).has_value());
  EXPECT_FALSE(image.SeenAlong({1.0, 3.0, 0.5}).has_value());
  // Where the ray met nothing within range (a free ray end), nothing either.
  EXPECT_FALSE(ImageOf({}, sampling).SeenAlong({8.0, 0.0, 1.5}).has_value());
  // A projection that kept no image (the map's) sees nothing anywhere.
  EXPECT_FALSE(ImageOf({kWall, kWalker}, DepthSampling{}).SeenAlong({3.0, 0.5, 1.0}).has_value());
}

TEST(DepthHistory, KeepsTheNewestFramesByStamp) {
  const DepthSampling sampling = Sampling();
  const CameraModel camera = testing::TestCamera();
  const DepthFrame frame = testing::RenderDepth(camera, camera.X_BC, {kWall});
  const DepthPoints points = ProjectDepth(frame, camera.intrinsics, camera.X_BC, sampling);
  DepthHistory history(2);
  for (TimeNs stamp : {10, 20, 30}) history.Add(stamp, points, sampling);
  EXPECT_EQ(history.At(10), nullptr);  // forgotten
  ASSERT_NE(history.At(20), nullptr);
  ASSERT_NE(history.At(30), nullptr);
  EXPECT_EQ(history.At(25), nullptr);
  EXPECT_NEAR(history.At(30)->SeenAlong({3.0, 0.0, 1.0})->x(), 3.0, 1e-6);
}

}  // namespace
}  // namespace pccbf::pipeline
