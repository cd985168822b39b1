#include "pipeline/perception/voxel_filter.hpp"

#include <gtest/gtest.h>

namespace pccbf::pipeline {
namespace {

void Add(DepthPoints* pts, const Eigen::Vector3d& p, bool hit = true, float depth = 1.0f) {
  pts->points_W.push_back(p);
  pts->is_hit.push_back(hit ? 1 : 0);
  pts->depth_m.push_back(depth);
  pts->pixel_u.push_back(0);
  pts->pixel_v.push_back(0);
}

TEST(VoxelFilter, EmitsThePointThatFillsAVoxel) {
  DepthPoints pts;
  pts.camera_W = {0.0, 0.0, 0.3};
  // 5 points in one voxel (min_points 4: the 4th is emitted), 3 in another (none), one free
  // ray end, one point below the floor and one beyond the depth limit in a third voxel.
  for (int k = 0; k < 5; ++k) Add(&pts, {1.01 + 0.01 * k, 0.01, 0.51});
  for (int k = 0; k < 3; ++k) Add(&pts, {2.01, 0.01 + 0.01 * k, 0.51});
  Add(&pts, {2.02, 0.02, 0.52}, false);
  Add(&pts, {1.01, 0.01, 0.05});
  for (int k = 0; k < 4; ++k) Add(&pts, {3.01, 0.01, 0.51 + 0.01 * k}, true, 6.0f);
  VoxelFilterSettings s;
  s.min_points = 4;
  EXPECT_EQ(VoxelFilterIndices(pts, s), (std::vector<int>{3}));
  s.min_points = 3;
  EXPECT_EQ(VoxelFilterIndices(pts, s), (std::vector<int>{2, 7}));
  s.range_half_m = 1.5;  // The 2 m voxel leaves the cube around the camera.
  EXPECT_EQ(VoxelFilterIndices(pts, s), (std::vector<int>{2}));
}

}  // namespace
}  // namespace pccbf::pipeline
