#include "samples/camera_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <tuple>
#include <utility>

#include "common/error.hpp"
#include "render/egl_context.hpp"
#include "render/png_writer.hpp"
#include "render/scene_renderer.hpp"
#include "samples/builtin_scenarios.hpp"
#include "samples/scene.hpp"

namespace pccbf::samples {
namespace {

// The depth of a pixel of the exact render counts as a surface's within this, m.
constexpr double kSurfaceToleranceM = 0.01;
// A wall pixel whose disparity is off by more than this is a mismatch, px.
constexpr double kOutlierPx = 1.0;
// A depth jump between neighbours of the exact render that makes an outline pixel, m.
constexpr double kOutlineJumpM = 0.5;

// A world with nothing but a plain floor, the camera at its default mount.
Scenario EmptyWorld() {
  Scenario scenario;
  scenario.name = "camera_bench";
  scenario.robot.goal_m = Eigen::Vector2d(20.0, 0.0);
  scenario.camera.intrinsics = CameraPresetIntrinsics(scenario.camera.preset);
  return scenario;
}

// A 10 m high wall across the view, its front face at x = front_m.
WallObstacle Wall(double front_m, const render::SurfaceTexture& texture) {
  WallObstacle wall;
  wall.thickness_m = 0.1;
  wall.from_m = Eigen::Vector2d(front_m + 0.5 * wall.thickness_m, -40.0);
  wall.to_m = Eigen::Vector2d(front_m + 0.5 * wall.thickness_m, 40.0);
  wall.height_m = 10.0;
  wall.color = render::ColorRgb{150, 140, 130};
  wall.texture = texture;
  return wall;
}

// The two renders of one world: its exact depth and the stereo depth of frame k.
class Renders {
 public:
  Renders(const Scenario& world, const Zed2iSimulatorConfig& config)
      : stereo_scene_(WithModel(world, DepthModel::kStereo)),
        exact_scene_(WithModel(world, DepthModel::kExactNoise)),
        stereo_(&stereo_scene_, config),
        exact_(&exact_scene_, Exact(config)) {}

  DepthFrame Exact() {
    DepthFrame depth;
    exact_.Render(Eigen::Isometry3d::Identity(), 0.0, 0, &depth, nullptr);
    return depth;
  }
  DepthFrame Stereo(std::int64_t frame, ColorFrame* left = nullptr) {
    DepthFrame depth;
    stereo_.Render(Eigen::Isometry3d::Identity(), 0.0, frame, &depth, left);
    return depth;
  }

 private:
  static Scenario WithModel(Scenario world, DepthModel model) {
    world.camera.depth_model = model;
    return world;
  }
  static Zed2iSimulatorConfig Exact(Zed2iSimulatorConfig config) {
    config.use_noise = false;
    return config;
  }

