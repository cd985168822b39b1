#include "pipeline/perception/u_depth_detector.hpp"

#include <algorithm>
#include <limits>
#include <vector>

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
  const auto blobs = FindUMapBoxes(depth, config, 0.0, &bin);
  EXPECT_NEAR(bin, 0.042, 1e-12);  // ceil(4990 mm / 120 bins) = 42 mm
  // Two U-map blobs: the near floor across all 320 columns, and the pillar.
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].col_max - blobs[0].col_min + 1, 320);
  const auto boxes = DetectUDepthBoxes(depth, camera.intrinsics, camera.X_BC, config, 0.0);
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

// Upstream's variants (upstream-algorithms.md §3.4), each against ours on the same pillar.
TEST(UDepthDetector, UpstreamResizeAreaBottomRowAndQuantisation) {
  const CameraModel camera = testing::TestCamera(640, 360, 264.0, 0.3);
  const Box3 pillar = BoxFromCorners({2.4, -0.25, 0.0}, {2.8, 0.25, 1.2});
  const DepthFrame depth = testing::RenderDepth(camera, camera.X_BC, {pillar}, 0, 0.0, 1, 8.0);
  const DetectorConfig ours;
  const auto only_box = [&](const DepthFrame& frame, const DetectorConfig& config, double depth_scale) {
    const auto boxes = DetectUDepthBoxes(frame, camera.intrinsics, camera.X_BC, config, depth_scale);
    EXPECT_EQ(boxes.size(), 1u);
    return boxes.empty() ? Box3{} : boxes[0].box;
  };
  const Box3 reference = only_box(depth, ours, 0.0);
  EXPECT_NEAR(reference.min_m().x(), 2.4, 3 * 0.042);

  // Every odd column without a return: nearest neighbour keeps the even columns' 2.4 m, the
  // linear resize averages each pair with a 0 and reads the pillar (the tallest box: the
  // halved floor makes a phantom too) at half its depth.
  DepthFrame holes = depth;
  for (int v = 0; v < holes.height_px; ++v) {
    for (int u = 1; u < holes.width_px; u += 2) {
      holes.depth_m[static_cast<std::size_t>(v) * holes.width_px + u] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  EXPECT_NEAR(only_box(holes, ours, 0.0).min_m().x(), reference.min_m().x(), 1e-9);
  DetectorConfig linear = ours;
  linear.uv_resize_linear = true;
  const auto halved = DetectUDepthBoxes(holes, camera.intrinsics, camera.X_BC, linear, 0.0);
  ASSERT_FALSE(halved.empty());
  const auto tallest = std::max_element(halved.begin(), halved.end(), [](const DetectedBox& a, const DetectedBox& b) {
    return a.box.max_m().z() < b.box.max_m().z();
  });
  EXPECT_NEAR(tallest->box.min_m().x(), 1.2, 3 * 0.042);

  // The box's bottom at the start of the lowest 15-row run: 15 rows higher at the mid depth.
  DetectorConfig run_start = ours;
  run_start.uv_bottom_below_run = false;
  const Box3 raised = only_box(depth, run_start, 0.0);
  const double mid_depth = reference.center_m.x();
  EXPECT_NEAR(raised.min_m().z() - reference.min_m().z(), 15 * mid_depth / 264.0, 0.02);
  EXPECT_NEAR(raised.max_m().z(), reference.max_m().z(), 1e-9);

  // The pillar's blob just passes a minimum area of its cells and fails upstream's edges.
  double bin = 0.0;
  std::vector<UMapBox> blobs = FindUMapBoxes(depth, ours, 0.0, &bin);
  ASSERT_EQ(blobs.size(), 2u);  // The near floor and the pillar.
  const UMapBox& blob = blobs[1];
  DetectorConfig area = ours;
  area.uv_min_box_area = (blob.col_max - blob.col_min + 1) * (blob.bin_max - blob.bin_min + 1);
  EXPECT_EQ(FindUMapBoxes(depth, area, 0.0, &bin).size(), 2u);
  area.uv_area_from_edges = true;
  EXPECT_EQ(FindUMapBoxes(depth, area, 0.0, &bin).size(), 1u);

  // Depths quantised as the other detectors' are: at 1 count per metre the pillar reads 2 m.
  EXPECT_NEAR(only_box(depth, ours, 1.0).min_m().x(), 2.0, 3 * 0.042);
}

TEST(UDepthDetector, EmptyViewGivesNothing) {
  const CameraModel camera = testing::TestCamera(320, 200, 150.0, 0.3);
  DepthFrame depth = testing::RenderDepth(camera, camera.X_BC, {}, 0, 0.0, 1, 8.0);
  for (float& d : depth.depth_m) d = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(DetectUDepthBoxes(depth, camera.intrinsics, camera.X_BC, DetectorConfig{}, 0.0).empty());
}

}  // namespace
}  // namespace pccbf::pipeline
