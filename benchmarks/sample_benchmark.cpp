// Generation speed of `pccbf sample` on the `comparison` scenario: a whole field run (driving,
// rendering, detections, encoding, the LZ4 bag), raw and compressed. Counters:
// `x_realtime` = simulated seconds per wall second (goal >= 5), `bag_mb_per_s` = bag size in
// MB (10^6 bytes) per second of recording.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "samples/builtin_scenarios.hpp"
#include "samples/field_run.hpp"

namespace {

// The robot meets the table at 2.4 s and stops; the camera keeps recording.
constexpr double kSeconds = 4.0;

void RunComparison(benchmark::State& state, bool compressed) {
  const pccbf::samples::Scenario scenario = pccbf::samples::LoadBuiltinScenario("comparison");
  pccbf::samples::FieldRunConfig config;
  config.seconds = kSeconds;
  config.bag.compressed = compressed;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      (std::string("pccbf_sample_benchmark_") + (compressed ? "c" : "r") + ".bag");
  double bytes = 0.0;
  for (auto _ : state) {
    pccbf::samples::RunFieldRun(scenario, config, path.string());
    bytes = static_cast<double>(std::filesystem::file_size(path));
  }
  std::filesystem::remove(path);
  state.counters["x_realtime"] = benchmark::Counter(
      kSeconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bag_mb_per_s"] = bytes / 1e6 / kSeconds;
}

void BM_SampleComparisonRaw(benchmark::State& state) { RunComparison(state, false); }
void BM_SampleComparisonCompressed(benchmark::State& state) { RunComparison(state, true); }

BENCHMARK(BM_SampleComparisonRaw)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_SampleComparisonCompressed)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
