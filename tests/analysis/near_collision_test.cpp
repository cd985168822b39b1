#include "analysis/near_collision.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace pccbf::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr TimeNs kTickNs = 100'000'000;

// Ticks every 0.1 s from t = 0 with the given static and dynamic clearances.
std::vector<TickRecord> Ticks(const std::vector<double>& static_m, const std::vector<double>& dynamic_m) {
  std::vector<TickRecord> records;
  for (std::size_t i = 0; i < static_m.size(); ++i) {
    TickRecord r;
    r.time_ns = static_cast<TimeNs>(i) * kTickNs;
    r.tick = i;
    r.planned = true;
    r.static_clearance_m = static_m[i];
    r.dynamic_clearance_m = dynamic_m[i];
    records.push_back(r);
  }
  return records;
}

TEST(NearCollisions, RunsBelowTheDistanceMergeAcrossShortGapsAndKeepTheirWorstTick) {
  ReportConfig config;  // 0.2 m, merge gap 1 s
  // Static approach at ticks 2-4 (worst 0.05 m at 3), clear 5-6, again at 7; far later at 20.
  std::vector<double> s(22, 1.0);
  s[2] = 0.15;
  s[3] = 0.05;
  s[4] = 0.12;
  s[7] = 0.18;
  s[20] = 0.1;
  const std::vector<NearCollisionEvent> events = FindNearCollisions(Ticks(s, std::vector<double>(22, kInf)), config);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].start_ns, 2 * kTickNs);
  EXPECT_EQ(events[0].end_ns, 7 * kTickNs);
  EXPECT_EQ(events[0].worst_tick, 3u);
  EXPECT_DOUBLE_EQ(events[0].min_clearance_m, 0.05);
  EXPECT_EQ(events[0].obstacle, "static");
  EXPECT_EQ(events[0].track_id, -1);
  EXPECT_TRUE(events[0].causes.empty());
  EXPECT_EQ(events[1].worst_tick, 20u);
  config.event_merge_gap_s = 0.2;
  EXPECT_EQ(FindNearCollisions(Ticks(s, std::vector<double>(22, kInf)), config).size(), 3u);
}

TEST(NearCollisions, ALateTrackComesFirstThenTheFallbackAndTheFieldDivergence) {
  std::vector<TickRecord> records =
      Ticks(std::vector<double>(10, 2.0), {kInf, kInf, kInf, kInf, 0.6, 0.3, 0.1, 0.15, 0.5, kInf});
  for (int i = 4; i <= 8; ++i) {
    records[i].nearest_track_id = i < 6 ? 3 : 4;  // Track 3 lost after tick 5; track 4 born at tick 6.
    records[i].nearest_track_first_ns = i < 6 ? 4 * kTickNs : 6 * kTickNs;
    records[i].field_diff = 0.0;
  }
  records[7].fallback = FallbackCommand::kBrake;
  records[7].field_diff = 0.4;
  const std::vector<NearCollisionEvent> events = FindNearCollisions(records, ReportConfig{});
  ASSERT_EQ(events.size(), 1u);
  const NearCollisionEvent& e = events[0];
  EXPECT_EQ(e.start_ns, 6 * kTickNs);
  EXPECT_EQ(e.end_ns, 7 * kTickNs);
  EXPECT_EQ(e.obstacle, "dynamic");
  EXPECT_EQ(e.track_id, 4);
  ASSERT_EQ(e.causes.size(), 3u);
  EXPECT_EQ(e.causes[0].code, "late_track");
  EXPECT_EQ(e.causes[0].evidence,
            "track #4 was first tracked 0.00 s before the closest approach (report.late_track_s = 1 s)");
  EXPECT_EQ(e.causes[1].code, "fallback");
  EXPECT_EQ(e.causes[1].evidence,
            "the planner failed at 1 of the event's 2 ticks; the fallback stopped the robot, keeping the last "
            "plan's turn (mpc.fallback brake) at 1");
  EXPECT_EQ(e.causes[2].code, "field_divergence");
  EXPECT_NE(e.causes[2].evidence.find("0.4"), std::string::npos);

  // The re-birth inside the event: start it a tick earlier.
  ReportConfig wider;
  wider.near_collision_distance_m = 0.4;
  const std::vector<NearCollisionEvent> wide = FindNearCollisions(records, wider);
  ASSERT_EQ(wide.size(), 1u);
  ASSERT_GE(wide[0].causes.size(), 2u);
  EXPECT_EQ(wide[0].causes[1].code, "track_reborn");
  EXPECT_EQ(wide[0].causes[1].evidence,
            "the nearest obstacle's track #3 was lost after 0.500 s and #4 was born in its place at 0.600 s");
}

