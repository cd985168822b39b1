#include "samples/camera_bench.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::samples {
namespace {

// Two distances, one frame each, no speed run: real renders and real SGBM, a few seconds.
CameraBenchConfig SmallBench() {
  CameraBenchConfig config;
  config.distances_m = {1.0, 4.0};
  config.num_frames = 1;
  config.speed_frames = 0;
  return config;
}

TEST(CameraBench, WallErrorsFollowTheStereoModelAndTheChecksRemoveFlyingPoints) {
  const CameraBenchResult r = RunCameraBench(SmallBench());
  EXPECT_EQ(r.fx_px, 264.0);
  EXPECT_EQ(r.baseline_m, 0.12);
  ASSERT_EQ(r.walls.size(), 2u);
  // sigma_d pools the two distances' disparity RMS; a ZED-like matcher is at 0.05..0.5 px.
  EXPECT_NEAR(r.sigma_d_px,
              std::sqrt(0.5 * (r.walls[0].disparity_rms_px * r.walls[0].disparity_rms_px +
                               r.walls[1].disparity_rms_px * r.walls[1].disparity_rms_px)),
              1e-12);
  EXPECT_GT(r.sigma_d_px, 0.05);
  EXPECT_LT(r.sigma_d_px, 0.5);
  for (const WallErrorRow& row : r.walls) {
    const double z = row.distance_m;
    EXPECT_GT(row.num_wall_pixels, 100000) << z;
    EXPECT_GT(row.valid_fraction, 0.7) << z;
    EXPECT_LT(row.outlier_fraction, 0.01) << z;
    EXPECT_LT(std::abs(row.bias_m), 0.02 * z) << z;
    EXPECT_LT(row.rms_m, 0.02 * z) << z;
    EXPECT_GE(row.all_rms_m, row.rms_m) << z;
    EXPECT_NEAR(row.sigma_z_m, z * z * r.sigma_d_px / (264.0 * 0.12), 1e-12) << z;
  }
  // Depth error grows with range.
  EXPECT_GT(r.walls[1].rms_m, 2.0 * r.walls[0].rms_m);
  EXPECT_GT(r.plain_wall_invalid_fraction, 0.9);
  ASSERT_EQ(r.flying.size(), 3u);
  EXPECT_EQ(r.flying[0].lr_check, StereoDepthConfig::LrCheck::kOff);
  EXPECT_EQ(r.flying[2].lr_check, StereoDepthConfig::LrCheck::kTwoWay);
  EXPECT_GT(r.flying[0].flying, 50);
  EXPECT_LT(r.flying[1].flying, 0.6 * r.flying[0].flying);
  EXPECT_LT(r.flying[2].flying, 0.5 * r.flying[0].flying);
  for (const FlyingPoints& f : r.flying) {
    EXPECT_EQ(f.band_pixels, r.flying[0].band_pixels);  // The same band every time.
    EXPECT_LE(f.valid_pixels, f.band_pixels);
  }
  EXPECT_EQ(r.speed_frames, 0);
}

TEST(CameraBench, SpeedRunHashesItsFramesAndImagesAreWritten) {
  const testing::TempDir dir;
  CameraBenchConfig config = SmallBench();
  config.distances_m = {2.0};
  config.speed_frames = 3;
  config.image_dir = dir.path().string();
  const CameraBenchResult a = RunCameraBench(config);
  EXPECT_EQ(a.speed_frames, 2);
  EXPECT_GT(a.speed_ms_per_frame, 0.0);
  config.image_dir.clear();
  EXPECT_EQ(RunCameraBench(config).output_hash, a.output_hash);
  for (const std::string name : {"wall_2.0m", "plain_wall", "box_lr_off", "box_lr_two_way", "comparison"}) {
    const cv::Mat left = cv::imread((dir / (name + "_left.png")).string());
    const cv::Mat depth = cv::imread((dir / (name + "_depth.png")).string());
    EXPECT_EQ(left.cols, 640) << name;
    EXPECT_EQ(depth.rows, 360) << name;
  }
}

TEST(CameraBench, RejectsABadConfig) {
  CameraBenchConfig config = SmallBench();
  config.num_frames = 0;
  try {
    RunCameraBench(config);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_NE(std::string(e.what()).find("num_frames >= 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pccbf::samples
