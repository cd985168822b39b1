// Speed of the composed panel (render/panel_renderer.hpp) at 1280x720 on llvmpipe, for a
// realistic tick: a map of 20000 voxels, two tracked people with 300 dynamic points and FTD
// clouds of 30 steps x 300 points, a 30-step plan and 16 risk points, a 640x360 colour frame
// (tests/render/panel_test_scene.hpp, RealisticScene). PNG and H.264 encoding are measured
// apart from drawing. Goal: >= 10 panels/s on one core, aiming at 20.
//
// One core, as the goal is stated:
//   LP_NUM_THREADS=1 taskset -c 0 build/benchmarks/pccbf_render_benchmark
// (taskset also pins ffmpeg, which libx264 would otherwise spread over every core).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "render/egl_context.hpp"
#include "render/mp4_writer.hpp"
#include "render/panel_renderer.hpp"
#include "render/png_writer.hpp"
#include "tests/render/panel_test_scene.hpp"

namespace {

using pccbf::ColorFrame;
using pccbf::render::RenderConfig;

void AddRate(benchmark::State& state, const char* name, double per_iteration) {
  state.counters[name] = benchmark::Counter(per_iteration * static_cast<double>(state.iterations()),
                                            benchmark::Counter::kIsRate);
}

// Drawing and read-back only: panels per second.
void BM_Panel1280x720(benchmark::State& state) {
  pccbf::render::EglContext context;
  pccbf::render::PanelRenderer renderer(&context, RenderConfig{});
  pccbf::render::PanelScene scene = pccbf::render::testing::RealisticScene(20000, 150, 30);
  ColorFrame panel;
  for (auto _ : state) {
    ++scene.tick;
    renderer.Render(scene, &panel);
    benchmark::DoNotOptimize(panel.bgr.data());
  }
  AddRate(state, "panels_per_s", 1.0);
}

// PNG encoding of one drawn panel (no file I/O): frames per second.
void BM_PngEncode1280x720(benchmark::State& state) {
  pccbf::render::EglContext context;
  pccbf::render::PanelRenderer renderer(&context, RenderConfig{});
  ColorFrame panel;
  renderer.Render(pccbf::render::testing::RealisticScene(), &panel);
  for (auto _ : state) {
    const std::vector<unsigned char> bytes = pccbf::render::EncodePng(panel, RenderConfig{}.png_compression);
    benchmark::DoNotOptimize(bytes.data());
  }
  AddRate(state, "frames_per_s", 1.0);
}

// H.264 encoding through the ffmpeg pipe: one iteration is a whole 30-frame video of drawn
// panels (ffmpeg's start and the file's finish included); frames per second.
void BM_H264Encode1280x720(benchmark::State& state) {
  constexpr int kFrames = 30;
  pccbf::render::EglContext context;
  pccbf::render::PanelRenderer renderer(&context, RenderConfig{});
  pccbf::render::PanelScene scene = pccbf::render::testing::RealisticScene();
  ColorFrame panels[2];
  renderer.Render(scene, &panels[0]);
  scene.X_WB.translation().x() += 0.1;
  renderer.Render(scene, &panels[1]);
  const std::string path =
      (std::filesystem::temp_directory_path() / "pccbf_render_benchmark.mp4").string();
  for (auto _ : state) {
    pccbf::render::Mp4Writer video(path, {1280, 720, 10.0});
    for (int i = 0; i < kFrames; ++i) video.Write(panels[i % 2]);
    video.Finish();
  }
  std::filesystem::remove(path);
  AddRate(state, "frames_per_s", kFrames);
}

BENCHMARK(BM_Panel1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PngEncode1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_H264Encode1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
