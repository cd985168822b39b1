// Per-stage cost of perception (stages 1 and 2 of DESIGN.md §3) on one 640 x 360 depth frame
// of a synthetic room: a floor with 5 mm depth noise, a wall 4.5 m ahead, a pillar, a table
// and a walker. Run: pccbf_perception_benchmark [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <string>

#include "common/data_dir.hpp"
#include "pipeline/perception/box_fusion.hpp"
#include "pipeline/perception/dbscan_detector.hpp"
#include "pipeline/perception/depth_projection.hpp"
#include "pipeline/perception/dynamic_classifier.hpp"
#include "pipeline/perception/fastestdet.hpp"
#include "pipeline/perception/occupancy_map.hpp"
#include "pipeline/perception/perception_stage.hpp"
#include "pipeline/perception/u_depth_detector.hpp"
#include "pipeline/perception/voxel_filter.hpp"
#include "pipeline/perception/yolo_fusion.hpp"
#include "tests/pipeline/perception/synthetic_depth.hpp"

namespace pccbf::pipeline {
namespace {

struct Frame {
  CameraModel camera = testing::TestCamera(640, 360, 264.0, 0.3);
  Eigen::Isometry3d X_WC = camera.X_BC;
  std::vector<Box3> boxes = {BoxFromCorners({4.5, -3.0, 0.0}, {4.6, 3.0, 2.5}),    // wall
                             BoxFromCorners({2.5, -1.2, 0.0}, {2.9, -0.7, 1.2}),   // pillar
                             BoxFromCorners({3.0, 0.8, 0.7}, {3.8, 1.8, 0.75}),    // table top
                             BoxFromCorners({2.0, -0.2, 0.0}, {2.3, 0.2, 1.7})};   // walker
  DepthFrame depth = testing::RenderDepth(camera, X_WC, boxes, 0, 0.005, 7, 8.0);
  Detections2D people;
  Frame() { people.boxes.push_back({283.0, 0.0, 74.0, 360.0, 0.9, 0}); }
};

const Frame& TheFrame() {
  static const Frame frame;
  return frame;
}

DetectorConfig Detector() { return DetectorConfig{}; }

// The model that ships in the build tree (build/share/pccbf/), as pccbf itself finds it.
std::string ModelPath() { return ShippedFastestDetModel().string(); }

DepthPoints DetectorPoints() {
  const Frame& f = TheFrame();
  return ProjectDepth(f.depth, f.camera.intrinsics, f.X_WC,
                      DetectorDepthSampling(Detector(), CameraConfig{}));
}

void BM_MapProjection(benchmark::State& state) {
  const Frame& f = TheFrame();
  const DepthSampling s = MapDepthSampling({}, {}, {});
  for (auto _ : state) {
    benchmark::DoNotOptimize(ProjectDepth(f.depth, f.camera.intrinsics, f.X_WC, s));
  }
}
BENCHMARK(BM_MapProjection)->Unit(benchmark::kMillisecond);

void BM_OccupancyIntegrate(benchmark::State& state) {
  const Frame& f = TheFrame();
  OccupancyMap map(OccupancyMapConfig{});  // the default 40 x 40 x 3 m map
  const DepthPoints points = ProjectDepth(f.depth, f.camera.intrinsics, f.X_WC,
                                          MapDepthSampling({}, {}, {}));
  for (auto _ : state) benchmark::DoNotOptimize(map.Integrate(points));
  state.counters["rays"] = static_cast<double>(points.size());
}
BENCHMARK(BM_OccupancyIntegrate)->Unit(benchmark::kMillisecond);

void BM_OccupiedCentres(benchmark::State& state) {
  const Frame& f = TheFrame();
  OccupancyMap map(OccupancyMapConfig{});
  const DepthPoints points = ProjectDepth(f.depth, f.camera.intrinsics, f.X_WC,
                                          MapDepthSampling({}, {}, {}));
  for (int k = 0; k < 5; ++k) (void)map.Integrate(points);
  std::size_t n = 0;
  for (auto _ : state) {
    const auto centres = map.OccupiedCentres();
    n = centres.size();
    benchmark::DoNotOptimize(centres.data());
  }
  state.counters["voxels"] = static_cast<double>(n);
}
BENCHMARK(BM_OccupiedCentres)->Unit(benchmark::kMillisecond);

void BM_DetectorProjectionAndVoxelFilter(benchmark::State& state) {
  for (auto _ : state) {
    const DepthPoints points = DetectorPoints();
    benchmark::DoNotOptimize(FilterVoxels(points, VoxelFilterSettings{}));
  }
}
BENCHMARK(BM_DetectorProjectionAndVoxelFilter)->Unit(benchmark::kMillisecond);

FilteredPoints FilteredFramePoints() { return FilterVoxels(DetectorPoints(), VoxelFilterSettings{}); }

void BM_DbscanDetector(benchmark::State& state) {
  const auto filtered = FilteredFramePoints().points_W;
  const DetectorConfig config = Detector();
  for (auto _ : state) benchmark::DoNotOptimize(DetectDbscanBoxes(filtered, config));
  state.counters["points"] = static_cast<double>(filtered.size());
}
BENCHMARK(BM_DbscanDetector)->Unit(benchmark::kMillisecond);

void BM_UDepthDetector(benchmark::State& state) {
  const Frame& f = TheFrame();
  const DetectorConfig config = Detector();
  for (auto _ : state) {
    benchmark::DoNotOptimize(DetectUDepthBoxes(f.depth, f.camera.intrinsics, f.X_WC, config, 0.0));
  }
}
BENCHMARK(BM_UDepthDetector)->Unit(benchmark::kMillisecond);

void BM_YoloFusion(benchmark::State& state) {
  const Frame& f = TheFrame();
  const DepthPoints points = DetectorPoints();
  const FilteredPoints kept = FilteredFramePoints();
  const DetectorConfig config = Detector();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        DetectYoloFusionBoxes(f.people, points, kept, 640, 360, 0, 0, config));
  }
}
BENCHMARK(BM_YoloFusion)->Unit(benchmark::kMillisecond);