// The ticks of `Ticks` with ground truth: pedestrian "walker" at the given clearances, the
// nearest static solid "box 0" 1 m away.
std::vector<TickRecord> WithTruth(std::vector<TickRecord> records, const std::vector<double>& pedestrian_m) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    records[i].has_truth = true;
    records[i].truth_static_clearance_m = 1.0;
    records[i].truth_static = "box 0";
    records[i].truth_pedestrian_clearance_m = pedestrian_m[i];
    records[i].truth_pedestrian = "walker";
  }
  return records;
}

TEST(NearCollisions, GroundTruthRulesWhenTheBagHasItAndAnUntrackedPedestrianIsTheCause) {
  // The map saw nothing near (2 m static, no dynamic point); the truth has the walker at 0.05 m.
  std::vector<TickRecord> records = WithTruth(Ticks(std::vector<double>(8, 2.0), std::vector<double>(8, kInf)),
                                              {1.5, 0.9, 0.15, 0.05, 0.0, 0.1, 0.6, 1.2});
  records[4].fallback = FallbackCommand::kPreviousPlan;
  const std::vector<NearCollisionEvent> events = FindNearCollisions(records, ReportConfig{});
  ASSERT_EQ(events.size(), 1u);
  const NearCollisionEvent& e = events[0];
  EXPECT_EQ(e.clearance_source, ClearanceSource::kGroundTruth);
  EXPECT_EQ(e.start_ns, 2 * kTickNs);
  EXPECT_EQ(e.end_ns, 5 * kTickNs);
  EXPECT_EQ(e.worst_tick, 4u);
  EXPECT_EQ(e.min_clearance_m, 0.0);
  EXPECT_EQ(e.obstacle, "dynamic");
  EXPECT_EQ(e.name, "walker");
  EXPECT_EQ(e.track_id, -1);
  ASSERT_EQ(e.causes.size(), 2u);
  EXPECT_EQ(e.causes[0].code, "not_tracked");
  EXPECT_EQ(e.causes[0].evidence,
            "ground truth puts pedestrian walker 0.000 m from the footprint at the worst tick, but no tracked "
            "obstacle lay within 0.5 m of it (report.track_match_m); a track matched it at 0 of the event's 4 ticks");
  EXPECT_EQ(e.causes[1].code, "fallback");
  EXPECT_EQ(e.causes[1].evidence,
            "the planner failed at 1 of the event's 4 ticks; the fallback drove the last plan's inputs on "
            "(mpc.fallback previous_plan) at 1");

  // A track on the walker, born a tick before the worst: tracked late instead.
  for (int i = 3; i <= 5; ++i) {
    records[i].truth_track_id = 7;
    records[i].truth_track_first_ns = 3 * kTickNs;
  }
  const std::vector<NearCollisionEvent> tracked = FindNearCollisions(records, ReportConfig{});
  ASSERT_EQ(tracked.size(), 1u);
  EXPECT_EQ(tracked[0].track_id, 7);
  ASSERT_FALSE(tracked[0].causes.empty());
  EXPECT_EQ(tracked[0].causes[0].code, "late_track");
  EXPECT_EQ(tracked[0].causes[0].evidence,
            "track #7 was first tracked 0.10 s before the closest approach (report.late_track_s = 1 s)");
}

