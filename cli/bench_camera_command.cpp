// `pccbf bench camera [--frames N] [--speed-frames N] [--confidence C] [--images DIR] [--json]`:
// measures the simulated ZED2i's stereo depth against the stereo error model
// (samples/camera_bench.hpp): depth bias and RMS error of a textured wall square to the camera
// at 0.5, 1, 2, 4 and 8 m beside sigma_z = z^2 * sigma_d / (fx * b) with the measured sigma_d,
// the share of a plain wall without depth, flying points around a box's edges with each
// left-right check (off, opencv, two_way), and the generation speed. --confidence sets the matcher's
// filters from a ZED SDK confidence threshold (samples/stereo_depth.hpp). Prints the issue's
// goals, met or not. Speeds are this machine's wall times (run it under `taskset -c 0` for one
// core); every other figure is deterministic.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "samples/camera_bench.hpp"

namespace pccbf::cli {
namespace {

using json = nlohmann::ordered_json;

// The goals: RMS within a factor of two of sigma_z, a bias small against it (here:
// below half of it), a plain wall mostly without depth, flying points mostly gone with the
// left-right check (here: at most half of those without are left), 1.5x real time.
constexpr double kRmsFactor = 2.0;
constexpr double kBiasShare = 0.5;
constexpr double kPlainInvalidGoal = 0.5;
constexpr double kFlyingShareGoal = 0.5;
constexpr double kRealTimeGoal = 1.5;

struct BenchCameraOptions {
  int frames = 4;
  int speed_frames = 60;
  int confidence = 0;
  std::string images;
  bool json = false;
};

bool RmsMet(const samples::WallErrorRow& row) {
  return row.rms_m <= kRmsFactor * row.sigma_z_m && row.rms_m >= row.sigma_z_m / kRmsFactor;
}

bool BiasMet(const samples::WallErrorRow& row) { return std::abs(row.bias_m) <= kBiasShare * row.sigma_z_m; }

json ResultJson(const samples::CameraBenchResult& r) {
  json walls = json::array();
  for (const samples::WallErrorRow& row : r.walls) {
    walls.push_back({{"distance_m", row.distance_m},
                     {"wall_pixels", row.num_wall_pixels},
                     {"valid_fraction", row.valid_fraction},
                     {"outlier_fraction", row.outlier_fraction},
                     {"bias_m", row.bias_m},
                     {"rms_m", row.rms_m},
                     {"all_rms_m", row.all_rms_m},
                     {"disparity_rms_px", row.disparity_rms_px},
                     {"sigma_z_m", row.sigma_z_m},
                     {"rms_within_2x", RmsMet(row)},
                     {"bias_small", BiasMet(row)}});
  }
  json flying = json::array();
  for (const samples::FlyingPoints& f : r.flying) {
    flying.push_back({{"lr_check", samples::LrCheckName(f.lr_check)},
                      {"band_pixels", f.band_pixels},
                      {"valid_pixels", f.valid_pixels},
                      {"flying", f.flying}});
  }
  return {{"fx_px", r.fx_px},
          {"baseline_m", r.baseline_m},
          {"sigma_d_px", r.sigma_d_px},
          {"walls", walls},
          {"plain_wall_invalid_fraction", r.plain_wall_invalid_fraction},
          {"flying_points", flying},
          {"speed",
           {{"frames", r.speed_frames},
            {"ms_per_frame", r.speed_ms_per_frame},
            {"cpu_ms_per_frame", r.cpu_ms_per_frame},
            {"render_ms_per_frame", r.render_ms_per_frame},
            {"render_cpu_ms_per_frame", r.render_cpu_ms_per_frame},
            {"match_ms_per_frame", r.match_ms_per_frame},
            {"match_cpu_ms_per_frame", r.match_cpu_ms_per_frame},
            {"x_realtime_15hz", r.x_realtime_15hz},
            {"output_hash", r.output_hash}}}};
}

void PrintTable(const samples::CameraBenchResult& r) {
  std::printf("stereo depth: fx %.1f px, baseline %.3f m, measured sigma_d %.3f px\n", r.fx_px, r.baseline_m,
              r.sigma_d_px);
  std::printf("  %6s %9s %7s %8s %10s %10s %10s %10s %10s  %s\n", "z (m)", "pixels", "valid", "mismatch", "bias (m)",
              "RMS (m)", "sigma_z", "sigma_d px", "RMS all", "goals (RMS within 2x sigma_z, |bias| <= sigma_z / 2)");
  for (const samples::WallErrorRow& row : r.walls) {
    std::printf("  %6.2f %9lld %6.1f%% %7.2f%% %10.4f %10.4f %10.4f %10.3f %10.4f  %s, %s\n", row.distance_m,
                static_cast<long long>(row.num_wall_pixels), 100.0 * row.valid_fraction, 100.0 * row.outlier_fraction,
                row.bias_m, row.rms_m, row.sigma_z_m, row.disparity_rms_px, row.all_rms_m,
                RmsMet(row) ? "met" : "NOT MET", BiasMet(row) ? "met" : "NOT MET");
  }
  std::printf("  plain wall without depth: %.1f %% (goal > %.0f %%) %s\n", 100.0 * r.plain_wall_invalid_fraction,
              100.0 * kPlainInvalidGoal, r.plain_wall_invalid_fraction > kPlainInvalidGoal ? "met" : "NOT MET");
  for (const samples::FlyingPoints& f : r.flying) {
    std::printf("  flying points, LR check %-7s: %lld of %lld valid (%lld band pixels)\n",
                samples::LrCheckName(f.lr_check).c_str(), static_cast<long long>(f.flying),
                static_cast<long long>(f.valid_pixels), static_cast<long long>(f.band_pixels));
  }
  for (std::size_t i = 1; i < r.flying.size(); ++i) {
    const bool met = r.flying[0].flying > 0 && r.flying[i].flying <= kFlyingShareGoal * r.flying[0].flying;
    std::printf("  goal: present without a check, at most %.0f %% of them left with %s: %s\n", 100.0 * kFlyingShareGoal,
                samples::LrCheckName(r.flying[i].lr_check).c_str(), met ? "met" : "NOT MET");
  }
  if (r.speed_frames > 0) {
    std::printf(
        "  speed: %.1f ms per frame (CPU %.1f ms, all threads) over %d frames, %.2fx real time at 15 Hz "
        "(goal >= %.1fx) %s; output hash %016llx\n",
        r.speed_ms_per_frame, r.cpu_ms_per_frame, r.speed_frames, r.x_realtime_15hz, kRealTimeGoal,
        r.x_realtime_15hz >= kRealTimeGoal ? "met" : "NOT MET", static_cast<unsigned long long>(r.output_hash));
    std::printf("    of which two renders %.1f ms (CPU %.1f ms), image noise and matching %.1f ms (CPU %.1f ms)\n",
                r.render_ms_per_frame, r.render_cpu_ms_per_frame, r.match_ms_per_frame, r.match_cpu_ms_per_frame);
  }
}

void Run(const BenchCameraOptions& options) {
  samples::CameraBenchConfig config;
  config.num_frames = options.frames;
  config.speed_frames = options.speed_frames;
  config.image_dir = options.images;
  if (options.confidence != 0) samples::ApplyZedConfidence(options.confidence, &config.simulator.stereo);
  const samples::CameraBenchResult result = samples::RunCameraBench(config);
  if (options.json) {
    std::printf("%s\n", ResultJson(result).dump(2).c_str());
    return;
  }
  PrintTable(result);
}

}  // namespace

void AddBenchCameraCommand(CLI::App& bench) {
  auto options = std::make_shared<BenchCameraOptions>();
  CLI::App* camera =
      bench.add_subcommand("camera", "Measure the simulated ZED2i's stereo depth against the stereo error model");
  camera->add_option("--frames", options->frames, "Noise draws per measurement")->check(CLI::Range(1, 100));
  camera->add_option("--speed-frames", options->speed_frames, "Frames of the speed run (0: none)")
      ->check(CLI::Range(0, 10000));
  camera->add_option("--confidence", options->confidence, "ZED SDK confidence threshold 1..100 for the filters")
      ->check(CLI::Range(1, 100));
  camera->add_option("--images", options->images, "Write PNGs of each world's left image and depth here")
      ->check(CLI::ExistingDirectory);
  camera->add_flag("--json", options->json, "Print one JSON document instead of tables");
  camera->callback([options]() { Run(*options); });
}

}  // namespace pccbf::cli
