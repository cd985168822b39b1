#include "pipeline/perception/voxel_filter.hpp"

#include <gtest/gtest.h>

#include "pipeline/perception/dbscan_detector.hpp"
#include "tests/pipeline/perception/synthetic_depth.hpp"

namespace pccbf::pipeline {
namespace {

void Add(DepthPoints* pts, const Eigen::Vector3d& p, bool hit = true, float depth = 1.0f) {
  pts->points_W.push_back(p);
  pts->is_hit.push_back(hit ? 1 : 0);
  pts->depth_m.push_back(depth);
  pts->pixel_u.push_back(0);
  pts->pixel_v.push_back(0);
}

// 5 points in one voxel, 3 in another, one free ray end, one point below the floor and one
// beyond the depth limit in a third voxel.
DepthPoints ThreeVoxels() {
  DepthPoints pts;
  pts.camera_W = {0.0, 0.0, 0.3};
  for (int k = 0; k < 5; ++k) Add(&pts, {1.01 + 0.01 * k, 0.01, 0.51});
  for (int k = 0; k < 3; ++k) Add(&pts, {2.01, 0.01 + 0.01 * k, 0.51});
  Add(&pts, {2.02, 0.02, 0.52}, false);
  Add(&pts, {1.01, 0.01, 0.05});
  for (int k = 0; k < 4; ++k) Add(&pts, {3.01, 0.01, 0.51 + 0.01 * k}, true, 6.0f);
  return pts;
}

TEST(VoxelFilter, KeepsVoxelsInTheOrderTheyFill) {
  const DepthPoints pts = ThreeVoxels();
  VoxelFilterSettings s;
  s.min_points = 4;
  EXPECT_EQ(FilterVoxels(pts, s).indices, (std::vector<int>{3}));
  s.min_points = 3;
  EXPECT_EQ(FilterVoxels(pts, s).indices, (std::vector<int>{2, 7}));
  s.range_half_m = 1.5;  // The 2 m voxel leaves the cube around the camera.
  EXPECT_EQ(FilterVoxels(pts, s).indices, (std::vector<int>{2}));
}

TEST(VoxelFilter, RepresentsAVoxelByItsFillingPointOrItsCentroid) {
  const DepthPoints pts = ThreeVoxels();
  VoxelFilterSettings s;
  s.min_points = 3;
  s.representative = VoxelRepresentative::kFillingPoint;
  FilteredPoints kept = FilterVoxels(pts, s);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_TRUE(kept.points_W[0].isApprox(Eigen::Vector3d(1.03, 0.01, 0.51)));
  s.representative = VoxelRepresentative::kCentroid;
  kept = FilterVoxels(pts, s);
  ASSERT_EQ(kept.size(), 2u);
  // All five points of the first voxel count, not only the three that filled it; the free
  // ray end in the second voxel does not.
  EXPECT_TRUE(kept.points_W[0].isApprox(Eigen::Vector3d(1.03, 0.01, 0.51)));
  EXPECT_TRUE(kept.points_W[1].isApprox(Eigen::Vector3d(2.01, 0.02, 0.51)));
  EXPECT_EQ(kept.indices, (std::vector<int>{2, 7}));
}

TEST(VoxelFilter, TheRangeFractionScalesTheCountWithWhatAFaceGives) {
  // 100 samples per radian: a 0.1 m face squarely in view gives (10 / d)^2 points at d m.
  EXPECT_EQ(VoxelCountThreshold(15, 0.0, 0.1, 4.0, 100.0), 15);  // Fixed count.
  EXPECT_EQ(VoxelCountThreshold(15, 0.3, 0.1, 1.0, 100.0), 15);  // 100 there: the count holds.
  EXPECT_EQ(VoxelCountThreshold(15, 0.3, 0.1, 2.5, 100.0), 5);   // ceil(0.3 x 16)
  EXPECT_EQ(VoxelCountThreshold(15, 0.3, 0.1, 20.0, 100.0), 1);  // Never below one.
}

TEST(VoxelFilter, TheRangeFractionKeepsAFarFaceAndDropsAStrayPoint) {
  // At 4 m with 100 samples per radian a face gives 6.25 points per voxel; a stray return gives 1.
  DepthPoints pts;
  pts.camera_W = {0.0, 0.0, 0.55};
  pts.samples_per_radian = 100.0;
  for (int k = 0; k < 6; ++k) Add(&pts, {4.01, 0.01 + 0.015 * k, 0.51}, true, 4.0f);
  Add(&pts, {4.01, 0.31, 0.51}, true, 4.0f);
  VoxelFilterSettings s;
  s.min_points = 15;
  EXPECT_EQ(FilterVoxels(pts, s).size(), 0u);
  s.range_fraction = 0.3;  // ceil(0.3 x 6.25) = 2 points.
  EXPECT_EQ(FilterVoxels(pts, s).indices, (std::vector<int>{1}));
}

// A wall 8 m ahead, beyond the detector's 5 m: the paper skips its returns. Clamped to 5 m (upstream's
// rule), they pile up on a plane, and the range-normalised count lets them through as a wall
// that is not there, which DBSCAN then boxes. Upstream's fixed 15 points per voxel drops them.
TEST(VoxelFilter, ReturnsBeyondTheDetectorsRangeMakeNoPhantomWallAtItsEdge) {
  const CameraModel camera = testing::TestCamera(640, 360, 264.0, 0.3);
  const Box3 wall{Eigen::Vector3d(8.0, 0.0, 1.5), Eigen::Vector3d(0.2, 20.0, 3.0)};
  // Turned 0.5 rad, so that the clamped returns lie inside the detector's cube, not on its face.
  const Eigen::Isometry3d X_WC = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) * camera.X_BC;
  const DepthFrame frame = testing::RenderDepth(camera, X_WC, {wall});
  const CameraConfig camera_config;
  const auto kept = [&](const DetectorConfig& detector) {
    const DepthPoints points =
        ProjectDepth(frame, camera.intrinsics, X_WC, DetectorDepthSampling(detector, camera_config));
    return FilterVoxels(points, DetectorVoxelFilterSettings(detector, camera_config));
  };
  const DetectorConfig paper;
  EXPECT_EQ(kept(paper).size(), 0u);

  DetectorConfig clamped = paper;
  clamped.too_far = DepthPixelRule::kClamp;
  const FilteredPoints phantom = kept(clamped);
  ASSERT_GT(phantom.size(), 50u);
  for (const Eigen::Vector3d& p : phantom.points_W) EXPECT_NEAR((X_WC.inverse() * p).z(), 5.0, 0.1);
  EXPECT_FALSE(DetectDbscanBoxes(phantom.points_W, clamped).empty());

  DetectorConfig upstream = clamped;
  upstream.voxel_range_fraction = 0.0;
  EXPECT_EQ(kept(upstream).size(), 0u);
}

}  // namespace
}  // namespace pccbf::pipeline