TEST(NearCollisions, WithGroundTruthAStaticSolidIsNamedAndTheMapIsIgnored) {
  // The map would put a static point at 0.05 m; the truth keeps everything 0.5 m away but
  // box 0 at 0.12 m at tick 2.
  std::vector<TickRecord> records = WithTruth(Ticks({0.05, 0.05, 0.05}, {kInf, kInf, kInf}), {0.5, 0.5, 0.5});
  records[2].truth_static_clearance_m = 0.12;
  const std::vector<NearCollisionEvent> events = FindNearCollisions(records, ReportConfig{});
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].worst_tick, 2u);
  EXPECT_EQ(events[0].start_ns, 2 * kTickNs);
  EXPECT_EQ(events[0].obstacle, "static");
  EXPECT_EQ(events[0].name, "box 0");
  EXPECT_DOUBLE_EQ(events[0].min_clearance_m, 0.12);
  EXPECT_TRUE(events[0].causes.empty());
  EXPECT_EQ(ClearanceSourceOf(records), ClearanceSource::kGroundTruth);
  EXPECT_EQ(ClearanceSourceOf(Ticks({0.05}, {kInf})), ClearanceSource::kMap);
}

TEST(TickRecorder, MatchesThePedestrianToTheNearestTrackWithinTheMatchDistance) {
  TickRecorder recorder(Parameters{});  // report.track_match_m 0.5 m.
  const pipeline::PlanResult plan;
  pipeline::PerceptionOutput perception;
  const auto obstacle = [](int id, double x_m, double y_m) {
    pipeline::DynamicObstacle o;
    o.track_id = id;
    o.position_m = {x_m, y_m};
    return o;
  };
  perception.dynamic_obstacles = {obstacle(4, 2.3, 1.0), obstacle(9, 2.0, 1.1), obstacle(2, 2.6, 1.0)};
  TruthClearance truth;
  truth.static_m = 1.5;
  truth.static_name = "box 0";
  truth.pedestrian_m = 0.8;
  truth.pedestrian_name = "walker";
  truth.pedestrian_position_m = {2.0, 1.0};
  PlannerTick tick{3 * kTickNs, 3, false, "no pose at the tick", nullptr, plan};
  tick.perception = &perception;
  tick.truth = &truth;
  recorder.Record(tick);
  // Only track 4 is left, 0.6 m away: the walker has no track.
  perception.dynamic_obstacles = {obstacle(4, 2.6, 1.0)};
  tick.time_ns = 4 * kTickNs;
  tick.index = 4;
  recorder.Record(tick);

  const std::vector<TickRecord>& records = recorder.records();
  ASSERT_EQ(records.size(), 2u);
  EXPECT_TRUE(records[0].has_truth);
  EXPECT_FALSE(records[0].has_pose);  // The tick did not plan.
  EXPECT_EQ(records[0].truth_static_clearance_m, 1.5);
  EXPECT_EQ(records[0].truth_static, "box 0");
  EXPECT_EQ(records[0].truth_pedestrian_clearance_m, 0.8);
  EXPECT_EQ(records[0].truth_pedestrian, "walker");
  EXPECT_EQ(records[0].truth_track_id, 9);  // 0.1 m from the truth; track 4 is 0.3 m.
  EXPECT_EQ(records[0].truth_track_first_ns, 3 * kTickNs);
  EXPECT_EQ(records[1].truth_track_id, -1);
}