  Scene stereo_scene_;
  Scene exact_scene_;
  Zed2iSimulator stereo_;
  Zed2iSimulator exact_;
};

// The depth image described at CameraBenchConfig::image_dir.
ColorFrame DepthImage(const DepthFrame& depth) {
  ColorFrame image;
  image.width_px = depth.width_px;
  image.height_px = depth.height_px;
  image.bgr.resize(depth.depth_m.size() * 3);
  for (std::size_t i = 0; i < depth.depth_m.size(); ++i) {
    const float z = depth.depth_m[i];
    std::uint8_t* pixel = image.bgr.data() + 3 * i;
    if (!std::isfinite(z)) {
      pixel[0] = 0;
      pixel[1] = 0;
      pixel[2] = 255;
      continue;
    }
    const auto grey = static_cast<std::uint8_t>(std::clamp(255.0 * 0.5 / z, 0.0, 255.0));
    pixel[0] = pixel[1] = pixel[2] = grey;
  }
  return image;
}

// Writes the world's left image and depth when the config asks for images.
void WriteImages(const CameraBenchConfig& config, const std::string& world, const ColorFrame& left,
                 const DepthFrame& depth) {
  if (config.image_dir.empty()) return;
  render::WritePng(config.image_dir + "/" + world + "_left.png", left, 6);
  render::WritePng(config.image_dir + "/" + world + "_depth.png", DepthImage(depth), 6);
}

bool Near(float value, double target) { return std::isfinite(value) && std::abs(value - target) < kSurfaceToleranceM; }

// Bias, RMS and disparity statistics of a square-on wall at z_m over the frames.
struct WallSums {
  std::int64_t pixels = 0;
  std::int64_t valid = 0;
  std::int64_t outliers = 0;
  double all_error_sq_sum = 0.0;  // Over every valid pixel.
  double error_sum = 0.0;         // Over the inliers, as the two below.
  double error_sq_sum = 0.0;
  double disparity_sq_sum = 0.0;
};

WallSums MeasureWall(const std::string& name, double z_m, const render::SurfaceTexture& texture,
                     const CameraBenchConfig& config, double fb) {
  Scenario world = EmptyWorld();
  world.obstacles.push_back(Wall(z_m, texture));
  Renders renders(world, config.simulator);
  const DepthFrame exact = renders.Exact();
  WallSums sums;
  for (int k = 0; k < config.num_frames; ++k) {
    ColorFrame left;
    const DepthFrame stereo = renders.Stereo(k, &left);
    if (k == 0) WriteImages(config, name, left, stereo);
    for (std::size_t i = 0; i < exact.depth_m.size(); ++i) {
      if (!Near(exact.depth_m[i], z_m)) continue;
      ++sums.pixels;
      const float z = stereo.depth_m[i];
      if (!std::isfinite(z)) continue;
      ++sums.valid;
      sums.all_error_sq_sum += (z - z_m) * (z - z_m);
      const double disparity_error = fb * (1.0 / z - 1.0 / z_m);
      if (std::abs(disparity_error) > kOutlierPx) {
        ++sums.outliers;
        continue;
      }
      sums.error_sum += z - z_m;
      sums.error_sq_sum += (z - z_m) * (z - z_m);
      sums.disparity_sq_sum += disparity_error * disparity_error;
    }
  }
  return sums;
}

FlyingPoints CountFlyingPoints(StereoDepthConfig::LrCheck lr_check, const CameraBenchConfig& config) {
  Scenario world = EmptyWorld();
  world.obstacles.push_back(Wall(config.wall_m, config.wall_texture));
  BoxObstacle box;
  box.size_m = Eigen::Vector3d(0.6, 0.6, 1.0);
  box.centre_m = Eigen::Vector2d(config.box_m + 0.5 * box.size_m.x(), 0.0);
  box.texture = render::SurfaceTexture{render::SurfaceTexture::Pattern::kWood, 0.1, 3};
  world.obstacles.push_back(box);
  Zed2iSimulatorConfig simulator = config.simulator;
  simulator.stereo.lr_check = lr_check;
  Renders renders(world, simulator);
  const DepthFrame exact = renders.Exact();
  const int width = exact.width_px;
  const int height = exact.height_px;
  // The band: pixels within edge_band_px (Chebyshev) of an outline pixel.
  std::vector<std::uint8_t> outline(exact.depth_m.size(), 0);
  for (int v = 0; v + 1 < height; ++v) {
    for (int u = 0; u + 1 < width; ++u) {
      const float z = exact.at(u, v);
      for (const float other : {exact.at(u + 1, v), exact.at(u, v + 1)}) {
        if (std::isfinite(z) && std::isfinite(other) && std::abs(z - other) > kOutlineJumpM) {
          outline[static_cast<std::size_t>(v) * width + u] = 1;
        }
      }
    }
  }
  std::vector<std::uint8_t> band(outline.size(), 0);
  const int r = config.edge_band_px;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if (outline[static_cast<std::size_t>(v) * width + u] == 0) continue;
      for (int dv = std::max(-r, -v); dv <= r && v + dv < height; ++dv) {
        for (int du = std::max(-r, -u); du <= r && u + du < width; ++du) {
          band[static_cast<std::size_t>(v + dv) * width + u + du] = 1;
        }
      }
    }
  }
  FlyingPoints points;
  points.lr_check = lr_check;
  for (int k = 0; k < config.num_frames; ++k) {
    ColorFrame left;
    const DepthFrame stereo = renders.Stereo(k, &left);
    if (k == 0) WriteImages(config, "box_lr_" + LrCheckName(lr_check), left, stereo);
    for (std::size_t i = 0; i < band.size(); ++i) {
      const float truth = exact.depth_m[i];
      if (band[i] == 0 || !(Near(truth, config.box_m) || Near(truth, config.wall_m))) continue;
      ++points.band_pixels;
      const float z = stereo.depth_m[i];
      if (!std::isfinite(z)) continue;
      ++points.valid_pixels;
      if (std::abs(z - config.box_m) > config.flying_margin_m && std::abs(z - config.wall_m) > config.flying_margin_m) {
        ++points.flying;
      }
    }
  }
  return points;
}

