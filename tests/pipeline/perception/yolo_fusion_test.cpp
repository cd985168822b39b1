#include "pipeline/perception/yolo_fusion.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include "pipeline/perception/occupancy_map.hpp"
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
  const DepthPoints points =
      ProjectDepth(depth, camera.intrinsics, camera.X_BC, DetectorDepthSampling(config, CameraConfig{}));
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
    wall_points_in_box +=
        points.points_W[i].x() > 2.8 && PersonBoxAt(people.boxes, points.pixel_u[i], points.pixel_v[i], 10) == 0;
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

// YOLO-Fusion's boxes for `people` over a depth render of `solids` (TestCamera, 640 x 360,
// f = 264 px, 0.3 m up), with `top_ratio` as detector.yolo_cluster_top_ratio and
// detector.yolo_merge_duplicate_people as given.
std::vector<DetectedBox> FusedBoxes(const std::vector<Box3>& solids, const Detections2D& people, double top_ratio,
                                    bool merge_duplicate_people = true,
                                    double person_min_top_m = DetectorConfig{}.yolo_person_min_top_m) {
  const CameraModel camera = testing::TestCamera(640, 360, 264.0, 0.3);
  const DepthFrame depth = testing::RenderDepth(camera, camera.X_BC, solids, 0, 0.0, 1, 8.0);
  DetectorConfig config;
  config.yolo_cluster_top_ratio = top_ratio;
  config.yolo_merge_duplicate_people = merge_duplicate_people;
  config.yolo_person_min_top_m = person_min_top_m;
  const DepthPoints points =
      ProjectDepth(depth, camera.intrinsics, camera.X_BC, DetectorDepthSampling(config, CameraConfig{}));
  const FilteredPoints kept = FilterVoxels(points, DetectorVoxelFilterSettings(config, CameraConfig{}));
  return DetectYoloFusionBoxes(people, points, kept, 640, 360, 0, 0, config);
}

// A walker 2.5 m ahead (columns 299 to 341, rows 32 to 212) hides a person 3.2 m ahead whose
// box (columns 315 to 356, rows 64 to 204) comes later: its pixels on the walker go to it, and
// the walker's right side, which reaches its top and is tall enough there, is lifted again.
TEST(YoloFusion, TwoBoxesLiftedOntoOneBodyAreOnePerson) {
  const Box3 walker = BoxFromCorners({2.5, -0.2, 0.0}, {2.8, 0.2, 1.7});
  Detections2D people;
  people.boxes.push_back({289.0, 22.0, 62.0, 200.0, 0.9, 0});
  people.boxes.push_back({315.0, 64.5, 41.0, 140.0, 0.9, 0});
  const std::vector<DetectedBox> upstream = FusedBoxes({walker}, people, 0.15, false);
  ASSERT_EQ(upstream.size(), 2u);
  const std::vector<DetectedBox> merged = FusedBoxes({walker}, people, 0.15);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].points_W.size(), std::max(upstream[0].points_W.size(), upstream[1].points_W.size()));
  // Two people side by side, 1 m apart, stay two.
  const Box3 beside = BoxFromCorners({2.5, -1.2, 0.0}, {2.8, -0.8, 1.7});
  Detections2D both;
  both.boxes.push_back({289.0, 22.0, 62.0, 200.0, 0.9, 0});
  both.boxes.push_back({394.5, 22.0, 63.0, 200.0, 0.9, 0});
  EXPECT_EQ(FusedBoxes({walker, beside}, both, 0.15).size(), 2u);
}

TEST(YoloFusion, ThePersonIsTheNearestClusterThatReachesTheBoxTopNotTheLargest) {
  // A person 4 m ahead (1.7 m tall: rows 87.6 to 199.8, columns 306.8 to 333.2) with a
  // 2-D box 10 px wider all round, and a 0.8 m crate 2 m ahead hiding its lower part: the
  // crate is the larger cluster in the box, and its top (row 114) is far below the box's.
  const Box3 person = BoxFromCorners({4.0, -0.2, 0.0}, {4.3, 0.2, 1.7});
  const Box3 crate = BoxFromCorners({2.0, -0.3, 0.0}, {2.3, 0.3, 0.8});
  Detections2D people;
  people.boxes.push_back({296.8, 77.6, 46.4, 132.2, 0.9, 0});
  const std::vector<DetectedBox> largest = FusedBoxes({person, crate}, people, 0.0);
  ASSERT_EQ(largest.size(), 1u);
  EXPECT_LT(largest[0].box.max_m().x(), 2.5);  // The paper's rule takes the crate.
  const std::vector<DetectedBox> reaching = FusedBoxes({person, crate}, people, 0.15);
  ASSERT_EQ(reaching.size(), 1u);
  EXPECT_GT(reaching[0].box.min_m().x(), 3.9);
  EXPECT_GT(reaching[0].box.max_m().z(), 1.5);
  // The person out of the depth's reach: only the crate is in the box, and it is not the person.
  EXPECT_EQ(FusedBoxes({crate}, people, 0.0).size(), 1u);
  EXPECT_TRUE(FusedBoxes({crate}, people, 0.15).empty());
  // A box 60 px tall (a person 8 m away) that a post 2.5 m ahead fills from top to bottom:
  // at 2.5 m the box spans 0.57 m, too short for a person.
  Detections2D far;
  far.boxes.push_back({290.0, 140.0, 60.0, 60.0, 0.9, 0});
  const Box3 cylinder_like = BoxFromCorners({2.5, -0.4, 0.0}, {2.8, 0.4, 1.0});
  EXPECT_EQ(FusedBoxes({cylinder_like}, far, 0.0).size(), 1u);
  EXPECT_TRUE(FusedBoxes({cylinder_like}, far, 0.15).empty());
}

