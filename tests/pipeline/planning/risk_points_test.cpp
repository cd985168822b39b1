#include "pipeline/planning/risk_points.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace pccbf::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A previous prediction p_0..p_N driving along `heading` at `step_m` per step from `start`.
std::vector<Eigen::Vector2d> Line(const Eigen::Vector2d& start, double heading, double step_m, int N) {
  std::vector<Eigen::Vector2d> p;
  for (int k = 0; k <= N; ++k) p.push_back(start + k * step_m * Eigen::Vector2d(std::cos(heading), std::sin(heading)));
  return p;
}

KdTree3 Tree(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Eigen::Vector3d> lifted;
  for (const Eigen::Vector2d& p : points) lifted.emplace_back(p.x(), p.y(), 0.0);
  return KdTree3(lifted);
}

// The point `offset_m` to the left of step k of `line`.
Eigen::Vector2d Beside(const std::vector<Eigen::Vector2d>& line, int k, double offset_m) {
  const Eigen::Vector2d d = (line[1] - line[0]).normalized();
  return line[k] + offset_m * Eigen::Vector2d(-d.y(), d.x());
}

TEST(PlanningRiskPoints, ForwardAndInverseDetectionFindTheFirstAndLastCollision) {
  // Driving along 2.3 rad (up and to the left); obstacles 0.2 m beside steps 7, 8 and 22.
  const std::vector<Eigen::Vector2d> line = Line({1.0, -2.0}, 2.3, 0.12, 30);
  const KdTree3 tree = Tree({Beside(line, 7, 0.2), Beside(line, 8, 0.2), Beside(line, 22, -0.2), {40.0, 40.0}});
  const RiskPointsConfig risk;  // eq. (9)
  const CbfConfig cbf;          // delta_s 0.271 > 0.2
  const std::vector<RiskPoint> found = DetectStaticRiskPoints(line, tree, risk, cbf, 0.1);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].source, RiskSource::kForward);
  EXPECT_EQ(found[0].kind, RiskKind::kStatic);
  EXPECT_TRUE(found[0].position_m.isApprox(Beside(line, 7, 0.2)));
  EXPECT_EQ(found[1].source, RiskSource::kInverse);
  EXPECT_TRUE(found[1].position_m.isApprox(Beside(line, 22, -0.2)));
  // The first step with h <= 0: step 7's neighbour 0.2 m away, and steps 6 and 21 are
  // sqrt(0.2^2 + 0.12^2) = 0.233 m away, also inside delta_s.
  EXPECT_EQ(found[0].step, 6);
  EXPECT_EQ(found[1].step, 23);
}

TEST(PlanningRiskPoints, NoCollisionNoStaticRiskPoint) {
  const std::vector<Eigen::Vector2d> line = Line({0.0, 0.0}, -0.4, 0.1, 30);
  const KdTree3 tree = Tree({Beside(line, 10, 0.3)});
  const std::vector<RiskPoint> found = DetectStaticRiskPoints(line, tree, RiskPointsConfig{}, CbfConfig{}, 0.1);
  EXPECT_TRUE(found.empty());
}

TEST(PlanningRiskPoints, UpstreamThresholds) {
  // A point 0.45 m beside step 4: outside delta_s = 0.333 but inside upstream's 0.533 m forward
  // threshold; a point 0.3 m beside step 27 is inside the 0.311 m inverse threshold; a point
  // 0.3 m beside step 10 is not searched by the inverse pass (first half of the horizon).
  const std::vector<Eigen::Vector2d> line = Line({0.0, 0.0}, 0.0, 0.1, 30);
  const KdTree3 tree = Tree({Beside(line, 4, 0.45), Beside(line, 10, 0.3), Beside(line, 27, 0.3)});
  CbfConfig cbf;
  cbf.delta_s_m = 0.333;
  RiskPointsConfig risk;
  risk.static_detection = StaticDetection::kThresholds;
  risk.inverse_second_half_only = true;
  std::vector<RiskPoint> found = DetectStaticRiskPoints(line, tree, risk, cbf, 0.1);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].source, RiskSource::kForward);
  EXPECT_TRUE(found[0].position_m.isApprox(Beside(line, 4, 0.45)));
  EXPECT_EQ(found[1].source, RiskSource::kInverse);
  EXPECT_TRUE(found[1].position_m.isApprox(Beside(line, 27, 0.3)));

  risk.static_detection = StaticDetection::kBarrier;  // eq. (9) misses the 0.45 m point
  found = DetectStaticRiskPoints(line, tree, risk, cbf, 0.1);
  ASSERT_FALSE(found.empty());
  EXPECT_TRUE(found[0].position_m.isApprox(Beside(line, 10, 0.3)));
}

