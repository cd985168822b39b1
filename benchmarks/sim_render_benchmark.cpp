// Generation speed of the simulated ZED2i: frames per second for the built-in `comparison`
// scenario (the paper's comparison world, upstream-algorithms.md §8.1) at 640x360, depth and
// colour, on llvmpipe.
// The goal is at least 5x real time at 15 Hz, i.e. >= 75 frames/s; the counter
// `x_realtime_15hz` reports frames/s / 15.

#include <benchmark/benchmark.h>

#include <cstdint>

#include "pipeline/inputs.hpp"
#include "samples/builtin_scenarios.hpp"
#include "samples/scene.hpp"
#include "samples/zed2i_simulator.hpp"

namespace {

// The robot drives along y = 0 at 1 m/s, 15 frames a second.
void RunFrames(benchmark::State& state, bool with_color, bool use_noise) {
  const pccbf::samples::Scene scene(pccbf::samples::LoadBuiltinScenario("comparison"));
  pccbf::samples::Zed2iSimulatorConfig config;
  config.use_noise = use_noise;
  pccbf::samples::Zed2iSimulator zed(&scene, config);
  pccbf::DepthFrame depth;
  pccbf::ColorFrame color;
  std::int64_t frame = 0;
  for (auto _ : state) {
    const double t_s = static_cast<double>(frame % 150) / 15.0;
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation().x() = t_s;
    zed.Render(X_WB, t_s, frame, &depth, with_color ? &color : nullptr);
    benchmark::DoNotOptimize(depth.depth_m.data());
    ++frame;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["x_realtime_15hz"] = benchmark::Counter(
      static_cast<double>(state.iterations()) / 15.0, benchmark::Counter::kIsRate);
}

void BM_Zed2iDepthAndColor640x360(benchmark::State& state) { RunFrames(state, true, true); }
void BM_Zed2iDepthOnly640x360(benchmark::State& state) { RunFrames(state, false, true); }
void BM_Zed2iDepthAndColorNoNoise640x360(benchmark::State& state) {
  RunFrames(state, true, false);
}

BENCHMARK(BM_Zed2iDepthAndColor640x360)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Zed2iDepthOnly640x360)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Zed2iDepthAndColorNoNoise640x360)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