std::uint64_t Fnv1a(std::uint64_t hash, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ULL;
  return hash;
}

// Wall and CPU time per frame of `work(k)` over frames 1..n-1 (frame 0 warms up), ms.
template <typename Work>
std::pair<double, double> TimePerFrame(int n, Work work) {
  work(0);
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  for (int k = 1; k < n; ++k) work(k);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return {1e3 * seconds / (n - 1), 1e3 * cpu_seconds / (n - 1)};
}

// The speed run's parts apart: the two renders, then the image noise and the matching of the
// last pair again and again.
void MeasureParts(const CameraBenchConfig& config, const Scene& scene, const Zed2iSimulator& zed,
                  CameraBenchResult* result) {
  const CameraSetup& camera = scene.scenario().camera;
  render::EglContext context;
  render::SceneRenderer renderer(&context, config.simulator.renderer);
  ColorFrame left;
  ColorFrame right;
  std::tie(result->render_ms_per_frame, result->render_cpu_ms_per_frame) =
      TimePerFrame(config.speed_frames, [&](int k) {
        const double t_s = k / 15.0;
        Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
        X_WB.translation().x() = t_s;
        const Eigen::Isometry3d X_WC = X_WB * camera.X_BC();
        const std::vector<render::MeshInstance> meshes = scene.MeshesAt(t_s);
        renderer.Render(camera.intrinsics, X_WC, meshes, nullptr, &left);
        renderer.Render(camera.intrinsics, X_WC * zed.X_CR(), meshes, nullptr, &right);
      });
  StereoMatcher matcher(config.simulator.stereo);
  DepthFrame depth;
  std::tie(result->match_ms_per_frame, result->match_cpu_ms_per_frame) = TimePerFrame(config.speed_frames, [&](int k) {
    ColorFrame noisy_left = left;
    ColorFrame noisy_right = right;
    ExposeAndAddNoise(config.simulator.stereo, 1, k, 0, &noisy_left);
    ExposeAndAddNoise(config.simulator.stereo, 1, k, 1, &noisy_right);
    matcher.ComputeDepth(noisy_left, noisy_right, camera.intrinsics.fx_px, config.simulator.baseline_m,
                         config.simulator.min_range_m, config.simulator.max_range_m, &depth);
  });
}

