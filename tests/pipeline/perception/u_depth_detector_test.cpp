#include "pipeline/perception/u_depth_detector.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "pipeline/perception/box_fusion.hpp"
#include "tests/pipeline/perception/synthetic_depth.hpp"

namespace pccbf::pipeline {
namespace {

TEST(UDepthDetector, FindsThePillarAndDropsTheFloor) {
  // A 0.4 x 0.5 x 1.2 m pillar 2.5 m ahead of a camera 0.3 m above the floor.
  const CameraModel camera = testing::TestCamera(640, 360, 264.0, 0.3);
  const Box3 pillar = BoxFromCorners({2.5, -0.25, 0.0}, {2.9, 0.25, 1.2});
  const DepthFrame depth = testing::RenderDepth(camera, camera.X_BC, {pillar}, 0, 0.0, 1, 8.0);
  const DetectorConfig config;
  double bin = 0.0;
  const auto blobs = FindUMapBoxes(depth, config, &bin);
  EXPECT_NEAR(bin, 0.042, 1e-12);  // ceil(4990 mm / 120 bins) = 42 mm
  // Two U-map blobs: the near floor across all 320 columns, and the pillar.
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].col_max - blobs[0].col_min + 1, 320);
  const auto boxes = DetectUDepthBoxes(depth, camera.intrinsics, camera.X_BC, config);
  ASSERT_EQ(boxes.size(), 1u);
  const Box3& b = boxes[0].box;
  EXPECT_EQ(boxes[0].detectors, kDetectorUDepth);
  // Its near face at 2.5 m, less up to three 42 mm bins that the U-map blur spreads it over;
  // centred on y = 0, spanning the pillar's height and width within a few centimetres.
  EXPECT_NEAR(b.min_m().x(), 2.5, 3 * 0.042);
  EXPECT_NEAR(b.center_m.y(), 0.0, 0.03);
  EXPECT_NEAR(b.size_m.y(), 0.5, 0.1);
  EXPECT_NEAR(b.size_m.z(), 1.2, 0.1);
  EXPECT_GT(Iou3D(b, pillar), 0.15);
}

TEST(UDepthDetector, EmptyViewGivesNothing) {
  const CameraModel camera = testing::TestCamera(320, 200, 150.0, 0.3);
  DepthFrame depth = testing::RenderDepth(camera, camera.X_BC, {}, 0, 0.0, 1, 8.0);
  for (float& d : depth.depth_m) d = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(DetectUDepthBoxes(depth, camera.intrinsics, camera.X_BC, DetectorConfig{}).empty());
}

}  // namespace
}  // namespace pccbf::pipeline
