#include "samples/stereo_depth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/error.hpp"

namespace pccbf::samples {
namespace {

// An atypical size.
constexpr int kWidth = 192;
constexpr int kHeight = 97;

// A grey texture of blobs a few pixels wide (a seeded random field, smoothed), in BGR8.
ColorFrame Texture(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> field(kWidth * kHeight);
  for (double& value : field) value = uniform(rng);
  ColorFrame image;
  image.width_px = kWidth;
  image.height_px = kHeight;
  image.bgr.resize(field.size() * 3);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      double sum = 0.0;  // A 3x3 mean: features of about 2 px.
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          sum += field[std::clamp(v + dv, 0, kHeight - 1) * kWidth + std::clamp(u + du, 0, kWidth - 1)];
        }
      }
      const auto value = static_cast<std::uint8_t>(40.0 + 170.0 * sum / 9.0);
      for (int c = 0; c < 3; ++c) image.bgr[3 * (v * kWidth + u) + c] = value;
    }
  }
  return image;
}

// The right view of `left` for a fronto-parallel surface at disparity d: right(u) = left(u + d).
ColorFrame ShiftedRight(const ColorFrame& left, int d) {
  ColorFrame right = left;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const int source = std::min(u + d, kWidth - 1);
      for (int c = 0; c < 3; ++c) right.bgr[3 * (v * kWidth + u) + c] = left.bgr[3 * (v * kWidth + source) + c];
    }
  }
  return right;
}

// A left image of smooth random waves (wavelengths 5-16 px) and its right view exactly
// `disparity_px` (fractional) to the left: right(u) = left(u + d), drawn from the same waves.
std::pair<ColorFrame, ColorFrame> WavePair(double disparity_px) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  struct Wave {
    double kx, ky, phase;
  };
  std::vector<Wave> waves(12);
  for (Wave& wave : waves) {
    const double length_px = 5.0 + 11.0 * uniform(rng);
    const double angle = 2.0 * M_PI * uniform(rng);
    wave = {2.0 * M_PI / length_px * std::cos(angle), 2.0 * M_PI / length_px * std::sin(angle),
            2.0 * M_PI * uniform(rng)};
  }
  const auto draw = [&waves](double shift_px) {
    ColorFrame image;
    image.width_px = kWidth;
    image.height_px = kHeight;
    image.bgr.resize(kWidth * kHeight * 3);
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        double sum = 0.0;
        for (const Wave& wave : waves) sum += std::sin(wave.kx * (u + shift_px) + wave.ky * v + wave.phase);
        const auto value = static_cast<std::uint8_t>(std::lround(128.0 + 25.0 * sum));
        for (int c = 0; c < 3; ++c) image.bgr[3 * (v * kWidth + u) + c] = value;
      }
    }
    return image;
  };
  return {draw(0.0), draw(disparity_px)};
}

StereoDepthConfig SmallConfig() {
  StereoDepthConfig config;
  config.num_disparities = 32;
  return config;
}