void MeasureSpeed(const CameraBenchConfig& config, CameraBenchResult* result) {
  Scenario world = LoadBuiltinScenario("comparison");
  world.camera.depth_model = DepthModel::kStereo;
  const Scene scene(std::move(world));
  Zed2iSimulator zed(&scene, config.simulator);
  DepthFrame depth;
  ColorFrame color;
  ColorFrame first_color;
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  const auto hash_depth = [&]() { hash = Fnv1a(hash, depth.depth_m.data(), depth.depth_m.size() * sizeof(float)); };
  // Frame 0 warms up (and may write images); the clock runs from frame 1 on. Frames are made
  // as `pccbf sample` makes them, each matched while the next is drawn.
  auto start = std::chrono::steady_clock::now();
  std::clock_t cpu_start = std::clock();
  for (int k = 0; k < config.speed_frames; ++k) {
    if (k == 1) {
      start = std::chrono::steady_clock::now();
      cpu_start = std::clock();
    }
    const double t_s = k / 15.0;
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation().x() = t_s;
    if (zed.RenderOverlapped(X_WB, t_s, k, true, &color, &depth)) {
      if (k == 1) WriteImages(config, "comparison", first_color, depth);
      hash_depth();
    }
    if (k == 0) first_color = color;
    hash = Fnv1a(hash, color.bgr.data(), color.bgr.size());
  }
  if (zed.FinishOverlapped(&depth)) hash_depth();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  result->speed_frames = config.speed_frames - 1;
  result->speed_ms_per_frame = 1e3 * seconds / result->speed_frames;
  result->cpu_ms_per_frame = 1e3 * cpu_seconds / result->speed_frames;
  result->x_realtime_15hz = (1e3 / 15.0) / result->speed_ms_per_frame;
  result->output_hash = hash;
  MeasureParts(config, scene, zed, result);
}

}  // namespace

CameraBenchResult RunCameraBench(const CameraBenchConfig& config) {
  PCCBF_THROW_UNLESS(config.num_frames >= 1 && config.speed_frames != 1 && config.speed_frames >= 0 &&
                         config.edge_band_px >= 1 && config.wall_m > config.box_m + 0.6 && config.box_m > 0.0,
                     kConfig,
                     "bench camera: needs num_frames >= 1, speed_frames 0 or >= 2, edge_band_px >= 1 and "
                     "0 < box_m < wall_m - 0.6");
  config.simulator.Validate();
  CameraBenchResult result;
  result.fx_px = Zed2iIntrinsics640x360().fx_px;
  result.baseline_m = config.simulator.baseline_m;
  const double fb = result.fx_px * result.baseline_m;
  double pooled_sq = 0.0;
  for (const double z : config.distances_m) {
    PCCBF_THROW_UNLESS(z > 0.0, kConfig, "bench camera: wall distances must be > 0");
    const WallSums sums =
        MeasureWall("wall_" + std::to_string(z).substr(0, 3) + "m", z, config.wall_texture, config, fb);
    WallErrorRow row;
    row.distance_m = z;
    row.num_wall_pixels = sums.pixels;
    row.valid_fraction = sums.pixels > 0 ? static_cast<double>(sums.valid) / sums.pixels : 0.0;
    const std::int64_t inliers = sums.valid - sums.outliers;
    if (sums.valid > 0) {
      row.outlier_fraction = static_cast<double>(sums.outliers) / sums.valid;
      row.all_rms_m = std::sqrt(sums.all_error_sq_sum / sums.valid);
    }
    if (inliers > 0) {
      row.bias_m = sums.error_sum / inliers;
      row.rms_m = std::sqrt(sums.error_sq_sum / inliers);
      row.disparity_rms_px = std::sqrt(sums.disparity_sq_sum / inliers);
    }
    pooled_sq += row.disparity_rms_px * row.disparity_rms_px;
    result.walls.push_back(row);
  }
  result.sigma_d_px = result.walls.empty() ? 0.0 : std::sqrt(pooled_sq / result.walls.size());
  for (WallErrorRow& row : result.walls) {
    row.sigma_z_m = row.distance_m * row.distance_m * result.sigma_d_px / fb;
  }
  const WallSums plain = MeasureWall("plain_wall", config.plain_wall_m, render::SurfaceTexture{}, config, fb);
  result.plain_wall_invalid_fraction = plain.pixels > 0 ? 1.0 - static_cast<double>(plain.valid) / plain.pixels : 0.0;
  using LrCheck = StereoDepthConfig::LrCheck;
  for (const LrCheck lr : {LrCheck::kOff, LrCheck::kOpenCv, LrCheck::kTwoWay}) {
    result.flying.push_back(CountFlyingPoints(lr, config));
  }
  if (config.speed_frames > 0) MeasureSpeed(config, &result);
  return result;
}

}  // namespace pccbf::samples
