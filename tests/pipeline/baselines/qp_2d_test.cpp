#include "pipeline/baselines/qp_2d.hpp"

#include <gtest/gtest.h>

namespace pccbf::pipeline {
namespace {

TEST(BaselinesQp2d, InactiveConstraintsLeaveTheReference) {
  const Qp2dSolution s = SolveQp2d({0.7, -0.3}, {1.0, 0.1}, {{{1.0, 0.0}, 0.0}, {{0.0, 1.0}, -1.2}});
  ASSERT_TRUE(s.feasible);
  EXPECT_EQ(s.u, Eigen::Vector2d(0.7, -0.3));
  EXPECT_TRUE(s.active.empty());
}

TEST(BaselinesQp2d, OneActiveConstraintIsTheWeightedProjection) {
  // min (v - 1)^2 + 0.25 w^2 s.t. -v - w >= -0.5 (v + w <= 0.5). KKT: 2 (v - 1) = -l,
  // 0.5 w = -l, v + w = 0.5 -> v - 1 = w / 4 -> 1.25 w = -0.5: w = -0.4, v = 0.9.
  const Qp2dSolution s = SolveQp2d({1.0, 0.0}, {1.0, 0.25}, {{{-1.0, -1.0}, -0.5}});
  ASSERT_TRUE(s.feasible);
  EXPECT_NEAR(s.u.x(), 0.9, 1e-12);
  EXPECT_NEAR(s.u.y(), -0.4, 1e-12);
  EXPECT_EQ(s.active, std::vector<int>{0});
}

TEST(BaselinesQp2d, TwoActiveConstraintsMeetAtTheCorner) {
  // The reference (1, 1) lies beyond v <= 0.3 and w <= -0.2: the corner (0.3, -0.2).
  const Qp2dSolution s =
      SolveQp2d({1.0, 1.0}, {1.0, 1.0}, {{{-1.0, 0.0}, -0.3}, {{0.0, -1.0}, 0.2}, {{1.0, 0.0}, -5.0}});
  ASSERT_TRUE(s.feasible);
  EXPECT_NEAR(s.u.x(), 0.3, 1e-12);
  EXPECT_NEAR(s.u.y(), -0.2, 1e-12);
  EXPECT_EQ(s.active, (std::vector<int>{0, 1}));
}

TEST(BaselinesQp2d, DisjointHalfPlanesAreInfeasible) {
  // v >= 1 and v <= 0.
  const Qp2dSolution s = SolveQp2d({0.5, 0.0}, {1.0, 1.0}, {{{1.0, 0.0}, 1.0}, {{-1.0, 0.0}, 0.0}});
  EXPECT_FALSE(s.feasible);
  EXPECT_EQ(s.u, Eigen::Vector2d(0.5, 0.0));
}

}  // namespace
}  // namespace pccbf::pipeline
