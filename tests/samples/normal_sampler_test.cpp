#include "samples/internal/normal_sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pccbf::samples::internal {
namespace {

// Moments and tail shares of 400 000 samples against N(0, 1); the tolerances are about five
// standard errors of each estimate.
TEST(NormalSampler, SamplesHaveStandardNormalMomentsAndTails) {
  const NormalSampler normal;
  std::mt19937_64 rng(20251213);
  const int n = 400000;
  double sum = 0.0;
  double sum_sq = 0.0;
  double sum_4 = 0.0;
  int above_1 = 0;
  int below_minus_2 = 0;
  int beyond_3 = 0;
  int beyond_tail_start = 0;  // |x| > 3.4426, drawn by the tail branch.
  for (int i = 0; i < n; ++i) {
    const double x = normal(rng);
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
    above_1 += x > 1.0 ? 1 : 0;
    below_minus_2 += x < -2.0 ? 1 : 0;
    beyond_3 += std::abs(x) > 3.0 ? 1 : 0;
    beyond_tail_start += std::abs(x) > 3.442619855899 ? 1 : 0;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.008);
  EXPECT_NEAR(sum_sq / n, 1.0, 0.012);
  EXPECT_NEAR(sum_4 / n, 3.0, 0.06);
  EXPECT_NEAR(above_1 / static_cast<double>(n), 0.158655, 0.003);
  EXPECT_NEAR(below_minus_2 / static_cast<double>(n), 0.022750, 0.0012);
  EXPECT_NEAR(beyond_3 / static_cast<double>(n), 0.002700, 0.0004);
  // P(|x| > 3.4426) = 5.76e-4: about 230 samples.
  EXPECT_GT(beyond_tail_start, 150);
  EXPECT_LT(beyond_tail_start, 320);
}

TEST(NormalSampler, SameSeedSameSequence) {
  const NormalSampler normal;
  std::mt19937_64 a(5);
  std::mt19937_64 b(5);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(normal(a), normal(b));
}

TEST(NormalSampler, UniformIsInTheHalfOpenUnitInterval) {
  std::mt19937_64 rng(9);
  double low = 1.0;
  double high = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double u = NormalSampler::Uniform(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    low = std::min(low, u);
    high = std::max(high, u);
  }
  EXPECT_LT(low, 1e-3);
  EXPECT_GT(high, 1.0 - 1e-3);
}

}  // namespace
}  // namespace pccbf::samples::internal