TEST(PlanningRiskPoints, UpstreamNearestStep1AndOccupiedState) {
  // Slot 1 holds the static point nearest to step 1 whatever its distance; a predicted state
  // inside a voxel becomes a risk point itself, truncated to the 0.05 m grid.
  const std::vector<Eigen::Vector2d> line = Line({0.02, 0.02}, 0.0, 0.1, 30);
  const KdTree3 tree = Tree({{1.55, 0.05}, {0.1, 1.0}});
  RiskPointsConfig risk;
  risk.static_detection = StaticDetection::kThresholds;
  risk.use_nearest_step1_point = true;
  risk.use_occupied_state_point = true;
  risk.use_last_step = false;
  const std::vector<RiskPoint> found = DetectStaticRiskPoints(line, tree, risk, CbfConfig{}, 0.1);
  ASSERT_EQ(found.size(), 4u);
  EXPECT_EQ(found[0].source, RiskSource::kOccupiedState);
  EXPECT_EQ(found[0].step, 15);  // p_15 = (1.52, 0.02) lies in the voxel centred at (1.55, 0.05)
  EXPECT_NEAR(found[0].position_m.x(), 1.5, 1e-9);
  EXPECT_NEAR(found[0].position_m.y(), 0.0, 1e-9);
  EXPECT_EQ(found[1].source, RiskSource::kForward);
  EXPECT_EQ(found[2].source, RiskSource::kInverse);
  EXPECT_EQ(found[3].source, RiskSource::kNearestStep1);
  EXPECT_EQ(found[3].position_m, Eigen::Vector2d(0.1, 1.0));
}

TEST(PlanningRiskPoints, HistoryRemovalBehindTheRobotWorksDrivingAlongMinusY) {
  // The robot at (2, 5) faces -y (heading -pi/2). A point 1 m ahead of it (lower y) stays; one
  // 0.5 m behind it goes; so does one beyond history_max_range_m. Upstream's x rule gets the
  // first wrong: the point ahead has x < x_robot + 0.3, so it is dropped.
  const UnicycleState robot{2.0, 5.0, -kPi / 2};
  RiskPointsConfig risk;  // behind_robot, margin 0.3, range 5
  EXPECT_TRUE(IsHistoryPointValid({2.1, 4.0}, robot, risk));
  EXPECT_TRUE(IsHistoryPointValid({1.5, 5.2}, robot, risk));   // beside, 0.2 m behind: within the margin
  EXPECT_FALSE(IsHistoryPointValid({2.0, 5.5}, robot, risk));
  EXPECT_FALSE(IsHistoryPointValid({2.0, -0.5}, robot, risk));  // 5.5 m ahead: out of range
  risk.history_removal = HistoryRemoval::kXAhead;
  EXPECT_FALSE(IsHistoryPointValid({2.1, 4.0}, robot, risk));
  EXPECT_TRUE(IsHistoryPointValid({2.4, 5.5}, robot, risk));

  RiskHistory history(RiskPointsConfig{});
  RiskPoint ahead;
  ahead.position_m = {2.1, 4.0};
  ahead.key = CellKey(ahead.position_m, 0.1);
  RiskPoint behind = ahead;
  behind.source = RiskSource::kInverse;
  behind.position_m = {2.0, 5.5};
  behind.key = CellKey(behind.position_m, 0.1);
  history.Add({ahead, behind});
  history.Prune(robot);
  ASSERT_EQ(history.points().size(), 1u);
  EXPECT_EQ(history.points()[0].position_m, ahead.position_m);
}