TEST(YoloFusion, AClusterWhosePointsStayBelowAPersonsHeightIsNoPerson) {
  // A 0.9 m post 4.5 m ahead (rows 144.8 to 197.6, columns 302.4 to 337.6) in a box that
  // reaches past its foot, as FastestDet's do: the box spans 75 px, 1.28 m at the post's
  // depth, so only the height its points reach tells it from a person.
  const Box3 post = BoxFromCorners({4.5, -0.3, 0.0}, {4.8, 0.3, 0.9});
  Detections2D loose;
  loose.boxes.push_back({300.0, 143.0, 40.0, 75.0, 0.7, 0});
  EXPECT_EQ(FusedBoxes({post}, loose, 0.15, true, 0.0).size(), 1u);
  EXPECT_TRUE(FusedBoxes({post}, loose, 0.15, true, 1.0).empty());
  // A 1.7 m person there, in his box, reaches high enough.
  const Box3 person = BoxFromCorners({4.5, -0.2, 0.0}, {4.8, 0.2, 1.7});
  Detections2D walker;
  walker.boxes.push_back({302.0, 96.0, 36.0, 110.0, 0.9, 0});
  const std::vector<DetectedBox> boxes = FusedBoxes({person}, walker, 0.15, true, 1.0);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_GT(boxes[0].box.max_m().z(), 1.5);
}

TEST(YoloFusion, ABoxOnStructureTheMapHoldsIsNoPerson) {
  // A false person box on a wall 2.5 m ahead that the map has seen for 10 frames without a
  // box; then a person 1.5 m ahead before the same wall, in a box of its own.
  const CameraModel camera = testing::TestCamera(640, 360, 264.0, 0.3);
  const Box3 wall = BoxFromCorners({2.5, -3.0, 0.0}, {2.6, 3.0, 2.0});
  const Box3 person = BoxFromCorners({1.5, -0.2, 0.0}, {1.8, 0.2, 1.7});
  OccupancyMapConfig map_config;
  map_config.size_x_m = 12.0;
  map_config.size_y_m = 8.0;
  OccupancyMap map(map_config);
  const DepthSampling map_sampling = MapDepthSampling(DepthProjectionConfig{}, CameraConfig{}, map_config);
  for (int frame = 0; frame < 10; ++frame) {
    const DepthFrame depth = testing::RenderDepth(camera, camera.X_BC, {wall}, frame, 0.0, 1, 8.0);
    map.Integrate(ProjectDepth(depth, camera.intrinsics, camera.X_BC, map_sampling));
  }
  const DetectorConfig config;
  const auto fused = [&](const std::vector<Box3>& solids, const Detections2D& people, const OccupancyMap* static_map) {
    const DepthFrame depth = testing::RenderDepth(camera, camera.X_BC, solids, 0, 0.0, 1, 8.0);
    const DepthPoints points =
        ProjectDepth(depth, camera.intrinsics, camera.X_BC, DetectorDepthSampling(config, CameraConfig{}));
    const FilteredPoints kept = FilterVoxels(points, DetectorVoxelFilterSettings(config, CameraConfig{}));
    return DetectYoloFusionBoxes(people, points, kept, 640, 360, 0, 0, config, static_map);
  };
  Detections2D on_wall;  // 0.4 x 1.7 m of the wall at 2.5 m: 42 x 180 px.
  on_wall.boxes.push_back({360.0, 60.0, 42.0, 180.0, 0.55, 0});
  EXPECT_EQ(fused({wall}, on_wall, nullptr).size(), 1u);  // Without the map it passes for a person.
  EXPECT_TRUE(fused({wall}, on_wall, &map).empty());
  // The person spans u = 320 +- 264 * 0.2 / 1.5, and rows from above the image (the head is
  // 1.4 m over the camera) to 180 + 264 * 0.3 / 1.5 = 233.
  Detections2D walker;
  walker.boxes.push_back({274.0, 0.0, 92.0, 245.0, 0.9, 0});
  const std::vector<DetectedBox> boxes = fused({wall, person}, walker, &map);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_TRUE(boxes[0].is_human);
  EXPECT_LT(boxes[0].box.max_m().x(), 1.9);
}

TEST(YoloFusion, PixelTestShrinksBoxesAndLaterBoxesWin) {
  const std::vector<Detection2D> boxes = {{0, 0, 100, 100, 1, 0}, {50, 50, 100, 100, 1, 0}};
  EXPECT_EQ(PersonBoxAt(boxes, 5, 5, 10), -1);  // inside box 0 but within its 10 px rim
  EXPECT_EQ(PersonBoxAt(boxes, 20, 20, 10), 0);
  EXPECT_EQ(PersonBoxAt(boxes, 70, 70, 10), 1);  // in both: the later one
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
  const DepthPoints points =
      ProjectDepth(depth, camera.intrinsics, camera.X_BC, DetectorDepthSampling(config, CameraConfig{}));
  const FilteredPoints kept = FilterVoxels(points, VoxelFilterSettings{});
  Detections2D people;
  people.boxes.push_back({2 * 253.6, 2 * 40.0, 2 * 132.8, 2 * 320.0, 0.9, 0});
  const auto same = DetectYoloFusionBoxes(people, points, kept, 640, 360, 1280, 720, config);
  ASSERT_EQ(same.size(), 1u);
  EXPECT_NEAR(same[0].box.center_m.y(), 0.0, 0.05);
}

}  // namespace
}  // namespace pccbf::pipeline
