#include "pipeline/perception/yolo_fusion.hpp"

#include <gtest/gtest.h>

#include "pipeline/perception/voxel_filter.hpp"
#include "tests/pipeline/perception/synthetic_depth.hpp"

namespace pccbf::pipeline {
namespace {

TEST(YoloFusion, PersonBoxPicksItsLargestClusterNotTheWallBehind) {
  // A person-sized box 2.0 m ahead and a wall 2.9 m ahead (near enough to pass the voxel
  // filter) that shows on both sides of it; the 2-D box has 25 px of margin a side, so two
  // strips of wall (each about 2 x 18 voxels) fall inside it beside the person (4 x 17).
  const CameraModel camera = testing::TestCamera(640, 360, 264.0, 0.3);
  const Box3 person = BoxFromCorners({2.0, -0.2, 0.0}, {2.3, 0.2, 1.7});
  const Box3 wall = BoxFromCorners({2.9, -3.0, 0.0}, {3.0, 3.0, 2.0});
  const DepthFrame depth = testing::RenderDepth(camera, camera.X_BC, {person, wall}, 0, 0.0, 1, 8.0);
  DetectorConfig config;  // Upstream's fixed 10 px rim.
  config.yolo_box_shrink_px = 10;
  config.yolo_box_shrink_ratio = 0.0;
  const DepthPoints points = ProjectDepth(depth, camera.intrinsics, camera.X_BC,
                                          DetectorDepthSampling(config, CameraConfig{}));
  VoxelFilterSettings filter;
  const FilteredPoints kept = FilterVoxels(points, filter);
  ASSERT_GT(kept.size(), 0u);
  // The person spans u = 320 +- 264 * 0.2 / 2.0 = 293.6..346.4 and the whole image height.
  Detections2D people;
  people.boxes.push_back({268.6, 0.0, 102.8, 360.0, 0.9, 0});
  people.boxes.push_back({10.0, 10.0, 30.0, 30.0, 0.9, 56});  // a chair: not a person
  const auto boxes = DetectYoloFusionBoxes(people, points, kept, 640, 360, 0, 0, config);
  ASSERT_EQ(boxes.size(), 1u);
  int wall_points_in_box = 0;
  for (const int i : kept.indices) {
    wall_points_in_box += points.points_W[i].x() > 2.8 &&
                          PersonBoxAt(people.boxes, points.pixel_u[i], points.pixel_v[i], 10) == 0;
  }
  EXPECT_GT(wall_points_in_box, 20);  // the wall was there to be picked
  const Box3& b = boxes[0].box;
  EXPECT_TRUE(boxes[0].is_human);
  EXPECT_EQ(boxes[0].detectors, kDetectorYolo);
  // Only the person's front face: x within its first voxel, y and z inside the person.
  EXPECT_NEAR(b.min_m().x(), 2.0, 0.1);
  EXPECT_LT(b.max_m().x(), 2.2);
  EXPECT_GT(b.min_m().y(), -0.25);
  EXPECT_LT(b.max_m().y(), 0.25);
  EXPECT_GT(b.max_m().z(), 1.2);
  for (const auto& p : boxes[0].points_W) EXPECT_TRUE(BoxFromCorners({1.9, -0.3, 0.0}, {2.4, 0.3, 1.8}).Contains(p));
}

TEST(YoloFusion, PixelTestShrinksBoxesAndLaterBoxesWin) {
  const std::vector<Detection2D> boxes = {{0, 0, 100, 100, 1, 0}, {50, 50, 100, 100, 1, 0}};
  EXPECT_EQ(PersonBoxAt(boxes, 5, 5, 10), -1);     // inside box 0 but within its 10 px rim
  EXPECT_EQ(PersonBoxAt(boxes, 20, 20, 10), 0);
  EXPECT_EQ(PersonBoxAt(boxes, 70, 70, 10), 1);    // in both: the later one
  EXPECT_EQ(PersonBoxAt(boxes, 95, 30, 10), -1);
  // A rim of 5 % of the size: 2 px on a 40 x 200 px person, 10 px top and bottom.
  const std::vector<Detection2D> far = {{100, 0, 40, 200, 1, 0}};
  EXPECT_EQ(PersonBoxAt(far, 103, 100, 0, 0.05), 0);
  EXPECT_EQ(PersonBoxAt(far, 101, 100, 0, 0.05), -1);
  EXPECT_EQ(PersonBoxAt(far, 103, 100, 10, 0.05), -1);  // the larger of the two rims
  EXPECT_EQ(PersonBoxAt(far, 120, 8, 0, 0.05), -1);
}

TEST(YoloFusion, ColourBoxesAreScaledToTheDepthImage) {
  // The same person box given on a 1280 x 720 colour image maps onto the 640 x 360 depth.
  const CameraModel camera = testing::TestCamera(640, 360, 264.0, 0.3);
  const Box3 person = BoxFromCorners({2.0, -0.2, 0.0}, {2.3, 0.2, 1.7});
  const DepthFrame depth = testing::RenderDepth(camera, camera.X_BC, {person}, 0, 0.0, 1, 8.0);
  const DetectorConfig config;
  const DepthPoints points = ProjectDepth(depth, camera.intrinsics, camera.X_BC,
                                          DetectorDepthSampling(config, CameraConfig{}));
  const FilteredPoints kept = FilterVoxels(points, VoxelFilterSettings{});
  Detections2D people;
  people.boxes.push_back({2 * 253.6, 2 * 40.0, 2 * 132.8, 2 * 320.0, 0.9, 0});
  const auto same = DetectYoloFusionBoxes(people, points, kept, 640, 360, 1280, 720, config);
  ASSERT_EQ(same.size(), 1u);
  EXPECT_NEAR(same[0].box.center_m.y(), 0.0, 0.05);
}

}  // namespace
}  // namespace pccbf::pipeline