PerceptionConfigs StageConfigs(PersonSource source) {
  PerceptionConfigs c;
  c.detector.person_source = source;
  c.detector.model_path = ModelPath();
  return c;
}

void BM_PerceptionStep(benchmark::State& state) {
  const Frame& f = TheFrame();
  PerceptionStage stage(StageConfigs(PersonSource::kBag));
  OdometrySample odom;
  TimeNs t = 0;
  double detection_s = 0.0, tracking_s = 0.0, classification_s = 0.0;
  for (auto _ : state) {
    DepthFrame depth = f.depth;  // a copy per frame, as a replay hands one over
    depth.stamp_ns = t;
    odom.stamp_ns = t;
    benchmark::DoNotOptimize(stage.Step({depth, f.camera, odom, &f.people}));
    t += 66'666'667;
    const DetectionSummary& parts = stage.last_detection();
    detection_s += parts.detection_cost_s;
    tracking_s += parts.tracking_cost_s;
    classification_s += parts.classification_cost_s;
  }
  const double frames = static_cast<double>(state.iterations());
  state.counters["detection_ms"] = 1e3 * detection_s / frames;
  state.counters["tracking_ms"] = 1e3 * tracking_s / frames;
  state.counters["classification_ms"] = 1e3 * classification_s / frames;
  state.counters["filtered_points"] = stage.last_detection().num_filtered;
}
BENCHMARK(BM_PerceptionStep)->Unit(benchmark::kMillisecond);

void BM_FastestDet(benchmark::State& state) {
  FastestDetOptions options;
  options.model_path = ModelPath();
  const FastestDet detector(options);
  ColorFrame color;
  color.width_px = 640;
  color.height_px = 360;
  color.bgr.assign(640 * 360 * 3, 0);
  for (std::size_t i = 0; i < color.bgr.size(); ++i) color.bgr[i] = static_cast<std::uint8_t>(i * 7 % 251);
  for (auto _ : state) benchmark::DoNotOptimize(detector.Detect(color));
}
BENCHMARK(BM_FastestDet)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pccbf::pipeline

BENCHMARK_MAIN();
