#include "pipeline/perception/box_fusion.hpp"

#include <gtest/gtest.h>

namespace pccbf::pipeline {
namespace {

DetectedBox Detected(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::uint8_t detector, int num_points = 0) {
  DetectedBox d;
  d.box = BoxFromCorners(lo, hi);
  d.detectors = detector;
  d.points_W.assign(num_points, d.box.center_m);
  return d;
}

TEST(BoxFusion, IouOfKnownBoxes) {
  const Box3 a = BoxFromCorners({0, 0, 0}, {2, 1, 1});
  const Box3 b = BoxFromCorners({1, 0, 0}, {3, 1, 1});
  EXPECT_NEAR(Iou3D(a, b), 1.0 / 3.0, 1e-12);  // overlap 1, union 2 + 2 - 1
  const Box3 inner = BoxFromCorners({0.5, 0.25, 0.25}, {1.5, 0.75, 0.75});
  EXPECT_NEAR(Iou3D(a, inner), 0.25 / 2.0, 1e-12);                 // contained: the smaller volume over the larger
  EXPECT_EQ(Iou3D(a, BoxFromCorners({2, 0, 0}, {3, 1, 1})), 0.0);  // touching faces
  EXPECT_TRUE(UnionBox(a, b).max_m().isApprox(Eigen::Vector3d(3, 1, 1)));
}

TEST(BoxFusion, UDepthAndDbscanConfirmEachOther) {
  const DetectorConfig config;
  const Eigen::Vector3d cam(0, 0, 0.3);
  const std::vector<DetectedBox> uv = {Detected({2.0, -0.3, 0}, {2.3, 0.3, 1.2}, kDetectorUDepth),
                                       Detected({5.0, 2.0, 0}, {5.3, 2.5, 1.0}, kDetectorUDepth)};
  const std::vector<DetectedBox> db = {Detected({2.05, -0.25, 0.1}, {2.25, 0.3, 1.1}, kDetectorDbscan, 40),
                                       Detected({1.0, -3.0, 0.1}, {1.2, -2.8, 0.5}, kDetectorDbscan, 12)};
  const auto fused = FuseDetections(uv, db, {}, cam, config);
  // Only the overlapping pair survives; it is their union and carries the DBSCAN points.
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_TRUE(fused[0].box.min_m().isApprox(Eigen::Vector3d(2.0, -0.3, 0.0)));
  EXPECT_TRUE(fused[0].box.max_m().isApprox(Eigen::Vector3d(2.3, 0.3, 1.2)));
  EXPECT_EQ(fused[0].points_W.size(), 40u);
  EXPECT_EQ(fused[0].detectors, kDetectorUDepth | kDetectorDbscan);
  EXPECT_FALSE(fused[0].is_human);
}

TEST(BoxFusion, YoloMarksPeopleAndFarOnesAreAdded) {
  const DetectorConfig config;  // overwrite distance 3 m, max distance 5 m
  const Eigen::Vector3d cam(0, 0, 0.3);
  const std::vector<DetectedBox> uv = {Detected({2.0, -0.3, 0}, {2.3, 0.3, 1.7}, kDetectorUDepth)};
  const std::vector<DetectedBox> db = {Detected({2.0, -0.3, 0}, {2.3, 0.3, 1.7}, kDetectorDbscan, 30)};
  const std::vector<DetectedBox> yolo = {
      Detected({2.05, -0.25, 0.1}, {2.3, 0.25, 1.7}, kDetectorYolo, 20),  // on the pair
      Detected({1.0, 1.0, 0.1}, {1.3, 1.4, 1.7}, kDetectorYolo, 20),      // 1.5 m, alone: dropped
      Detected({3.8, -1.0, 0.1}, {4.1, -0.6, 1.7}, kDetectorYolo, 20),    // 4 m, alone: added
      Detected({5.5, 0.0, 0.1}, {5.8, 0.4, 1.7}, kDetectorYolo, 20)};     // beyond 5 m: ignored
  const auto fused = FuseDetections(uv, db, yolo, cam, config);
  ASSERT_EQ(fused.size(), 2u);
  EXPECT_TRUE(fused[0].is_human);
  EXPECT_EQ(fused[0].detectors, kDetectorUDepth | kDetectorDbscan | kDetectorYolo);
  EXPECT_TRUE(fused[1].is_human);
  EXPECT_NEAR(fused[1].box.center_m.x(), 3.95, 1e-12);
  EXPECT_EQ(fused[1].detectors, kDetectorYolo);
}

TEST(BoxFusion, UpstreamPersonBoxesCarryNoPoints) {
  // As above: a person on the UV-DBSCAN pair and a far one alone. Ours keeps YOLO-Fusion's
  // points; upstream empties them (§3.6), so the association sees no points and no spread.
  const Eigen::Vector3d cam(0, 0, 0.3);
  const std::vector<DetectedBox> uv = {Detected({2.0, -0.3, 0}, {2.3, 0.3, 1.7}, kDetectorUDepth)};
  const std::vector<DetectedBox> db = {Detected({2.0, -0.3, 0}, {2.3, 0.3, 1.7}, kDetectorDbscan, 30)};
  std::vector<DetectedBox> yolo = {Detected({2.05, -0.25, 0.1}, {2.3, 0.25, 1.7}, kDetectorYolo, 20),
                                   Detected({3.8, -1.0, 0.1}, {4.1, -0.6, 1.7}, kDetectorYolo, 20)};
  for (DetectedBox& y : yolo) y.point_std_m = {0.1, 0.1, 0.4};
  DetectorConfig config;
  for (const DetectedBox& person : FuseDetections(uv, db, yolo, cam, config)) {
    EXPECT_EQ(person.points_W.size(), 20u);
    EXPECT_GT(person.point_std_m.norm(), 0.0);
  }
  config.person_boxes_without_points = true;
  const std::vector<DetectedBox> upstream = FuseDetections(uv, db, yolo, cam, config);
  ASSERT_EQ(upstream.size(), 2u);
  for (const DetectedBox& person : upstream) {
    EXPECT_TRUE(person.is_human);
    EXPECT_TRUE(person.points_W.empty());
    EXPECT_EQ(person.point_std_m, Eigen::Vector3d::Zero());
  }
}

TEST(BoxFusion, AMatchedPersonTakesYoloFusionsBoxOrTheUnion) {
  // The depth detectors merged a person with a table leg 0.45 m behind; YOLO-Fusion did not.
  const Eigen::Vector3d cam(0, 0, 0.3);
  const std::vector<DetectedBox> uv = {Detected({2.0, -0.3, 0}, {2.75, 0.3, 1.7}, kDetectorUDepth)};
  const std::vector<DetectedBox> db = {Detected({2.0, -0.3, 0}, {2.75, 0.3, 1.7}, kDetectorDbscan, 30)};
  const std::vector<DetectedBox> yolo = {Detected({2.0, -0.25, 0.1}, {2.3, 0.25, 1.7}, kDetectorYolo, 20)};
  DetectorConfig config;
  ASSERT_TRUE(config.person_box_from_yolo);  // paper
  auto fused = FuseDetections(uv, db, yolo, cam, config);
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_TRUE(fused[0].is_human);
  EXPECT_EQ(fused[0].detectors, kDetectorUDepth | kDetectorDbscan | kDetectorYolo);
  EXPECT_NEAR(fused[0].box.max_m().x(), 2.3, 1e-12);
  EXPECT_EQ(fused[0].points_W.size(), 20u);
  config.person_box_from_yolo = false;  // upstream
  fused = FuseDetections(uv, db, yolo, cam, config);
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_NEAR(fused[0].box.max_m().x(), 2.75, 1e-12);
  EXPECT_EQ(fused[0].points_W.size(), 30u);
}

}  // namespace
}  // namespace pccbf::pipeline

