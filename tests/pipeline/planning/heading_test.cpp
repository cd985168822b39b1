#include "pipeline/planning/heading.hpp"

#include <gtest/gtest.h>

namespace pccbf::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(PlanningHeading, WrapsToMinusPiExclusivePiInclusive) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(-3.0 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(7.0 * 2 * kPi + 0.25), 0.25, 1e-9);
  EXPECT_NEAR(WrapAngle(-3.1 - 3.1), 2 * kPi - 6.2, 1e-12);  // -6.2 rad is 0.083 rad
}

}  // namespace
}  // namespace pccbf::pipeline