TEST(PlanningRiskPoints, HistoryIsDeduplicatedByCell) {
  // The same voxel is detected on three ticks (upstream appends it each time, §7.2.3).
  RiskPoint p;
  p.source = RiskSource::kForward;
  p.step = 4;
  p.position_m = {-3.25, 1.75};
  p.key = CellKey(p.position_m, 0.1);
  RiskPoint near = p;  // in the same 0.1 m cell
  near.position_m = {-3.21, 1.79};
  near.key = CellKey(near.position_m, 0.1);
  RiskPoint other = p;
  other.position_m = {-3.15, 1.75};
  other.key = CellKey(other.position_m, 0.1);
  ASSERT_EQ(p.key, near.key);
  ASSERT_NE(p.key, other.key);

  RiskHistory dedup(RiskPointsConfig{});
  dedup.Add({p});
  dedup.Add({near, other});
  dedup.Add({p});
  ASSERT_EQ(dedup.points().size(), 2u);
  EXPECT_EQ(dedup.points()[0].source, RiskSource::kHistory);  // from an earlier tick
  EXPECT_EQ(dedup.points()[0].step, -1);
  EXPECT_EQ(dedup.points()[1].source, RiskSource::kHistory);

  RiskPointsConfig upstream;
  upstream.history_dedup = false;
  RiskHistory repeats(upstream);
  repeats.Add({p});
  repeats.Add({near, other});
  repeats.Add({p});
  EXPECT_EQ(repeats.points().size(), 4u);
}

// A walker crossing the path: x = 2, moving along -y at 1 m/s, starting at y = 1.
FtdMap CrossingWalker(const FtdConfig& ftd) {
  DynamicObstacle o;
  o.track_id = 7;
  o.position_m = {2.0, 1.0};
  o.velocity_mps = {0.0, -1.0};
  o.points_W = {{2.0, 1.0, 0.2}, {2.1, 1.1, 0.2}};
  PerceptionOutput out;
  out.dynamic_obstacles = {o};
  out.dynamic_points_W = o.points_W;
  FtdMap map(ftd, RiskPointsConfig{});
  map.Update(0, out);
  return map;
}

TEST(PlanningRiskPoints, DynamicRiskPointsAtEachStepWhereEq11Fails) {
  // The robot's previous prediction stays at (2, -0.1) (it is waiting): the walker's cloud is
  // within delta_d = 0.271 m of it only at steps 9..14 (its points at y = 1 - 0.1 k and
  // (2.1, 1.1 - 0.1 k)).
  const FtdConfig ftd;
  const FtdMap map = CrossingWalker(ftd);
  const std::vector<Eigen::Vector2d> previous(31, Eigen::Vector2d(2.0, -0.1));
  RiskPointsConfig paper;
  paper.dynamic_rows = DynamicRows::kPerStep;
  const std::vector<RiskPoint> found = DetectDynamicRiskPoints(previous, map, 30, paper, CbfConfig{});
  std::vector<int> steps;
  for (const RiskPoint& r : found) {
    steps.push_back(r.step);
    EXPECT_EQ(r.kind, RiskKind::kDynamic);
    EXPECT_EQ(r.source, RiskSource::kDynamicCloud);
    EXPECT_EQ(r.key, 7);
    EXPECT_LT((r.position_m - previous[r.step]).norm(), 0.271);
    // The row's next point is the same point one step further along the track.
    EXPECT_TRUE(r.next_position_m.isApprox(r.position_m + Eigen::Vector2d(0.0, -0.1), 1e-12));
  }
  EXPECT_EQ(steps, (std::vector<int>{9, 10, 11, 12, 13, 14}));
}

