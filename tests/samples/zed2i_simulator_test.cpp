#include "samples/zed2i_simulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/params/param_table.hpp"
#include "render/scene_renderer.hpp"
#include "samples/scenario.hpp"
#include "samples/scene.hpp"

namespace pccbf::samples {
namespace {

// A small, atypical camera 0.5 m above the floor on the base origin, looking along +x at a
// wall whose front face is at x = 2.95 (the wall is 0.1 m thick, centred on x = 3).
std::string WallWorld(double wall_x_m) {
  return "name: wall\n"
         "robot: {profile: jackal, goal_m: [5, 0]}\n"
         "camera:\n"
         "  intrinsics: {width_px: 161, height_px: 97, fx_px: 120, fy_px: 110, cx_px: 80.3, "
         "cy_px: 47.6}\n"
         "  mount: {position_m: [0, 0, 0.5]}\n"
         "obstacles:\n"
         "  - {type: wall, from_m: [" +
         std::to_string(wall_x_m) + ", -20], to_m: [" + std::to_string(wall_x_m) +
         ", 20], height_m: 3, thickness_m: 0.1}\n";
}

constexpr double kCameraHeightM = 0.5;

struct Frames {
  DepthFrame depth;
  ColorFrame color;
};

Frames RenderOnce(const Scene& scene, Zed2iSimulatorConfig config, std::int64_t frame_index) {
  Zed2iSimulator zed(&scene, config);
  Frames frames;
  zed.Render(Eigen::Isometry3d::Identity(), 1.25, frame_index, &frames.depth, &frames.color);
  return frames;
}

bool SameBytes(const DepthFrame& a, const DepthFrame& b) {
  return a.depth_m.size() == b.depth_m.size() &&
         std::memcmp(a.depth_m.data(), b.depth_m.data(), a.depth_m.size() * sizeof(float)) == 0;
}

TEST(Zed2iSimulator, WallDepthFollowsTheStereoNoiseModel) {
  const Scene scene(ParseScenario(WallWorld(3.0), "wall.yaml"));
  const Zed2iSimulatorConfig config;
  const Frames frames = RenderOnce(scene, config, 7);
  const double z = 2.95;
  const double sigma = StereoDepthSigmaM(z, 120.0, config);
  EXPECT_NEAR(sigma, z * z * 0.15 / (120.0 * 0.12), 1e-15);  // 0.0906 m
  // Rows above the principal point (v < 47.6) look up at the wall.
  // Known pixels across the wall, corners included, are within 4 sigma.
  for (int v : {0, 13, 30, 47}) {
    for (int u : {0, 41, 80, 117, 160}) {
      EXPECT_LT(std::abs(frames.depth.at(u, v) - z), 4.0 * sigma) << u << "," << v;
    }
  }
  // Over all of them the errors are Gaussian with that sigma: unbiased, the right spread, and
  // about 0.27 % beyond 3 sigma (21 of 7728), none beyond 5.5 sigma.
  double sum = 0.0;
  double sum_sq = 0.0;
  int count = 0;
  int beyond_3_sigma = 0;
  for (int v = 0; v <= 47; ++v) {
    for (int u = 0; u < 161; ++u) {
      const float d = frames.depth.at(u, v);
      if (std::isnan(d)) continue;
      EXPECT_LT(std::abs(d - z), 5.5 * sigma) << u << "," << v;
      beyond_3_sigma += std::abs(d - z) > 3.0 * sigma ? 1 : 0;
      sum += d - z;
      sum_sq += (d - z) * (d - z);
      ++count;
    }
  }
  // Edge dropouts hit only edge pixels; the wall interior has none.
  EXPECT_EQ(count, 48 * 161);
  const double mean = sum / count;
  const double stddev = std::sqrt(sum_sq / count - mean * mean);
  EXPECT_LT(std::abs(mean), 4.0 * sigma / std::sqrt(count));
  EXPECT_NEAR(stddev, sigma, 0.05 * sigma);
  EXPECT_GE(beyond_3_sigma, 5);
  EXPECT_LE(beyond_3_sigma, 45);
  EXPECT_EQ(frames.depth.stamp_ns, 1250000000);
  EXPECT_EQ(frames.depth.frame_id, "zed2i_left_camera_optical_frame");
  EXPECT_EQ(frames.color.width_px, 161);
  EXPECT_EQ(frames.color.bgr.size(), 161u * 97u * 3u);
}

TEST(Zed2iSimulator, FloorIsSeenInTheLowerRowsAtItsDistance) {
  const Scene scene(ParseScenario(WallWorld(3.0), "wall.yaml"));
  Zed2iSimulatorConfig config;
  config.use_noise = false;
  const Frames frames = RenderOnce(scene, config, 0);
  // Row v sees the floor at z = h * fy / (v - cy) where that is nearer than the wall.
  int floor_rows = 0;
  for (int v = 48; v < 97; ++v) {
    const double z_floor = kCameraHeightM * 110.0 / (v - 47.6);
    const double expected = z_floor < 2.95 ? z_floor : 2.95;
    if (z_floor < 2.95) ++floor_rows;
    for (int u : {0, 40, 80, 160}) {
      const float d = frames.depth.at(u, v);
      if (expected < config.min_range_m) {
        EXPECT_EQ(d, -std::numeric_limits<float>::infinity()) << u << "," << v;  // ZED: too near.
      } else {
        EXPECT_NEAR(d, expected, 2e-4 * expected) << u << "," << v;
      }
    }
  }
  EXPECT_GT(floor_rows, 25);
  // The floor is lit from above and the wall faces away from the light: they differ in
  // colour, and neither is the background (where nothing is hit).
  const auto pixel = [&frames](int u, int v) {
    const std::uint8_t* p = &frames.color.bgr[(static_cast<std::size_t>(v) * 161 + u) * 3];
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  EXPECT_NE(pixel(80, 90), pixel(80, 10));
  const render::ColorRgb empty = render::SceneRendererConfig{}.background;
  EXPECT_NE(pixel(80, 10), (std::array<int, 3>{empty.b, empty.g, empty.r}));
}

TEST(Zed2iSimulator, TooFarBeyondMaxRange) {
  const Scene scene(ParseScenario(WallWorld(12.0), "far.yaml"));
  const Frames frames = RenderOnce(scene, Zed2iSimulatorConfig{}, 0);
  // The wall at 11.95 m is beyond 10 m: the upper half holds the ZED's "too far" code (+inf),
  // not NaN, which means a depth that could not be measured.
  for (int v = 0; v <= 47; ++v) {
    for (int u = 0; u < 161; ++u) {
      ASSERT_EQ(frames.depth.at(u, v), std::numeric_limits<float>::infinity()) << u << "," << v;
    }
  }
  // The floor 1.5 m ahead (row 47.6 + 0.5 * 110 / 1.5 = 84.3) is seen.
  EXPECT_FALSE(std::isnan(frames.depth.at(80, 84)));
}

TEST(Zed2iSimulator, EdgePixelsLoseReturnsAtTheConfiguredRate) {
  // A box in front of the wall makes depth edges all around it.
  const std::string world = WallWorld(3.0) +
                            "  - {type: box, centre_m: [1.5, 0], size_m: [0.2, 0.6, 0.8]}\n";
  const Scene scene(ParseScenario(world, "edges.yaml"));
  Zed2iSimulatorConfig exact;
  exact.use_noise = false;
  const DepthFrame clean = RenderOnce(scene, exact, 3).depth;
  Zed2iSimulatorConfig always;
  always.edge_dropout_probability = 1.0;
  const DepthFrame dropped = RenderOnce(scene, always, 3).depth;
  int edge_pixels = 0;
  for (int v = 1; v + 1 < 97; ++v) {
    for (int u = 1; u + 1 < 161; ++u) {
      const float z = clean.at(u, v);
      if (!std::isfinite(z)) continue;
      bool edge = false;
      for (float n : {clean.at(u - 1, v), clean.at(u + 1, v), clean.at(u, v - 1),
                      clean.at(u, v + 1)}) {
        edge = edge || !std::isfinite(n) || std::abs(n - z) > 0.05 * z;
      }
      EXPECT_EQ(std::isnan(dropped.at(u, v)), edge) << u << "," << v;
      edge_pixels += edge ? 1 : 0;
    }
  }
  // The box's outline: about 2 * (its width + height in pixels), on both sides of the edge.
  EXPECT_GT(edge_pixels, 100);
}

TEST(Zed2iSimulator, NoiseIsReproducibleFromSeedAndFrameIndex) {
  const Scene scene(ParseScenario(WallWorld(3.0), "wall.yaml"));
  Zed2iSimulatorConfig config;
  const DepthFrame a = RenderOnce(scene, config, 11).depth;
  const DepthFrame b = RenderOnce(scene, config, 11).depth;
  EXPECT_TRUE(SameBytes(a, b));
  EXPECT_FALSE(SameBytes(a, RenderOnce(scene, config, 12).depth));
  config.seed = 2;
  EXPECT_FALSE(SameBytes(a, RenderOnce(scene, config, 11).depth));
}

// The wall world with a depth model and the wall's texture.
std::string StereoWallWorld(double wall_x_m, const std::string& texture,
                            const std::string& model = "stereo") {
  std::string world = WallWorld(wall_x_m);
  world.insert(world.find("  mount:"), "  depth_model: " + model + "\n");
  world.insert(world.rfind('}'), ", texture: " + texture);
  return world;
}

// A disparity range for the small camera: depth from 0.45 m on.
Zed2iSimulatorConfig StereoConfig() {
  Zed2iSimulatorConfig config;
  config.stereo.num_disparities = 32;
  return config;
}

TEST(Zed2iSimulator, StereoDepthOfATexturedWallIsNearItsDistance) {
  const Scene scene(ParseScenario(StereoWallWorld(2.0, "{pattern: noise, scale_m: 0.05}"), "wall.yaml"));
  const Frames frames = RenderOnce(scene, StereoConfig(), 3);
  // The front face is at 1.95 m: disparity 120 px * 0.12 m / 1.95 m = 7.4 px.
  const double z = 1.95;
  std::vector<float> depths;
  int pixels = 0;
  for (int v = 0; v < 47; ++v) {
    for (int u = 0; u < 161; ++u) {
      const float d = frames.depth.at(u, v);
      if (u < 8) continue;  // The right camera does not see this part of the wall.
      ++pixels;
      if (std::isfinite(d)) depths.push_back(d);
    }
  }
  EXPECT_GT(depths.size(), 0.7 * pixels);
  std::sort(depths.begin(), depths.end());
  // The median disparity within 0.3 px (SGBM's sub-pixel fit pulls it towards the whole 7 px).
  EXPECT_NEAR(14.4 / depths[depths.size() / 2], 14.4 / z, 0.3);
  // Nearly all within 10 %: a disparity error under 0.7 px.
  const auto close = std::count_if(depths.begin(), depths.end(), [z](float d) { return std::abs(d - z) < 0.1 * z; });
  EXPECT_GT(close, 0.98 * depths.size());
  // The colour is the left view with its noise (1.5 levels): near the exact model's
  // noise-free render of the same camera, but not equal to it.
  const Scene exact_scene(
      ParseScenario(StereoWallWorld(2.0, "{pattern: noise, scale_m: 0.05}", "exact_noise"), "wall.yaml"));
  const Frames exact = RenderOnce(exact_scene, StereoConfig(), 3);
  ASSERT_EQ(frames.color.bgr.size(), exact.color.bgr.size());
  double difference = 0.0;
  for (std::size_t i = 0; i < exact.color.bgr.size(); ++i) {
    difference += std::abs(static_cast<int>(frames.color.bgr[i]) - exact.color.bgr[i]);
  }
  difference /= static_cast<double>(exact.color.bgr.size());
  EXPECT_GT(difference, 0.5);  // E|N(0, 1.5)| = 1.2 where nothing clips.
  EXPECT_LT(difference, 2.0);
  EXPECT_EQ(frames.depth.stamp_ns, 1250000000);
}

TEST(Zed2iSimulator, StereoFindsNoDepthOnAPlainWall) {
  const Scene scene(ParseScenario(StereoWallWorld(2.0, "{pattern: plain}"), "wall.yaml"));
  const Frames frames = RenderOnce(scene, StereoConfig(), 0);
  int valid = 0;
  for (int v = 0; v < 47; ++v) {
    for (int u = 0; u < 161; ++u) valid += std::isfinite(frames.depth.at(u, v)) ? 1 : 0;
  }
  EXPECT_LT(valid, 0.05 * 47 * 161) << valid;
}

TEST(Zed2iSimulator, StereoFramesAreReproducibleFromSeedAndFrameIndex) {
  const Scene scene(ParseScenario(StereoWallWorld(2.0, "{pattern: wood}"), "wall.yaml"));
  Zed2iSimulatorConfig config = StereoConfig();
  const Frames a = RenderOnce(scene, config, 11);
  const Frames b = RenderOnce(scene, config, 11);
  EXPECT_TRUE(SameBytes(a.depth, b.depth));
  EXPECT_EQ(a.color.bgr, b.color.bgr);
  EXPECT_FALSE(SameBytes(a.depth, RenderOnce(scene, config, 12).depth));
  config.seed = 2;
  const Frames other_seed = RenderOnce(scene, config, 11);
  EXPECT_FALSE(SameBytes(a.depth, other_seed.depth));
  EXPECT_NE(a.color.bgr, other_seed.color.bgr);
}

TEST(Zed2iSimulator, OverlappedFramesHandEachDepthOutAtTheNextCallWithTheSameBytes) {
  // The robot drives towards the wall, so that every frame differs; frame 1 is colour only.
  for (const char* model : {"stereo", "exact_noise"}) {
    const Scene scene(ParseScenario(StereoWallWorld(2.0, "{pattern: wood}", model), "wall.yaml"));
    const auto pose = [](int k) { return Eigen::Isometry3d(Eigen::Translation3d(0.1 * k, 0.0, 0.0)); };
    const auto t_s = [](int k) { return 0.5 + 0.1 * k; };
    Zed2iSimulator reference(&scene, StereoConfig());
    std::vector<Frames> expected(4);
    for (int k = 0; k < 4; ++k) {
      reference.Render(pose(k), t_s(k), k, k == 1 ? nullptr : &expected[k].depth, &expected[k].color);
    }
    Zed2iSimulator zed(&scene, StereoConfig());
    DepthFrame finished;
    ColorFrame color;
    const auto expect_frame = [&](int k, const DepthFrame& depth) {
      EXPECT_TRUE(SameBytes(depth, expected[k].depth)) << model << " frame " << k;
      EXPECT_EQ(depth.stamp_ns, expected[k].depth.stamp_ns) << model << " frame " << k;
    };
    EXPECT_FALSE(zed.RenderOverlapped(pose(0), t_s(0), 0, true, &color, &finished)) << model;
    EXPECT_EQ(color.bgr, expected[0].color.bgr) << model;
    EXPECT_FALSE(zed.RenderOverlapped(pose(1), t_s(1), 1, false, &color, &finished)) << model;
    EXPECT_EQ(color.bgr, expected[1].color.bgr) << model;
    ASSERT_TRUE(zed.RenderOverlapped(pose(2), t_s(2), 2, true, &color, &finished)) << model;
    expect_frame(0, finished);
    ASSERT_TRUE(zed.RenderOverlapped(pose(3), t_s(3), 3, true, nullptr, &finished)) << model;
    expect_frame(2, finished);
    ASSERT_TRUE(zed.FinishOverlapped(&finished)) << model;
    expect_frame(3, finished);
    EXPECT_FALSE(zed.FinishOverlapped(&finished)) << model;
  }
}

TEST(Zed2iSimulator, CameraModelComesFromTheScenario) {
  const Scene scene(ParseScenario(WallWorld(3.0), "wall.yaml"));
  Zed2iSimulator zed(&scene, Zed2iSimulatorConfig{});
  const CameraModel model = zed.camera_model();
  EXPECT_EQ(model.intrinsics.width_px, 161);
  EXPECT_DOUBLE_EQ(model.intrinsics.cy_px, 47.6);
  EXPECT_TRUE(model.X_BC.translation().isApprox(Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_EQ(model.frame_id, "zed2i_left_camera_optical_frame");
  EXPECT_FALSE(model.extrinsic_from_tf);
}

TEST(Zed2iSimulator, RejectsAnInvalidConfigByField) {
  const Scene scene(ParseScenario(WallWorld(3.0), "wall.yaml"));
  Zed2iSimulatorConfig config;
  config.max_range_m = 0.2;
  try {
    Zed2iSimulator zed(&scene, config);
    FAIL() << "max_range_m < min_range_m was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_EQ(std::string(e.what()),
              "invalid parameters: simulator.max_range_m = 0.2 must be > simulator.min_range_m = "
              "0.3 (the depth range must not be empty)");
  }
  config = Zed2iSimulatorConfig{};
  config.renderer.far_m = 8.0;
  EXPECT_THROW(Zed2iSimulator(&scene, config), Error);
  config = Zed2iSimulatorConfig{};
  config.edge_dropout_probability = -0.1;
  try {
    config.Validate();
    FAIL() << "a negative probability was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "invalid parameter: simulator.edge_dropout_probability = -0.1 is out of range "
              "[0, 1]");
  }
}

TEST(Zed2iSimulatorConfig, DefaultsAreValidAndListedOnceInTheParameterTree) {
  Zed2iSimulatorConfig config;
  config.Validate();
  const params::ParamTable table = params::ParamTable::Of(&config);
  EXPECT_EQ(table.Keys(),
            (std::vector<std::string>{"min_range_m", "max_range_m", "baseline_m",
                                      "disparity_noise_px", "edge_jump_ratio",
                                      "edge_dropout_probability", "use_noise", "frame_id",
                                      "renderer.near_m", "renderer.far_m", "renderer.ambient",
                                      "stereo.exposure", "stereo.image_noise_dn",
                                      "stereo.num_disparities", "stereo.block_size_px",
                                      "stereo.uniqueness_ratio", "stereo.speckle_window_px",
                                      "stereo.speckle_range_px", "stereo.lr_check",
                                      "stereo.lr_max_diff_px", "stereo.min_texture_dn",
                                      "stereo.subpixel_iterations"}));
}

}  // namespace
}  // namespace pccbf::samples
