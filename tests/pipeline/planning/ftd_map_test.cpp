#include "pipeline/planning/ftd_map.hpp"

#include <gtest/gtest.h>

namespace pccbf::pipeline {
namespace {

constexpr TimeNs kSecond = 1'000'000'000;

DynamicObstacle Walker(int id, const Eigen::Vector2d& position, const Eigen::Vector2d& velocity) {
  DynamicObstacle o;
  o.track_id = id;
  o.position_m = position;
  o.velocity_mps = velocity;
  // Two points in the height band, one above it (a raised arm at 1.5 m).
  o.points_W = {{position.x() + 0.1, position.y(), 0.2},
                {position.x() - 0.1, position.y() + 0.05, 0.3},
                {position.x(), position.y(), 1.5}};
  return o;
}

PerceptionOutput Scene(TimeNs stamp_ns, std::vector<DynamicObstacle> obstacles) {
  PerceptionOutput out;
  out.stamp_ns = stamp_ns;
  // A leg in the band, a table top above it, one floor point below it.
  out.static_occupied_W = {{2.05, -0.35, 0.15}, {2.05, -0.35, 0.75}, {1.0, 1.0, 0.0}};
  out.dynamic_obstacles = std::move(obstacles);
  for (const DynamicObstacle& o : out.dynamic_obstacles) {
    out.dynamic_points_W.insert(out.dynamic_points_W.end(), o.points_W.begin(), o.points_W.end());
  }
  return out;
}

TEST(PlanningFtdMap, StaticMapIsTheHeightBandProjected) {
  const FtdConfig ftd;
  const RiskPointsConfig risk;  // band [0.05, 0.35] m
  FtdMap map(ftd, risk);
  map.Update(0, Scene(0, {}));
  ASSERT_EQ(map.static_tree().size(), 1u);
  EXPECT_EQ(map.static_tree().points()[0], Eigen::Vector3d(2.05, -0.35, 0.0));
}

TEST(PlanningFtdMap, DynamicPointsMoveAlongTheirOwnPredictedTrack) {
  // Two walkers with different velocities (paper model: each cloud follows its own track).
  FtdConfig ftd;
  ftd.num_steps = 17;
  ftd.step_s = 0.1;
  const RiskPointsConfig risk;
  FtdMap map(ftd, risk);
  const PerceptionOutput scene =
      Scene(3 * kSecond, {Walker(4, {3.0, 1.0}, {0.0, -1.1}), Walker(9, {5.0, -2.0}, {0.4, 0.3})});
  map.Update(3 * kSecond, scene);
  ASSERT_EQ(map.tracks().size(), 2u);
  for (int k = 0; k < ftd.num_steps; ++k) {
    const DynamicCloud& cloud = map.dynamic_cloud(k);
    ASSERT_EQ(cloud.points_m.size(), 4u);  // the points above the band are gone
    // A new filter starts at the tracked centre with the tracker's velocity: p + k dt v.
    const double t = k * ftd.step_s;
    EXPECT_NEAR(cloud.points_m[0].x(), 3.1, 1e-12);
    EXPECT_NEAR(cloud.points_m[0].y(), 1.0 - 1.1 * t, 1e-12);
    EXPECT_NEAR(cloud.points_m[2].x(), 5.1 + 0.4 * t, 1e-12);
    EXPECT_NEAR(cloud.points_m[3].y(), -1.95 + 0.3 * t, 1e-12);
    EXPECT_EQ(cloud.points_m[3].z(), 0.0);
    EXPECT_EQ(cloud.track_index[0], 0);
    EXPECT_EQ(cloud.track_index[3], 1);
  }
  EXPECT_EQ(map.tracks()[1].centres_m.size(), 18u);  // k = 0..N
}

TEST(PlanningFtdMap, PredictionStartsAtTheTickTimeWithStamps) {
  // Perception measured at 1.00 s, the planner ticks at 1.25 s: P_dyn,0 is 0.25 s ahead.
  const FtdConfig ftd;
  const RiskPointsConfig risk;
  FtdMap map(ftd, risk);
  map.Update(kSecond + kSecond / 4, Scene(kSecond, {Walker(1, {2.0, 0.0}, {1.0, 0.0})}));
  EXPECT_NEAR(map.dynamic_cloud(0).points_m[0].x(), 2.1 + 0.25, 1e-12);
  EXPECT_NEAR(map.dynamic_cloud(10).points_m[0].x(), 2.1 + 0.25 + 1.0, 1e-12);
}

TEST(PlanningFtdMap, TreesAreNotRebuiltWhenTheirInputIsUnchanged) {
  const FtdConfig ftd;  // 30 dynamic trees
  const RiskPointsConfig risk;
  FtdMap map(ftd, risk);
  const PerceptionOutput scene = Scene(kSecond, {Walker(2, {3.0, 0.0}, {0.0, 0.5})});
  map.Update(kSecond, scene);
  EXPECT_EQ(map.num_static_builds(), 1);
  EXPECT_EQ(map.num_dynamic_builds(), 30);
  map.Update(kSecond, scene);  // same output, same tick: nothing moves
  EXPECT_EQ(map.num_static_builds(), 1);
  EXPECT_EQ(map.num_dynamic_builds(), 30);
  map.Update(kSecond + kSecond / 10, scene);  // the walker moved on: the dynamic trees follow
  EXPECT_EQ(map.num_static_builds(), 1);
  EXPECT_EQ(map.num_dynamic_builds(), 60);
  PerceptionOutput more = scene;
  more.static_occupied_W.emplace_back(4.0, 4.0, 0.2);
  map.Update(kSecond + kSecond / 10, more);
  EXPECT_EQ(map.num_static_builds(), 2);
  EXPECT_EQ(map.num_dynamic_builds(), 60);
}

TEST(PlanningFtdMap, ObsKfPredictsFromTheSecondMeasurementAndKeepsTheLastObstacle) {
  FtdConfig ftd;  // upstream §4.1
  ftd.model = PredictionModel::kObsKf;
  ftd.time_base = KalmanTimeBase::kFixed;
  const RiskPointsConfig risk;
  FtdMap map(ftd, risk);
  // First measurement: no prediction, the dynamic points stay where they are.
  map.Update(kSecond, Scene(kSecond, {Walker(1, {2.0, 0.0}, {1.0, 0.0}), Walker(2, {4.0, 1.0}, {0.0, 1.0})}));
  EXPECT_TRUE(map.tracks().empty());
  EXPECT_EQ(map.dynamic_cloud(20).points_m, map.dynamic_cloud(0).points_m);
  // Second: both filters predict, only the last obstacle listed survives, and every dynamic
  // point follows its track.
  const TimeNs t2 = kSecond + kSecond / 30;
  map.Update(t2, Scene(t2, {Walker(1, {2.033, 0.0}, {1.0, 0.0}), Walker(2, {4.0, 1.033}, {0.0, 1.0})}));
  ASSERT_EQ(map.tracks().size(), 1u);
  EXPECT_EQ(map.tracks()[0].track_id, 2);
  const Eigen::Vector2d shift = map.tracks()[0].centres_m[5] - map.tracks()[0].centres_m[0];
  EXPECT_GT(shift.y(), 0.0);
  for (std::size_t i = 0; i < map.dynamic_cloud(0).points_m.size(); ++i) {
    EXPECT_TRUE((map.dynamic_cloud(5).points_m[i].head<2>() - map.dynamic_cloud(0).points_m[i].head<2>())
                    .isApprox(shift, 1e-12));
  }
}

}  // namespace
}  // namespace pccbf::pipeline