TEST(PlanningRiskPoints, AWalkerThatBreaksEq11AtOneStepConstrainsEveryStep) {
  // As above, the walker comes within delta_d only at steps 9..14; whole-track rows give its
  // point nearest the prediction at every step, the cloud's nearest where it is near.
  const FtdConfig ftd;
  const FtdMap map = CrossingWalker(ftd);
  const std::vector<Eigen::Vector2d> previous(31, Eigen::Vector2d(2.0, -0.1));
  EXPECT_EQ(TracksBreakingEq11(previous, map, 30, CbfConfig{}), (std::vector<std::int64_t>{7}));
  const std::vector<RiskPoint> found = DetectDynamicRiskPoints(previous, map, 30, RiskPointsConfig{}, CbfConfig{});
  ASSERT_EQ(found.size(), 30u);
  for (int k = 0; k < 30; ++k) {
    const RiskPoint& r = found[k];
    EXPECT_EQ(r.step, k);
    EXPECT_EQ(r.source, RiskSource::kDynamicTrack);
    EXPECT_EQ(r.key, 7);
    // Of the two points at (2, 1 - 0.1 k) and (2.1, 1.1 - 0.1 k), the one nearer (2, -0.1).
    const Eigen::Vector2d a(2.0, 1.0 - 0.1 * k);
    const Eigen::Vector2d b(2.1, 1.1 - 0.1 * k);
    const Eigen::Vector2d nearer = (a - previous[k]).norm() <= (b - previous[k]).norm() ? a : b;
    EXPECT_TRUE(r.position_m.isApprox(nearer, 1e-9)) << "step " << k;
    EXPECT_TRUE(r.next_position_m.isApprox(r.position_m + Eigen::Vector2d(0.0, -0.1), 1e-9));
  }

  // A prediction far from the walker: nothing, unless the track is held from an earlier tick.
  const std::vector<Eigen::Vector2d> far(31, Eigen::Vector2d(-5.0, -5.0));
  EXPECT_TRUE(TracksBreakingEq11(far, map, 30, CbfConfig{}).empty());
  EXPECT_TRUE(DetectDynamicRiskPoints(far, map, 30, RiskPointsConfig{}, CbfConfig{}).empty());
  EXPECT_EQ(DetectDynamicRiskPoints(far, map, 30, RiskPointsConfig{}, CbfConfig{}, {7}).size(), 30u);
}

TEST(PlanningRiskPoints, ATrackIsHeldForTheHoldAfterItLastBrokeEq11) {
  RiskPointsConfig risk;
  risk.dynamic_hold_s = 2.0;
  DynamicTrackMemory memory(risk);
  constexpr TimeNs kSecond = 1'000'000'000;
  memory.Note({3, 7}, 0);
  memory.Note({7}, kSecond);
  EXPECT_EQ(memory.Held(2 * kSecond), (std::vector<std::int64_t>{3, 7}));
  EXPECT_EQ(memory.Held(2 * kSecond + 1), (std::vector<std::int64_t>{7}));
  memory.Note({}, 3 * kSecond + 1);
  EXPECT_TRUE(memory.Held(3 * kSecond + 1).empty());
}

TEST(PlanningRiskPoints, UpstreamKfCentresConstrainEveryStepWithTheOneStepOffset) {
  FtdConfig ftd;
  ftd.num_steps = 30;
  const FtdMap map = CrossingWalker(ftd);
  RiskPointsConfig risk;
  risk.dynamic_source = DynamicRiskSource::kKfCentre;
  const std::vector<Eigen::Vector2d> previous(31, Eigen::Vector2d(-5.0, -5.0));  // far away
  const std::vector<RiskPoint> found = DetectDynamicRiskPoints(previous, map, 30, risk, CbfConfig{});
  ASSERT_EQ(found.size(), 29u);  // k = 0..N-2, whatever the distance
  for (int k = 0; k < 29; ++k) {
    EXPECT_EQ(found[k].step, k);
    EXPECT_EQ(found[k].source, RiskSource::kKfCentre);
    EXPECT_TRUE(found[k].position_m.isApprox(map.tracks()[0].centres_m[k + 1]));
    EXPECT_TRUE(found[k].next_position_m.isApprox(map.tracks()[0].centres_m[k + 2]));
  }
}

}  // namespace
}  // namespace pccbf::pipeline
