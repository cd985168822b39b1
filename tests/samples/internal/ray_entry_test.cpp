#include "samples/internal/ray_entry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pccbf::samples::internal {
namespace {

SolidPart PartAt(SolidPart::Shape shape, const Eigen::Vector3d& size_m, const Eigen::Vector3d& centre_m,
                 double yaw_rad = 0.0) {
  SolidPart part;
  part.shape = shape;
  part.size_m = size_m;
  part.X_WP = Eigen::Isometry3d::Identity();
  part.X_WP.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  part.X_WP.translation() = centre_m;
  return part;
}

TEST(RayEntry, EntersABoxAtItsNearFace) {
  const SolidPart box = PartAt(SolidPart::Shape::kBox, {1, 2, 2}, {5, 0, 1});
  EXPECT_NEAR(RayEntry(box, {0, 0, 1}, {1, 0, 0}), 4.5, 1e-12);
  // The direction's length scales t.
  EXPECT_NEAR(RayEntry(box, {0, 0, 1}, {2, 0, 0}), 2.25, 1e-12);
  // Inside: 0. Pointing away, or passing above: a miss.
  EXPECT_EQ(RayEntry(box, {5, 0, 1}, {1, 0, 0}), 0.0);
  EXPECT_TRUE(std::isinf(RayEntry(box, {0, 0, 1}, {-1, 0, 0})));
  EXPECT_TRUE(std::isinf(RayEntry(box, {0, 0, 2.5}, {1, 0, 0})));
}

TEST(RayEntry, FollowsTheBoxYaw) {
  // A 0.2 x 2 m board turned by 90 deg lies along x from 4 to 6 m, 0.2 m thick in y.
  const SolidPart board = PartAt(SolidPart::Shape::kBox, {0.2, 2, 1}, {5, 0, 0.5}, M_PI / 2);
  EXPECT_NEAR(RayEntry(board, {0, 0, 0.5}, {1, 0, 0}), 4.0, 1e-9);
  EXPECT_NEAR(RayEntry(board, {5, -3, 0.5}, {0, 1, 0}), 2.9, 1e-9);
  // Unturned it would span y in [-1, 1] at x = 5; turned, y = 0.5 passes beside it.
  EXPECT_TRUE(std::isinf(RayEntry(board, {0, 0.5, 0.5}, {1, 0, 0})));
}

TEST(RayEntry, EntersACylinderThroughItsSideOrItsTop) {
  const SolidPart cylinder = PartAt(SolidPart::Shape::kCylinder, {1, 1, 2}, {5, 0, 1});
  EXPECT_NEAR(RayEntry(cylinder, {0, 0, 1}, {1, 0, 0}), 4.5, 1e-12);
  // 0.3 m off the axis: the side is sqrt(0.25 - 0.09) = 0.4 m before the centre.
  EXPECT_NEAR(RayEntry(cylinder, {0, 0.3, 1}, {1, 0, 0}), 4.6, 1e-12);
  // From above, down the axis: the top at z = 2.
  EXPECT_NEAR(RayEntry(cylinder, {5, 0, 3}, {0, 0, -1}), 1.0, 1e-12);
  // Through the corner of its square hull, 0.64 m from the axis at the closest: a miss.
  EXPECT_TRUE(std::isinf(RayEntry(cylinder, {3.45, 2.45, 1}, {1, -1, 0})));
  // Under it: a miss.
  EXPECT_TRUE(std::isinf(RayEntry(cylinder, {0, 0, -0.5}, {1, 0, 0})));
}

}  // namespace
}  // namespace pccbf::samples::internal