TEST(TickRecorder, RecordsWhatTheFallbackRuleCommanded) {
  pipeline::PlanResult failed;
  failed.fallback_used = true;
  failed.command_source = pipeline::CommandSource::kFallback;
  pipeline::PlanResult first_failed = failed;
  first_failed.command_source = pipeline::CommandSource::kNoSolution;
  pipeline::PlanResult solved;
  solved.command_source = pipeline::CommandSource::kSolution;
  for (const pipeline::FallbackRule rule : {pipeline::FallbackRule::kPreviousPlan, pipeline::FallbackRule::kBrake}) {
    Parameters parameters;
    parameters.mpc.fallback = rule;
    TickRecorder recorder(parameters);
    recorder.Record(PlannerTick{kTickNs, 1, true, "", nullptr, first_failed});
    recorder.Record(PlannerTick{2 * kTickNs, 2, true, "", nullptr, solved});
    recorder.Record(PlannerTick{3 * kTickNs, 3, true, "", nullptr, failed});
    const std::vector<TickRecord>& r = recorder.records();
    ASSERT_EQ(r.size(), 3u);
    EXPECT_EQ(r[0].fallback, FallbackCommand::kZero);
    EXPECT_EQ(r[1].fallback, FallbackCommand::kNone);
    EXPECT_FALSE(r[1].fell_back());
    EXPECT_EQ(r[2].fallback,
              rule == pipeline::FallbackRule::kBrake ? FallbackCommand::kBrake : FallbackCommand::kPreviousPlan);
  }
}

// A walker tracked for 2 s at (1, 0) m/s turns away at 1.5 s: the prediction made 1 s before
// the closest approach is 1 m off, which is a cause; one that held is not.
TEST(NearCollisions, APredictionThatMissedTheObstacleByMoreThanTheLimitIsACause) {
  std::vector<double> dynamic(21, 2.0);
  dynamic[20] = 0.1;
  std::vector<TickRecord> records = Ticks(std::vector<double>(21, kInf), dynamic);
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.1 * i;
    const Eigen::Vector2d position = t <= 1.5 ? Eigen::Vector2d(t, 0.0) : Eigen::Vector2d(1.5, t - 1.5);
    records[i].tracks[5] = {position, t < 1.5 ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d(0.0, 1.0)};
    records[i].nearest_track_id = 5;
  }
  ReportConfig config;
  config.late_track_s = 0.0;
  std::vector<NearCollisionEvent> events = FindNearCollisions(records, config);
  ASSERT_EQ(events.size(), 1u);
  ASSERT_EQ(events[0].causes.size(), 1u);
  EXPECT_EQ(events[0].causes[0].code, "prediction_off");
  // Predicted at 1.0 s for 2.0 s: (2, 0); it was at (1.5, 0.5): 0.71 m off.
  EXPECT_NE(events[0].causes[0].evidence.find("(2.00, 0.00) m"), std::string::npos) << events[0].causes[0].evidence;
  EXPECT_NE(events[0].causes[0].evidence.find("0.71 m off"), std::string::npos) << events[0].causes[0].evidence;

  config.prediction_error_m = 0.8;
  events = FindNearCollisions(records, config);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(events[0].causes.empty());
}

TEST(NearCollisions, AMapPointWithinDeltaThatNoRiskPointCoveredIsACause) {
  std::vector<double> s(6, 1.0);
  s[3] = 0.05;
  std::vector<TickRecord> records = Ticks(s, std::vector<double>(6, kInf));
  records[3].unrisked_point_distance_m = 0.3;
  records[3].unrisked_point_m = {1.25, -0.5};
  const std::vector<NearCollisionEvent> events = FindNearCollisions(records, ReportConfig{});
  ASSERT_EQ(events.size(), 1u);
  ASSERT_EQ(events[0].causes.size(), 1u);
  EXPECT_EQ(events[0].causes[0].code, "unrisked_map_point");
  EXPECT_NE(events[0].causes[0].evidence.find("(1.25, -0.50) m lay 0.300 m from the robot"), std::string::npos)
      << events[0].causes[0].evidence;
}

TEST(NearCollisions, NoTickBelowTheDistanceAndNoFallbackIsNoEvent) {
  EXPECT_TRUE(FindNearCollisions(Ticks({1.0, 0.5, kInf}, {kInf, 0.9, 0.3}), ReportConfig{}).empty());
  EXPECT_TRUE(FindNearCollisions({}, ReportConfig{}).empty());
}

}  // namespace
}  // namespace pccbf::analysis