std::string ErrorOf(const StereoDepthConfig& config) {
  try {
    config.Validate("simulator.stereo");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(StereoDepthConfig, DefaultsAreValidAndBadValuesAreNamed) {
  EXPECT_EQ(ErrorOf(StereoDepthConfig{}), "");
  StereoDepthConfig config;
  config.num_disparities = 40;
  EXPECT_EQ(ErrorOf(config), "invalid parameter: simulator.stereo.num_disparities = 40: must be a multiple of 16");
  config = StereoDepthConfig{};
  config.block_size_px = 4;
  EXPECT_EQ(ErrorOf(config), "invalid parameter: simulator.stereo.block_size_px = 4: must be odd");
  config = StereoDepthConfig{};
  config.image_noise_dn = -1.0;
  EXPECT_NE(ErrorOf(config).find("simulator.stereo.image_noise_dn = -1"), std::string::npos) << ErrorOf(config);
}

TEST(StereoDepthConfig, ZedConfidenceMapsOntoTheFilters) {
  using LrCheck = StereoDepthConfig::LrCheck;
  StereoDepthConfig config;
  ApplyZedConfidence(100, &config);  // Keeps every match.
  EXPECT_EQ(config.uniqueness_ratio, 0);
  EXPECT_EQ(config.speckle_window_px, 0);
  EXPECT_EQ(config.lr_check, LrCheck::kOff);
  ApplyZedConfidence(50, &config);  // The ROS wrapper's default: 15 * 50 / 100 = 7.5 -> 8.
  EXPECT_EQ(config.uniqueness_ratio, 8);
  EXPECT_EQ(config.speckle_window_px, 100);
  EXPECT_EQ(config.lr_check, LrCheck::kOpenCv);
  EXPECT_EQ(config.lr_max_diff_px, 2);
  ApplyZedConfidence(1, &config);
  EXPECT_EQ(config.uniqueness_ratio, 15);
  EXPECT_EQ(config.speckle_window_px, 198);
  EXPECT_EQ(config.lr_max_diff_px, 1);
  EXPECT_NO_THROW(config.Validate());
  try {
    ApplyZedConfidence(0, &config);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "ZED confidence threshold must be in 1..100, got 0");
  }
}

TEST(ExposeAndAddNoise, GainAndNoiseHaveTheirSizeAndFollowTheSeed) {
  StereoDepthConfig config;
  config.exposure = 1.2;
  config.image_noise_dn = 4.0;
  ColorFrame flat;
  flat.width_px = kWidth;
  flat.height_px = kHeight;
  flat.bgr.assign(kWidth * kHeight * 3, 100);
  ColorFrame a = flat;
  ExposeAndAddNoise(config, 9, 3, 0, &a);
  double sum = 0.0;
  double sum_sq = 0.0;
  for (const std::uint8_t value : a.bgr) {
    sum += value;
    sum_sq += static_cast<double>(value) * value;
  }
  const double n = static_cast<double>(a.bgr.size());
  const double mean = sum / n;
  // 1.2 * 100 = 120; the standard deviation is sqrt(4^2 + 1/12) for the rounding: 4.01.
  EXPECT_NEAR(mean, 120.0, 0.1);
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 4.01, 0.1);
  ColorFrame again = flat;
  ExposeAndAddNoise(config, 9, 3, 0, &again);
  EXPECT_EQ(again.bgr, a.bgr);
  ColorFrame right = flat;
  ExposeAndAddNoise(config, 9, 3, 1, &right);
  EXPECT_NE(right.bgr, a.bgr);
  ColorFrame next = flat;
  ExposeAndAddNoise(config, 9, 4, 0, &next);
  EXPECT_NE(next.bgr, a.bgr);
}

TEST(StereoMatcher, FindsTheDisparityOfAShiftedPairAndItsDepth) {
  StereoMatcher matcher(SmallConfig());
  const ColorFrame left = Texture(5);
  const ColorFrame right = ShiftedRight(left, 7);
  const std::vector<float> disparity = matcher.ComputeDisparity(left, right);
  ASSERT_EQ(disparity.size(), static_cast<std::size_t>(kWidth * kHeight));
  int valid = 0;
  int inside = 0;
  for (int v = 3; v < kHeight - 3; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const float d = disparity[v * kWidth + u];
      if (u < 10) continue;  // Its match, or the window around it, lies left of the right image.
      if (u >= kWidth - 8) continue;  // The shifted image repeats its last column here.
      ++inside;
      if (std::isnan(d)) continue;
      ++valid;
      EXPECT_NEAR(d, 7.0, 0.25) << u << "," << v;
    }
  }
  EXPECT_GT(valid, 0.9 * inside);
  // z = fx * b / d: 100 px * 0.1 m / 7 px.
  DepthFrame depth;
  matcher.ComputeDepth(left, right, 100.0, 0.1, 0.3, 10.0, &depth);
  EXPECT_EQ(depth.width_px, kWidth);
  EXPECT_EQ(depth.height_px, kHeight);
  EXPECT_NEAR(depth.at(100, 50), 10.0 / 7.0, 0.05);
  // Beyond max_range_m it is the ZED's "too far" (+inf), nearer than min_range_m "too near" (-inf).
  matcher.ComputeDepth(left, right, 100.0, 0.1, 0.3, 1.0, &depth);
  EXPECT_EQ(depth.at(100, 50), std::numeric_limits<float>::infinity());
  matcher.ComputeDepth(left, right, 100.0, 0.1, 2.0, 10.0, &depth);
  EXPECT_EQ(depth.at(100, 50), -std::numeric_limits<float>::infinity());
}