namespace pccbf::pipeline {
namespace {

// A person at arm's length, cut off by the top of the view: the U-depth box holds the legs
// and the floor-level clutter beside them, DBSCAN only the legs, so the two do not pair; YOLO
// sees the person on the DBSCAN box.
TEST(BoxFusion, ANearPersonConfirmedByOneDepthDetectorIsKeptUnlessUpstream) {
  const Eigen::Vector3d cam(0, 0, 0.3);
  const std::vector<DetectedBox> uv = {Detected({0.6, -0.9, 0}, {1.6, 0.9, 0.4}, kDetectorUDepth)};
  const std::vector<DetectedBox> db = {Detected({0.6, -0.15, 0.1}, {0.9, 0.15, 0.7}, kDetectorDbscan, 25)};
  const std::vector<DetectedBox> yolo = {Detected({0.62, -0.14, 0.1}, {0.9, 0.14, 0.7}, kDetectorYolo, 18),
                                         Detected({1.0, 2.0, 0.1}, {1.3, 2.4, 1.7}, kDetectorYolo, 20)};
  DetectorConfig config;
  ASSERT_TRUE(config.yolo_confirms_single_depth_box);  // paper
  ASSERT_EQ(FuseDetections(uv, db, {}, cam, config).size(), 0u) << "the depth boxes must not pair";
  auto fused = FuseDetections(uv, db, yolo, cam, config);
  // The person on the DBSCAN box; the YOLO box on nothing near the camera is still dropped.
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_TRUE(fused[0].is_human);
  EXPECT_EQ(fused[0].detectors, kDetectorDbscan | kDetectorYolo);
  EXPECT_NEAR(fused[0].box.max_m().x(), 0.9, 1e-12);
  EXPECT_EQ(fused[0].points_W.size(), 18u);
  config.person_box_from_yolo = false;
  fused = FuseDetections(uv, db, yolo, cam, config);
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_EQ(fused[0].points_W.size(), 25u);
  EXPECT_NEAR(fused[0].box.min_m().x(), 0.6, 1e-12);
  config.yolo_confirms_single_depth_box = false;  // upstream
  EXPECT_TRUE(FuseDetections(uv, db, yolo, cam, config).empty());
}


// A walker 4.5 m ahead: DBSCAN boxes him, the U-depth map does not, so nothing pairs. His
// track's box moved on to this frame continues him; a cluster that took in the wall beside him
// does not, nor does DBSCAN's box when no track was there.
TEST(BoxFusion, AnUnpairedDbscanBoxContinuesAMoverWhenItFitsHisFootprint) {
  const Eigen::Vector3d cam(0, 0, 0.3);
  const std::vector<DetectedBox> uv = {Detected({1.0, 1.0, 0}, {2.5, 1.5, 1.9}, kDetectorUDepth)};
  const std::vector<DetectedBox> db = {Detected({4.4, -0.2, 0.1}, {4.75, 0.2, 1.6}, kDetectorDbscan, 30),
                                       Detected({4.0, 0.55, 0.1}, {8.0, 0.75, 2.2}, kDetectorDbscan, 90)};
  const std::vector<Box3> movers = {BoxFromCorners({4.35, -0.2, 0.6}, {4.7, 0.15, 1.4}),
                                    BoxFromCorners({5.0, 0.4, 0.1}, {5.4, 0.8, 1.7})};
  DetectorConfig config;
  ASSERT_TRUE(config.movers_confirm_single_depth_box);  // paper
  ASSERT_TRUE(FuseDetections(uv, db, {}, cam, config).empty()) << "nothing may pair";
  const std::vector<DetectedBox> fused = FuseDetections(uv, db, {}, cam, config, movers);
  ASSERT_EQ(fused.size(), 1u);
  EXPECT_TRUE(fused[0].continues_mover);
  EXPECT_FALSE(fused[0].is_human);
  EXPECT_EQ(fused[0].detectors, kDetectorDbscan);
  EXPECT_NEAR(fused[0].box.max_m().x(), 4.75, 1e-12);
  EXPECT_EQ(fused[0].points_W.size(), 30u);
  config.mover_box_margin_m = 0.0;  // 0.05 m deeper than the mover's box: no longer his
  EXPECT_TRUE(FuseDetections(uv, db, {}, cam, config, movers).empty());
  config.mover_box_margin_m = 10.0;  // only the footprint kept the wall's cluster out
  EXPECT_EQ(FuseDetections(uv, db, {}, cam, config, movers).size(), 2u);
  config = DetectorConfig{};
  config.movers_confirm_single_depth_box = false;  // upstream
  EXPECT_TRUE(FuseDetections(uv, db, {}, cam, config, movers).empty());
}

}  // namespace
}  // namespace pccbf::pipeline
