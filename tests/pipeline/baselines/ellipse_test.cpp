#include "pipeline/baselines/ellipse.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pccbf::pipeline {
namespace {

double Level(const Eigen::Matrix2d& M, const Eigen::Vector2d& c, const Eigen::Vector2d& p) {
  return (p - c).dot(M * (p - c));
}

TEST(BaselinesEllipse, FitContainsEveryPointAndFollowsTheClusterAxis) {
  // Points along a segment at 30 degrees, 1.4 m long, 0.06 m wide: the major axis lies along
  // it, and every point is inside the (uninflated) ellipse.
  const double yaw = 0.5235987755982988;
  const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d across(-along.y(), along.x());
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 14; ++i) {
    for (const double w : {-0.03, 0.03})
      points.push_back(Eigen::Vector2d(2.0, -1.0) + (0.1 * i - 0.7) * along + w * across);
  }
  const Ellipse e = FitEllipse(points, 0.05);
  EXPECT_NEAR(std::abs(std::cos(e.yaw_rad - yaw)), 1.0, 1e-9);
  EXPECT_NEAR(e.centre_m.x(), 2.0, 1e-12);
  EXPECT_NEAR(e.centre_m.y(), -1.0, 1e-12);
  EXPECT_GT(e.semi_axes_m.x(), 0.7);
  EXPECT_GE(e.semi_axes_m.x(), e.semi_axes_m.y());
  const Eigen::Matrix2d M = EllipseMetric(e, 0.0);
  for (const Eigen::Vector2d& p : points) EXPECT_LE(Level(M, e.centre_m, p), 1.0 + 1e-12);
}

TEST(BaselinesEllipse, OnePointIsACircleOfPad) {
  const Ellipse e = FitEllipse({{3.0, 4.0}}, 0.05);
  EXPECT_DOUBLE_EQ(e.semi_axes_m.x(), 0.05);
  EXPECT_DOUBLE_EQ(e.semi_axes_m.y(), 0.05);
}

TEST(BaselinesEllipse, InflatedMetricKeepsTheInflationDistance) {
  // A 1.0 x 0.4 ellipse turned by 0.7 rad, inflated by 0.333: a point 0.333 m beyond the end of
  // the major axis sits on the inflated curve, one 0.3 m beyond is inside.
  Ellipse e;
  e.centre_m = {1.0, 2.0};
  e.semi_axes_m = {1.0, 0.4};
  e.yaw_rad = 0.7;
  const Eigen::Matrix2d M = EllipseMetric(e, 0.333);
  const Eigen::Vector2d axis(std::cos(0.7), std::sin(0.7));
  EXPECT_NEAR(Level(M, e.centre_m, e.centre_m + 1.333 * axis), 1.0, 1e-12);
  EXPECT_LT(Level(M, e.centre_m, e.centre_m + 1.3 * axis), 1.0);
  const Eigen::Vector2d minor(-axis.y(), axis.x());
  EXPECT_NEAR(Level(M, e.centre_m, e.centre_m + 0.733 * minor), 1.0, 1e-12);
}

TEST(BaselinesEllipse, RectangleEllipsePassesThroughTheCorners) {
  // A pedestrian's 0.5 x 0.4 m box: its corners lie on the ellipse.
  const Ellipse e = EllipseAroundRectangle({0.0, 0.0}, {0.5, 0.4}, 0.05);
  const Eigen::Matrix2d M = EllipseMetric(e, 0.0);
  EXPECT_NEAR(Level(M, e.centre_m, {0.25, 0.2}), 1.0, 1e-12);
  EXPECT_NEAR(Level(M, e.centre_m, {-0.25, 0.2}), 1.0, 1e-12);
}

}  // namespace
}  // namespace pccbf::pipeline
