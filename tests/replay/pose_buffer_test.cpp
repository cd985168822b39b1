#include "replay/pose_buffer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pccbf::replay {
namespace {

OdometrySample Sample(TimeNs stamp_ns, double x_m, double yaw_rad, double v_mps) {
  OdometrySample sample;
  sample.stamp_ns = stamp_ns;
  sample.X_WB = Eigen::Translation3d(x_m, 0.5 * x_m, 0.0) * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
  sample.v_B_mps = Eigen::Vector3d(v_mps, 0.0, 0.0);
  sample.has_twist = true;
  return sample;
}

double Yaw(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

TEST(PoseBuffer, InterpolatesPositionVelocityAndHeading) {
  PoseBuffer buffer;
  ASSERT_TRUE(buffer.Add(Sample(1'000'000'000, 1.0, 0.2, 0.4)));
  ASSERT_TRUE(buffer.Add(Sample(1'040'000'000, 2.0, 0.6, 0.8)));
  // A quarter of the way: x = 1.25, yaw = 0.3, v = 0.5.
  const auto pose = buffer.At(1'010'000'000, PoseLookup::kInterpolate);
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->source, PoseSource::kInterpolated);
  EXPECT_NEAR(pose->sample.X_WB.translation().x(), 1.25, 1e-12);
  EXPECT_NEAR(pose->sample.X_WB.translation().y(), 0.625, 1e-12);
  EXPECT_NEAR(Yaw(pose->sample.X_WB), 0.3, 1e-12);
  EXPECT_NEAR(pose->sample.v_B_mps.x(), 0.5, 1e-12);
  EXPECT_EQ(pose->nearest_gap_ns, 10'000'000);
  EXPECT_EQ(pose->sample.stamp_ns, 1'010'000'000);
}

TEST(PoseBuffer, LatestBeforeTakesTheEarlierSample) {
  PoseBuffer buffer;
  ASSERT_TRUE(buffer.Add(Sample(1'000'000'000, 1.0, 0.2, 0.4)));
  ASSERT_TRUE(buffer.Add(Sample(1'040'000'000, 2.0, 0.6, 0.8)));
  const auto pose = buffer.At(1'030'000'000, PoseLookup::kLatestBefore);
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->source, PoseSource::kLatestBefore);
  EXPECT_DOUBLE_EQ(pose->sample.X_WB.translation().x(), 1.0);
  EXPECT_EQ(pose->nearest_gap_ns, 30'000'000);
}

TEST(PoseBuffer, NeverExtrapolatesAndRefusesStampsBeforeTheFirstSample) {
  PoseBuffer buffer;
  EXPECT_FALSE(buffer.At(5, PoseLookup::kInterpolate).has_value());
  ASSERT_TRUE(buffer.Add(Sample(1'000'000'000, 1.0, 0.0, 0.0)));
  EXPECT_FALSE(buffer.At(999'999'999, PoseLookup::kInterpolate).has_value());
  const auto ahead = buffer.At(1'500'000'000, PoseLookup::kInterpolate);
  ASSERT_TRUE(ahead.has_value());
  EXPECT_EQ(ahead->source, PoseSource::kNewest);
  EXPECT_DOUBLE_EQ(ahead->sample.X_WB.translation().x(), 1.0);
  EXPECT_EQ(ahead->nearest_gap_ns, 500'000'000);
  const auto exact = buffer.At(1'000'000'000, PoseLookup::kInterpolate);
  EXPECT_EQ(exact->source, PoseSource::kExact);
}

TEST(PoseBuffer, IgnoresSamplesThatDoNotMoveForwardAndDropsOldOnes) {
  PoseBuffer buffer(/*history_ns=*/100);
  EXPECT_TRUE(buffer.Add(Sample(1000, 1.0, 0.0, 0.0)));
  EXPECT_FALSE(buffer.Add(Sample(1000, 9.0, 0.0, 0.0)));
  EXPECT_FALSE(buffer.Add(Sample(900, 9.0, 0.0, 0.0)));
  EXPECT_TRUE(buffer.Add(Sample(1050, 2.0, 0.0, 0.0)));
  EXPECT_TRUE(buffer.Add(Sample(1150, 3.0, 0.0, 0.0)));
  EXPECT_EQ(buffer.size(), 2u);  // 1000 is more than 100 ns older than 1150.
  EXPECT_FALSE(buffer.At(1000, PoseLookup::kInterpolate).has_value());
}

}  // namespace
}  // namespace pccbf::replay
