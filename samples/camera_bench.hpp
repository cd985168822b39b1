#pragma once

/// @file
/// The simulated ZED2i's stereo depth measured against the stereo error model
/// (`pccbf bench camera`). Every figure comes from real renders and real SGBM matching of
/// worlds built here, with the robot at the origin and its camera (the scenario default
/// zed2i_640x360, 0.30 m above the floor) looking along +x:
/// - wall error: a textured wall square to the camera at each distance z. Over the wall's
///   pixels (the exact render says z there) and num_frames noise draws: the share of pixels
///   with depth; the share of those that are mismatches (disparity error
///   fx * b * (1 / z_est - 1 / z) beyond 1 px); over the rest, the bias mean(z_est - z) and
///   the RMS error sqrt(mean((z_est - z)^2)), beside the model sigma_z = z^2 * sigma_d /
///   (fx * b), and the RMS over all pixels with depth, mismatches included. sigma_d is
///   measured, not assumed: the RMS disparity error of the non-mismatches pooled over all
///   distances (each distance weighing the same); each distance's own is listed too;
/// - plain wall: the share of a plain (untextured) wall's pixels without depth at plain_wall_m;
/// - flying points: a textured box (front face at box_m) before a textured wall (wall_m).
///   Around the box's outline (pixels within edge_band_px of a depth jump of the exact render,
///   whose exact depth is the box's or the wall's) a depth farther than flying_margin_m from
///   both surfaces is a flying point. Counted with each left-right check: off, opencv,
///   two_way (stereo_depth.hpp);
/// - speed: the built-in `comparison` scenario with the stereo model, the robot driving along
///   +x at 1 m/s, speed_frames frames of depth and colour made as `pccbf sample` makes them
///   (Zed2iSimulator::RenderOverlapped: each frame matched while the next is drawn): wall time per frame and the
///   multiple of real time at 15 Hz, with a hash of every output byte to show that runs on
///   one or two cores give the same frames; then the two renders and the noise and matching
///   apart, each over as many frames.

#include <cstdint>
#include <string>
#include <vector>

#include "samples/zed2i_simulator.hpp"

namespace pccbf::samples {

/// What to measure.
struct CameraBenchConfig {
  std::vector<double> distances_m{0.5, 1.0, 2.0, 4.0, 8.0};  ///< Wall distances, m, > 0.
  int num_frames = 4;                                        ///< Noise draws per measurement, >= 1.
  render::SurfaceTexture wall_texture{render::SurfaceTexture::Pattern::kNoise, 0.1, 7};
  double plain_wall_m = 2.0;     ///< Distance of the plain wall, m.
  double box_m = 1.5;            ///< Front face of the flying-point box, m.
  /// The wall behind it, m, > box_m + 0.6 (the box's depth). At 3 m the stereo noise (sigma_z
  /// 0.06 m at sigma_d 0.2 px) is a third of flying_margin_m, so the count is of depths between
  /// the surfaces, not of the wall's own noise (at 4 m, sigma_z 0.1 m, it would be).
  double wall_m = 3.0;
  double flying_margin_m = 0.2;  ///< Distance from both surfaces that makes a flying point, m.
  int edge_band_px = 12;         ///< Half-width of the band around the box's outline, px.
  int speed_frames = 60;         ///< Frames of the speed run, 0 (none) or >= 2; the first warms up.
  /// If not empty, an existing folder that gets PNGs of each world's first frame: the left
  /// image (`<world>_left.png`) and the depth (`<world>_depth.png`: brightness 255 * 0.5 m / z,
  /// red where there is no depth).
  std::string image_dir;
  /// The camera's settings (baseline, ranges, stereo); the stereo model is always used.
  Zed2iSimulatorConfig simulator;
};

/// One wall distance.
struct WallErrorRow {
  double distance_m = 0.0;
  std::int64_t num_wall_pixels = 0;  ///< Wall pixels over all frames.
  double valid_fraction = 0.0;       ///< Share of them with depth.
  double outlier_fraction = 0.0;     ///< Share of those off by more than 1 px of disparity.
  double bias_m = 0.0;               ///< Without the mismatches.
  double rms_m = 0.0;                ///< Without the mismatches.
  double all_rms_m = 0.0;            ///< Over every pixel with depth.
  double disparity_rms_px = 0.0;     ///< This distance's own RMS disparity error.
  double sigma_z_m = 0.0;            ///< The model at the pooled sigma_d.
};

/// Flying points with one setting of the left-right check.
struct FlyingPoints {
  StereoDepthConfig::LrCheck lr_check = StereoDepthConfig::LrCheck::kOff;
  std::int64_t band_pixels = 0;   ///< Band pixels on the box or the wall, over all frames.
  std::int64_t valid_pixels = 0;  ///< Those with depth.
  std::int64_t flying = 0;        ///< Those with a flying depth.
};

/// Everything measured.
struct CameraBenchResult {
  double fx_px = 0.0;
  double baseline_m = 0.0;
  double sigma_d_px = 0.0;  ///< Pooled RMS disparity error.
  std::vector<WallErrorRow> walls;
  double plain_wall_invalid_fraction = 0.0;
  std::vector<FlyingPoints> flying;  ///< LR check off, opencv, two_way.
  int speed_frames = 0;              ///< Frames timed (all but the first).
  double speed_ms_per_frame = 0.0;   ///< Wall time, render and match.
  double cpu_ms_per_frame = 0.0;     ///< CPU time of all the process's threads.
  /// The parts apart, wall and CPU ms per frame: the two renders (left and right colour), and
  /// the image noise of both with the matching and depth.
  double render_ms_per_frame = 0.0;
  double render_cpu_ms_per_frame = 0.0;
  double match_ms_per_frame = 0.0;
  double match_cpu_ms_per_frame = 0.0;
  double x_realtime_15hz = 0.0;   ///< 15 Hz frame time / speed_ms_per_frame.
  std::uint64_t output_hash = 0;  ///< FNV-1a over the speed run's depth and colour bytes.
};

/// Runs the measurements above. Wall times are this machine's; everything else is
/// deterministic.
/// @throws pccbf::Error (kConfig) for an invalid config; (kInput) without an OpenGL context.
CameraBenchResult RunCameraBench(const CameraBenchConfig& config);

}  // namespace pccbf::samples
