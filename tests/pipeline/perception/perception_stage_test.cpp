#include "pipeline/perception/perception_stage.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/pipeline/perception/synthetic_depth.hpp"

namespace pccbf::pipeline {
namespace {

using testing::RenderDepth;

constexpr TimeNs kPeriodNs = 66'666'667;  // 15 Hz, the ZED2i wrapper's rate

// A ZED2i-like camera: 640 x 360, f = 264 px, 0.3 m above the floor.
CameraModel ZedCamera() { return testing::TestCamera(640, 360, 264.0, 0.3); }

PerceptionConfigs SmallConfigs() {
  PerceptionConfigs c;
  c.map.size_x_m = 14.0;
  c.map.size_y_m = 10.0;
  c.map.size_z_m = 2.0;
  c.detector.person_source = PersonSource::kNone;
  return c;
}

// The 2-D box a world box projects to, for simulated recorded person detections.
Detections2D ProjectBox(const CameraModel& camera, const Eigen::Isometry3d& X_WC, const Box3& box, TimeNs stamp_ns) {
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d lo = box.min_m(), hi = box.max_m();
    const Eigen::Vector3d p_W((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d p_C = X_CW * p_W;
    const double u = camera.intrinsics.fx_px * p_C.x() / p_C.z() + camera.intrinsics.cx_px;
    const double v = camera.intrinsics.fy_px * p_C.y() / p_C.z() + camera.intrinsics.cy_px;
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  Detections2D d;
  d.stamp_ns = stamp_ns;
  d.boxes.push_back({u0, v0, u1 - u0, v1 - v0, 0.9, 0});
  return d;
}

struct RunResult {
  int max_dynamic = 0;  // Most dynamic obstacles in one frame.
  int first_dynamic_frame = -1;
  PerceptionOutput last;
  std::vector<PerceptionOutput> outputs;
};

// Runs `frames` frames; `scene(t_s)` gives the boxes at time t, the robot drives along +x.
template <typename Scene>
RunResult RunScene(const PerceptionConfigs& configs, int frames, double robot_speed_mps, Scene scene,
                   bool with_people = false) {
  const CameraModel camera = ZedCamera();
  PerceptionStage stage(configs);
  RunResult result;
  for (int f = 0; f < frames; ++f) {
    const TimeNs t = f * kPeriodNs;
    OdometrySample odom;
    odom.stamp_ns = t;
    odom.X_WB.translation().x() = robot_speed_mps * t * 1e-9;
    const Eigen::Isometry3d X_WC = odom.X_WB * camera.X_BC;
    const std::vector<Box3> boxes = scene(t * 1e-9);
    const DepthFrame depth = RenderDepth(camera, X_WC, boxes, t, 0.005, 100 + f, 8.0);
    Detections2D people;
    if (with_people) people = ProjectBox(camera, X_WC, boxes.back(), t);
    PerceptionOutput out = stage.Step({depth, camera, odom, with_people ? &people : nullptr});
    const int n = static_cast<int>(out.dynamic_obstacles.size());
    if (n > 0 && result.first_dynamic_frame < 0) result.first_dynamic_frame = f;
    result.max_dynamic = std::max(result.max_dynamic, n);
    result.outputs.push_back(out);
    result.last = std::move(out);
  }
  return result;
}

// A walker 0.3 x 0.4 x 1.7 m starting 3.5 m ahead, walking at (-0.8, -0.6) m/s (1 m/s).
std::vector<Box3> Walker(double t) {
  const double x = 3.5 - 0.8 * t, y = 0.3 - 0.6 * t;
  return {BoxFromCorners({x, y - 0.2, 0.0}, {x + 0.3, y + 0.2, 1.7})};
}

TEST(PerceptionStage, StaticPillarNeverBecomesDynamic) {
  // The robot drives towards a pillar at 0.2 m/s for 2 s; ego-motion must not look dynamic.
  const Box3 pillar = BoxFromCorners({2.5, -0.25, 0.0}, {2.9, 0.25, 1.2});
  const RunResult r = RunScene(SmallConfigs(), 30, 0.2, [&](double) { return std::vector<Box3>{pillar}; });
  EXPECT_EQ(r.max_dynamic, 0);
  // The static map holds the pillar's front and nothing on the floor or elsewhere.
  ASSERT_GE(r.last.static_occupied_W.size(), 30u);
  const Box3 around = BoxFromCorners({2.4, -0.35, 0.1}, {2.7, 0.35, 1.3});
  for (const Eigen::Vector3d& c : r.last.static_occupied_W) {
    EXPECT_TRUE(around.Contains(c)) << c.transpose();
  }
  EXPECT_TRUE(r.last.dynamic_points_W.empty());
}

TEST(PerceptionStage, WalkerBecomesDynamicByVotingWithItsVelocity) {
  const RunResult r = RunScene(SmallConfigs(), 40, 0.0, Walker);
  // Voting needs frame_gap = 5 frames of history first.
  EXPECT_GE(r.first_dynamic_frame, 4);
  EXPECT_LE(r.first_dynamic_frame, 10);
  ASSERT_EQ(r.last.dynamic_obstacles.size(), 1u);
  const DynamicObstacle& o = r.last.dynamic_obstacles[0];
  EXPECT_NEAR(o.velocity_mps.x(), -0.8, 0.25);
  EXPECT_NEAR(o.velocity_mps.y(), -0.6, 0.25);
  EXPECT_FALSE(o.is_human);
  EXPECT_EQ(o.detectors, kDetectorUDepth | kDetectorDbscan);
  EXPECT_FALSE(o.points_W.empty());
  EXPECT_EQ(r.last.dynamic_points_W.size(), o.points_W.size());
  // The walker's front at t = 39/15 s: x = 3.5 - 0.8 t = 1.42 m.
  EXPECT_NEAR(o.box.min_m().x(), 3.5 - 0.8 * 39 / 15.0, 0.15);
  // Its points were kept out of the static map.
  EXPECT_TRUE(r.last.static_occupied_W.empty());
}

TEST(PerceptionStage, UpstreamNeedsYoloToCallAWalkerDynamic) {
  PerceptionConfigs upstream = SmallConfigs();
  upstream.classifier.dynamic_from_voting = false;
  upstream.classifier.dynamic_from_free_space = false;
  upstream.detector.voxel_range_fraction = 0.0;
  upstream.detector.yolo_box_shrink_px = 10;
  upstream.detector.yolo_box_shrink_ratio = 0.0;
  EXPECT_EQ(RunScene(upstream, 20, 0.0, Walker).max_dynamic, 0);
  // Ours: without a box, and without voting, the walker's points land where rays had seen
  // free space, and free-space evidence calls the walker dynamic.
  PerceptionConfigs free_space = upstream;
  free_space.classifier.dynamic_from_free_space = true;
  EXPECT_EQ(RunScene(free_space, 20, 0.0, Walker).max_dynamic, 1);
  // With recorded person boxes the walker is a person, dynamic as soon as YOLO-Fusion lifts
  // its box: the voxel filter's 15 points per 0.1 m voxel at f = 264 px and skip 2 are
  // reached only within 0.1 x 264 / (2 sqrt 15) = 3.4 m, which the walker crosses at about
  // t = 0.5 s (frame 8).
  upstream.detector.person_source = PersonSource::kBag;
  const RunResult r = RunScene(upstream, 20, 0.0, Walker, /*with_people=*/true);
  EXPECT_GE(r.first_dynamic_frame, 5);
  EXPECT_LE(r.first_dynamic_frame, 10);
  ASSERT_EQ(r.last.dynamic_obstacles.size(), 1u);
  EXPECT_TRUE(r.last.dynamic_obstacles[0].is_human);
  EXPECT_EQ(r.last.dynamic_obstacles[0].detectors, kDetectorUDepth | kDetectorDbscan | kDetectorYolo);
  // The paper profile's range-normalised voxel filter and proportional rim lift it at once.
  PerceptionConfigs paper = SmallConfigs();
  paper.detector.person_source = PersonSource::kBag;
  EXPECT_EQ(RunScene(paper, 20, 0.0, Walker, /*with_people=*/true).first_dynamic_frame, 0);
}

TEST(PerceptionStage, PixelsInRecentPersonBoxesStayOutOfTheMap) {
  // A person standing 2.5 m ahead whom YOLO-Fusion does not lift (boxes beyond 1 m are
  // ignored) and voting cannot move: only the person mask keeps them out of the static map.
  PerceptionConfigs c = SmallConfigs();
  c.detector.person_source = PersonSource::kBag;
  c.detector.yolo_max_distance_m = 1.0;
  c.classifier.dynamic_from_voting = false;
  const Box3 person = BoxFromCorners({2.5, -0.2, 0.0}, {2.8, 0.2, 1.7});
  auto scene = [&](double) { return std::vector<Box3>{person}; };
  const RunResult masked = RunScene(c, 10, 0.0, scene, /*with_people=*/true);
  EXPECT_EQ(masked.max_dynamic, 0);
  EXPECT_TRUE(masked.last.static_occupied_W.empty());
  c.map.people_mask_max_age_s = 0.0;
  const RunResult unmasked = RunScene(c, 10, 0.0, scene, /*with_people=*/true);
  EXPECT_GE(unmasked.last.static_occupied_W.size(), 30u);
}

// Boxes of the latest message serve a tick without a new one while they are at most
// detector.person_boxes_reuse_s old.
TEST(PerceptionStage, TheLatestPersonBoxesServeTicksWithoutANewMessageUpToTheirAge) {
  const CameraModel camera = ZedCamera();
  const Box3 person = BoxFromCorners({2.5, -0.2, 0.0}, {2.8, 0.2, 1.7});
  OdometrySample odom;
  const Eigen::Isometry3d X_WC = odom.X_WB * camera.X_BC;
  const Detections2D people = ProjectBox(camera, X_WC, person, 0);
  // People used on a tick `ticks` frames after the boxes' own, which arrived before it.
  const auto people_used = [&](double reuse_s, int ticks) {
    PerceptionConfigs c = SmallConfigs();
    c.detector.person_source = PersonSource::kBag;
    c.detector.person_boxes_reuse_s = reuse_s;
    PerceptionStage stage(c);
    const DepthFrame first = RenderDepth(camera, X_WC, {person}, 0, 0.005, 1, 8.0);
    stage.Step({first, camera, odom, &people});
    EXPECT_EQ(stage.last_detection().num_people_2d, 1);
    const TimeNs later = ticks * kPeriodNs;
    const DepthFrame depth = RenderDepth(camera, X_WC, {person}, later, 0.005, 2, 8.0);
    OdometrySample moved = odom;
    moved.stamp_ns = later;
    stage.Step({depth, camera, moved, &people, nullptr, /*people_are_new=*/false});
    return stage.last_detection().num_people_2d;
  };
  EXPECT_EQ(people_used(0.2, 1), 1);
  EXPECT_EQ(people_used(0.2, 2), 1);  // 0.13 s
  EXPECT_EQ(people_used(0.2, 4), 0);  // 0.27 s
  EXPECT_EQ(people_used(0.0, 1), 0);
  EXPECT_EQ(people_used(1e9, 100), 1);  // Upstream: the latest, whatever its age.
}

// Upstream (§3.5): through an empty message the last YOLO-Fusion boxes stay where they were
// lifted; ours lifts only the boxes of a message. A person 3.5 m ahead (beyond the 3 m from
// which a lone YOLO box is a person) has a box at frame 0, then steps 1.5 m aside with an
// empty message.
TEST(PerceptionStage, UpstreamKeepsTheLastYoloFusionBoxesThroughAnEmptyMessage) {
  const CameraModel camera = ZedCamera();
  const Box3 person = BoxFromCorners({3.5, -0.2, 0.0}, {3.8, 0.2, 1.7});
  const Box3 aside = BoxFromCorners({3.5, 1.3, 0.0}, {3.8, 1.7, 1.7});
  OdometrySample odom;
  const Eigen::Isometry3d X_WC = odom.X_WB * camera.X_BC;
  const Detections2D boxes = ProjectBox(camera, X_WC, person, 0);
  // The y of each person box fused at the second frame.
  const auto people_at_second_frame = [&](bool keep_stale) {
    PerceptionConfigs c = SmallConfigs();
    c.detector.person_source = PersonSource::kBag;
    c.detector.keep_stale_yolo_boxes = keep_stale;
    PerceptionStage stage(c);
    stage.Step({RenderDepth(camera, X_WC, {person}, 0, 0.005, 1, 8.0), camera, odom, &boxes});
    Detections2D empty;
    empty.stamp_ns = kPeriodNs;
    OdometrySample later = odom;
    later.stamp_ns = kPeriodNs;
    stage.Step({RenderDepth(camera, X_WC, {aside}, kPeriodNs, 0.005, 2, 8.0), camera, later, &empty});
    std::vector<double> y_m;
    for (const DetectedBox& b : stage.last_fused_boxes()) {
      if (b.is_human) y_m.push_back(b.box.center_m.y());
    }
    return y_m;
  };
  EXPECT_TRUE(people_at_second_frame(false).empty());
  const std::vector<double> stale = people_at_second_frame(true);
  ASSERT_EQ(stale.size(), 1u);
  EXPECT_NEAR(stale[0], 0.0, 0.15);  // Where the person was, not where they are (y = 1.5).
}

}  // namespace
}  // namespace pccbf::pipeline