// SGBM's parabola pulls a disparity of 7.3 px toward 7 ("pixel locking"); the refinement on
// the images removes that bias.
TEST(StereoMatcher, SubPixelRefinementRemovesPixelLocking) {
  const auto [left, right] = WavePair(7.3);
  const auto mean_error = [&left = left, &right = right](int iterations) {
    StereoDepthConfig config = SmallConfig();
    config.subpixel_iterations = iterations;
    StereoMatcher matcher(config);
    const std::vector<float> disparity = matcher.ComputeDisparity(left, right);
    double sum = 0.0;
    int count = 0;
    for (int v = 3; v < kHeight - 3; ++v) {
      for (int u = 12; u < kWidth - 3; ++u) {
        const float d = disparity[v * kWidth + u];
        if (std::isnan(d)) continue;
        sum += d - 7.3;
        ++count;
      }
    }
    EXPECT_GT(count, (kHeight - 6) * (kWidth - 15) * 9 / 10) << iterations;
    return sum / count;
  };
  const double locked = mean_error(0);
  const double refined = mean_error(2);
  EXPECT_LT(locked, -0.08);
  EXPECT_LT(std::abs(refined), 0.03);
}

TEST(StereoMatcher, APlainImageHasNoDepth) {
  StereoDepthConfig config = SmallConfig();
  ColorFrame plain;
  plain.width_px = kWidth;
  plain.height_px = kHeight;
  plain.bgr.assign(kWidth * kHeight * 3, 128);
  ColorFrame left = plain;
  ColorFrame right = plain;
  ExposeAndAddNoise(config, 1, 0, 0, &left);
  ExposeAndAddNoise(config, 1, 0, 1, &right);
  StereoMatcher matcher(config);
  const std::vector<float> disparity = matcher.ComputeDisparity(left, right);
  const auto valid = std::count_if(disparity.begin(), disparity.end(), [](float d) { return !std::isnan(d); });
  EXPECT_LT(valid, static_cast<long>(disparity.size() / 100)) << valid;  // Under 1 %.
  // Without the texture test, the matcher makes up disparities from the noise.
  config.min_texture_dn = 0.0;
  StereoMatcher unfiltered(config);
  const std::vector<float> made_up = unfiltered.ComputeDisparity(left, right);
  EXPECT_GT(std::count_if(made_up.begin(), made_up.end(), [](float d) { return !std::isnan(d); }), 10 * valid);
}

// The checks remove the matches of pixels the right camera cannot see: a band of the
// background beside a nearer patch.
TEST(StereoMatcher, LeftRightChecksRemoveOccludedMatches) {
  const ColorFrame background = Texture(11);
  const ColorFrame patch = Texture(12);
  // Left: the background at disparity 4 with a patch at disparity 20 in columns 90..139.
  ColorFrame left = background;
  ColorFrame right = ShiftedRight(background, 4);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 90; u < 140; ++u) {
      for (int c = 0; c < 3; ++c) {
        left.bgr[3 * (v * kWidth + u) + c] = patch.bgr[3 * (v * kWidth + u) + c];
        right.bgr[3 * (v * kWidth + u - 20) + c] = patch.bgr[3 * (v * kWidth + u) + c];
      }
    }
  }
  // Columns 74..89 of the left image show background the patch hides from the right camera.
  const auto occluded_matches = [&](StereoDepthConfig::LrCheck check) {
    StereoDepthConfig config = SmallConfig();
    config.lr_check = check;
    config.uniqueness_ratio = 0;
    config.speckle_window_px = 0;
    StereoMatcher matcher(config);
    const std::vector<float> disparity = matcher.ComputeDisparity(left, right);
    int count = 0;
    for (int v = 3; v < kHeight - 3; ++v) {
      for (int u = 76; u < 88; ++u) count += std::isnan(disparity[v * kWidth + u]) ? 0 : 1;
    }
    return count;
  };
  const int without = occluded_matches(StereoDepthConfig::LrCheck::kOff);
  EXPECT_GT(without, 500);  // Nearly all 12 x 91.
  EXPECT_LT(occluded_matches(StereoDepthConfig::LrCheck::kOpenCv), without / 2);
  EXPECT_LT(occluded_matches(StereoDepthConfig::LrCheck::kTwoWay), without / 4);
}

TEST(StereoMatcher, OneThreadGivesTheSameBytesAsAll) {
  StereoDepthConfig config = SmallConfig();
  config.lr_check = StereoDepthConfig::LrCheck::kTwoWay;
  const ColorFrame left = Texture(21);
  const ColorFrame right = ShiftedRight(left, 9);
  StereoMatcher matcher(config);
  const std::vector<float> all_threads = matcher.ComputeDisparity(left, right);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const std::vector<float> one_thread = matcher.ComputeDisparity(left, right);
  cv::setNumThreads(threads);
  ASSERT_EQ(one_thread.size(), all_threads.size());
  EXPECT_EQ(std::memcmp(one_thread.data(), all_threads.data(), one_thread.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace pccbf::samples
