#include "analysis/perception_bench.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/support/test_support.hpp"

namespace pccbf::analysis {
namespace {

using testing::RunPccbf;
using testing::TempDir;

// A 4 s run: a TurtleBot4 creeps 1 m forward while a pedestrian crosses 3 m ahead, fully in
// view, beside a box. Short enough for a unit test, and every figure has data.
constexpr char kWalkScenario[] = R"(name: benchwalk
duration_s: 4
floor: {size_m: [20, 20], centre_m: [3, 0]}
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [1, 0]}
obstacles:
  - {type: box, centre_m: [4.0, -1.2], size_m: [0.6, 0.6, 1.0]}
pedestrians:
  - {name: walker, waypoints_m: [[3.0, 1.6], [3.0, -1.6]], speed_mps: 1.0, size_m: [0.5, 0.35, 1.75]}
)";

// A walker along a wall, so close that its swept body takes in the wall's face, and a person
// standing still in the open.
constexpr char kWallScenario[] = R"(name: benchwall
duration_s: 4
floor: {size_m: [20, 20], centre_m: [3, 0]}
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [1, 0]}
obstacles:
  - {type: wall, from_m: [1.0, 1.0], to_m: [6.0, 1.0], height_m: 1.5, thickness_m: 0.1}
pedestrians:
  - {name: walker, waypoints_m: [[5.0, 0.7], [1.5, 0.7]], speed_mps: 1.0, size_m: [0.5, 0.35, 1.75]}
  - {name: stander, waypoints_m: [[3.0, -0.8], [3.0, -2.0]], speed_mps: 1.0, start_time_s: 100,
     size_m: [0.5, 0.35, 1.75]}
)";

// A person standing still the whole run just in front of a wall, in the open view.
constexpr char kStanderScenario[] = R"(name: benchstander
duration_s: 3
floor: {size_m: [20, 20], centre_m: [3, 0]}
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [1, 0]}
obstacles:
  - {type: wall, from_m: [2.0, 1.0], to_m: [6.0, 1.0], height_m: 1.5, thickness_m: 0.1}
pedestrians:
  - {name: stander, waypoints_m: [[4.0, 0.75], [3.0, 0.75]], speed_mps: 1.0, start_time_s: 100,
     size_m: [0.5, 0.35, 1.75]}
)";

// A Jackal drives 6 m past a cylinder and towards a box, so that a small map window leaves
// the cylinder behind before the run ends.
constexpr char kDriveByScenario[] = R"(name: benchdriveby
duration_s: 7
floor: {size_m: [20, 20], centre_m: [4, 0]}
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [6, 0], route: [[3, 0, 1.0]]}
obstacles:
  - {type: cylinder, centre_m: [2.0, -0.8], radius_m: 0.25, height_m: 1.0}
  - {type: box, centre_m: [7.5, 0.8], size_m: [0.5, 0.5, 1.0]}
)";

// A walker comes towards a Jackal and stops 0.6 m beside its route; the robot drives past him,
// and he leaves the view at its side, his legs last.
constexpr char kPassByScenario[] = R"(name: benchpassby
duration_s: 11
floor: {size_m: [24, 20], centre_m: [7, 0]}
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [12, 0], route: [[4.0, 0.3, 0.8], [9.0, -0.3, 0.7]]}
pedestrians:
  - {name: stopper, waypoints_m: [[14, -0.6], [7.5, -0.9]], speed_mps: 1.0, size_m: [0.5, 0.35, 1.75]}
)";

// A walker waits 4 m ahead of a Jackal, 0.7 m from a wall, and walks off along it at the
// robot's speed as it comes: he stays 4 m ahead, where the U-depth map no longer boxes him.
constexpr char kWalkAheadScenario[] = R"(name: benchahead
duration_s: 12
floor: {size_m: [30, 12], centre_m: [8, 0]}
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [9.5, 0], route: [[4.0, 0.0, 0.8], [9.0, 0.0, 0.8]]}
obstacles:
  - {type: wall, from_m: [-2, -1.3], to_m: [22, -1.3], height_m: 2.4, thickness_m: 0.1}
pedestrians:
  - {name: waiter, waypoints_m: [[4.8, -0.55], [20, -0.55]], speed_mps: 0.8,
     start_when: {robot_within_m: 4.0, of_m: [4.8, 0]}, size_m: [0.45, 0.35, 1.7]}
)";

std::string WriteBag(const TempDir& dir, const char* scenario, const std::string& name) {
  const std::string yaml = (dir / (name + ".yaml")).string();
  std::ofstream(yaml) << scenario;
  const std::string bag = (dir / (name + ".bag")).string();
  const testing::ProcessResult sample = RunPccbf({"sample", yaml, "--out", bag, "--quiet"});
  EXPECT_EQ(sample.exit_code, 0) << sample.err;
  return bag;
}

std::string WriteWalkBag(const TempDir& dir) { return WriteBag(dir, kWalkScenario, "walk"); }

TEST(Summarize, MedianAndPercentileInterpolateBetweenRanks) {
  // Sorted: 1 2 3 4 10. Median rank 2 -> 3; p95 rank 3.8 -> 4 + 0.8 * 6 = 8.8.
  const Distribution d = Summarize({10.0, 2.0, 4.0, 1.0, 3.0});
  EXPECT_EQ(d.count, 5);
  EXPECT_DOUBLE_EQ(d.median, 3.0);
  EXPECT_DOUBLE_EQ(d.p95, 8.8);
  EXPECT_DOUBLE_EQ(d.max, 10.0);
  EXPECT_EQ(Summarize({}).count, 0);
}

TEST(EvaluateGoals, EachGoalChecksItsFigure) {
  PerceptionBenchResult r;
  r.position_error_m = Summarize({0.1, 0.12});
  r.velocity_error_mps = Summarize({0.3});
  r.footprint_voxels = 0;
  r.surface_voxels_seen = 10;
  r.static_recall = 0.9;
  r.false_occupied_rate = 0.02;
  r.num_false_dynamic_tracks = 1;
  r.total_cost_s = Summarize({0.004, 0.004, 0.004, 0.007});
  const std::vector<BenchGoal> goals = EvaluateGoals(r);
  ASSERT_EQ(goals.size(), 8u);
  EXPECT_TRUE(goals[0].met);    // 0.11 m <= 0.15 m.
  EXPECT_FALSE(goals[1].met);   // 0.3 m/s > 0.25 m/s.
  EXPECT_TRUE(goals[2].met);    // No footprint.
  EXPECT_TRUE(goals[3].met);    // 90 % >= 90 %.
  EXPECT_DOUBLE_EQ(goals[3].value, 90.0);
  EXPECT_FALSE(goals[4].met);   // 2 % is not < 2 %.
  EXPECT_FALSE(goals[5].met);   // One false dynamic track.
  EXPECT_TRUE(goals[6].met);    // A 4 ms median.
  EXPECT_DOUBLE_EQ(goals[6].value, 4.0);
  EXPECT_FALSE(goals[7].met);   // A p95 above 6 ms.
  // Nothing tracked: the tracking goals cannot be met by zeros.
  EXPECT_FALSE(EvaluateGoals(PerceptionBenchResult{})[0].met);
}

TEST(PerceptionBench, TicksSeenBandsAreOneTwoToThreeFourToNineAndTenOrMore) {
  const std::vector<std::pair<int, int>> ticks_and_band = {{1, 0}, {2, 1}, {3, 1}, {4, 2}, {9, 2}, {10, 3}, {300, 3}};
  for (const auto& [ticks, band] : ticks_and_band) EXPECT_EQ(TicksSeenBand(ticks), band) << ticks;
}

TEST(PerceptionBench, MeasuresEveryFigureOnAShortSample) {
  TempDir dir;
  const std::string bag = WriteWalkBag(dir);
  const replay::GroundTruth truth = replay::LoadGroundTruth(bag);
  ASSERT_EQ(truth.pedestrian_names(), std::vector<std::string>{"walker"});
  // The sample's camera: 640x360 intrinsics, mounted 0.30 m above the base (scenario default).
  ASSERT_TRUE(truth.camera().has_value());
  EXPECT_EQ(truth.camera()->intrinsics.width_px, 640);
  EXPECT_NEAR(truth.camera()->X_BC.translation().z(), 0.30, 1e-6);
  const PerceptionBenchResult r =
      RunPerceptionBench(bag, (dir / "out").string(), {{"paper"}, {}, {}}, truth, {}, {});
  EXPECT_EQ(r.label, "paper");
  EXPECT_GT(r.perception_ticks, 50u);   // 15 Hz for 4 s.
  EXPECT_EQ(r.frame_width_px, 640);
  EXPECT_EQ(r.num_pedestrians, 1);
  EXPECT_GT(r.visible_pedestrian_frames, 0);
  EXPECT_GT(r.matched_pedestrian_frames, 0);
  EXPECT_EQ(r.position_error_m.count, r.matched_pedestrian_frames);
  EXPECT_LE(r.position_error_m.max, 1.0);   // The pairing radius.
  EXPECT_LT(r.position_error_m.median, 0.5);
  EXPECT_GE(r.velocity_error_mps.median, 0.0);
  ASSERT_EQ(r.delays.size(), 1u);
  EXPECT_TRUE(r.delays[0].visible);
  EXPECT_TRUE(r.delays[0].tracked);
  EXPECT_LT(r.delays[0].delay_s, 4.0);
  EXPECT_GE(r.num_dynamic_tracks, 1);
  EXPECT_LE(r.num_false_dynamic_tracks, r.num_dynamic_tracks);
  EXPECT_GT(r.surface_voxels, 0);
  EXPECT_GT(r.surface_voxels_seen, 0);
  EXPECT_LE(r.surface_voxels_seen, r.surface_voxels);
  // Each grouping splits the same seen voxels.
  for (const auto* groups :
       {&r.recall_by_type, &r.recall_by_distance, &r.recall_by_view_angle, &r.recall_by_ticks_seen,
        &r.recall_by_sighting}) {
    int seen = 0, occupied = 0;
    for (const RecallGroup& g : *groups) {
      EXPECT_LE(g.occupied, g.seen) << g.label;
      seen += g.seen;
      occupied += g.occupied;
    }
    EXPECT_EQ(seen, r.surface_voxels_seen);
    EXPECT_EQ(occupied, r.surface_voxels_occupied);
  }
  ASSERT_EQ(r.recall_by_type.size(), 1u);  // The scenario's one box.
  EXPECT_EQ(r.recall_by_type[0].label, "box box");
  EXPECT_EQ(r.recall_by_distance.size(), 4u);  // 0-1 m to 3-4 m.
  // The box stands in view for the whole run: most of its face is seen in 10 ticks or more.
  ASSERT_EQ(r.recall_by_ticks_seen.size(), 4u);
  EXPECT_GT(r.recall_by_ticks_seen[3].seen, r.surface_voxels_seen / 2);
  EXPECT_GT(r.static_recall, 0.0);
  EXPECT_LE(r.static_recall, 1.0);
  EXPECT_GE(r.false_occupied_rate, 0.0);
  EXPECT_LE(r.false_occupied_rate, 1.0);
  EXPECT_LE(r.footprint_voxels, r.occupied_voxels);
  EXPECT_EQ(r.total_cost_s.count, static_cast<int>(r.perception_ticks));
  EXPECT_GT(r.total_cost_s.median, 0.0);
  // The paper profile follows this walker as one track, within the issue's goals (measured:
  // 0.07 m and 0.12 m/s), and leaves no trace of it in the static map.
  EXPECT_EQ(r.num_dynamic_tracks, 1);
  EXPECT_EQ(r.num_false_dynamic_tracks, 0);
  EXPECT_LE(r.position_error_m.median, 0.15);
  EXPECT_LE(r.velocity_error_mps.median, 0.25);
  EXPECT_EQ(r.footprint_voxels, 0);
  EXPECT_EQ(r.false_occupied_voxels, 0);
  // Everything but the wall times is deterministic.
  const PerceptionBenchResult again =
      RunPerceptionBench(bag, (dir / "again").string(), {{"paper"}, {}, {}}, truth, {}, {});
  EXPECT_EQ(again.position_error_m.median, r.position_error_m.median);
  EXPECT_EQ(again.velocity_error_mps.p95, r.velocity_error_mps.p95);
  EXPECT_EQ(again.surface_voxels_occupied, r.surface_voxels_occupied);
  EXPECT_EQ(again.occupied_voxels, r.occupied_voxels);
}

TEST(PerceptionBench, TheMapVoxelFilterWithholdsHitsThatPartialHitsGiveBack) {
  // The map's voxel filter only withholds hits: without it, at least as many surface voxels
  // are occupied on this run; with partial hits (the default) the withheld returns count again.
  TempDir dir;
  const std::string bag = WriteWalkBag(dir);
  const replay::GroundTruth truth = replay::LoadGroundTruth(bag);
  const PerceptionBenchResult withheld = RunPerceptionBench(
      bag, (dir / "a").string(), {{"paper"}, {}, {"map.voxel_filter_partial_hits=false"}}, truth, {}, {});
  const PerceptionBenchResult unfiltered = RunPerceptionBench(
      bag, (dir / "b").string(), {{"paper"}, {}, {"map.use_voxel_filter=false"}}, truth, {}, {});
  const PerceptionBenchResult partial =
      RunPerceptionBench(bag, (dir / "c").string(), {{"paper"}, {}, {}}, truth, {}, {});
  EXPECT_EQ(unfiltered.label, "paper --set map.use_voxel_filter=false");
  EXPECT_GE(unfiltered.surface_voxels_occupied, withheld.surface_voxels_occupied);
  EXPECT_GT(unfiltered.static_recall, withheld.static_recall);
  EXPECT_GT(partial.static_recall, withheld.static_recall);
}

// The footprint counts a person left in the map, not a wall beside their path.
TEST(PerceptionBench, FootprintIsOfPeopleNotOfTheSolidsBesideTheirPath) {
  TempDir dir;
  const std::string bag = WriteBag(dir, kWallScenario, "wall");
  const replay::GroundTruth truth = replay::LoadGroundTruth(bag);
  // With the bag's person boxes both people stay out of the map; the wall is mapped, its face
  // 0.25 m from the walker's centre line, inside the 0.31 m half-width of the swept body.
  const PerceptionBenchResult boxes =
      RunPerceptionBench(bag, (dir / "boxes").string(), {{"paper"}, {}, {}}, truth, {}, {});
  ASSERT_EQ(boxes.recall_by_type.size(), 1u);
  EXPECT_EQ(boxes.recall_by_type[0].label, "wall box");
  EXPECT_GT(boxes.recall_by_type[0].occupied, 20);
  EXPECT_EQ(boxes.footprint_voxels, 0);
  // Without them the standing person enters the static map, and is counted.
  const PerceptionBenchResult none = RunPerceptionBench(
      bag, (dir / "none").string(), {{"paper"}, {}, {"detector.person_source=none"}}, truth, {}, {});
  EXPECT_GT(none.footprint_voxels, 10);
}

// The wall beside the standing person is seen only beside him; the rest of it away from him.
TEST(PerceptionBench, SurfaceSeenOnlyWithinReachOfAPersonIsGroupedApart) {
  TempDir dir;
  const std::string bag = WriteBag(dir, kStanderScenario, "stander");
  const replay::GroundTruth truth = replay::LoadGroundTruth(bag);
  const PerceptionBenchResult r = RunPerceptionBench(bag, (dir / "out").string(), {{"paper"}, {}, {}}, truth, {}, {});
  ASSERT_EQ(r.recall_by_sighting.size(), 2u);
  const RecallGroup& away = r.recall_by_sighting[0];
  const RecallGroup& beside = r.recall_by_sighting[1];
  EXPECT_EQ(away.label, "away from people");
  EXPECT_EQ(beside.label, "only beside people");
  // Within 0.5 m of his 0.61 m wide body: at most 1.6 m of the wall's 4 m, all its height.
  EXPECT_GT(beside.seen, 20);
  EXPECT_GT(away.seen, beside.seen);
  EXPECT_EQ(away.seen + beside.seen, r.surface_voxels_seen);
}

// What the map's window forgets is scored as the map held it when it left: the cylinder, far
// behind a 6 m window at the end, counts as it does in the default 20 m window.
TEST(PerceptionBench, AVoxelTheWindowLeftIsScoredAsTheMapLastHeldIt) {
  TempDir dir;
  const std::string bag = WriteBag(dir, kDriveByScenario, "driveby");
  const replay::GroundTruth truth = replay::LoadGroundTruth(bag);
  const auto recall_of = [](const PerceptionBenchResult& result, const std::string& type) {
    for (const RecallGroup& group : result.recall_by_type) {
      if (group.label == type) return group;
    }
    return RecallGroup{};
  };
  const PerceptionBenchResult wide =
      RunPerceptionBench(bag, (dir / "wide").string(), {{"paper"}, {}, {}}, truth, {}, {});
  const PerceptionBenchResult narrow = RunPerceptionBench(
      bag, (dir / "narrow").string(),
      {{"paper"}, {}, {"map.size_x_m=6", "map.size_y_m=6", "map.recentre_distance_m=1"}}, truth, {}, {});
  for (const PerceptionBenchResult* result : {&wide, &narrow}) {
    const RecallGroup cylinder = recall_of(*result, "cylinder cylinder");
    EXPECT_GT(cylinder.seen, 20);
    EXPECT_GT(cylinder.occupied, cylinder.seen / 2);
    EXPECT_GT(recall_of(*result, "box box").occupied, 20);
  }
  EXPECT_EQ(narrow.surface_voxels, wide.surface_voxels);
  EXPECT_EQ(recall_of(narrow, "cylinder cylinder").seen, recall_of(wide, "cylinder cylinder").seen);
  // The fixed 6 m box around the origin: the camera leaves it, and the box beyond is never mapped.
  const PerceptionBenchResult fixed = RunPerceptionBench(
      bag, (dir / "fixed").string(),
      {{"paper"}, {}, {"map.follow_robot=false", "map.size_x_m=6", "map.size_y_m=6"}}, truth, {}, {});
  EXPECT_EQ(recall_of(fixed, "box box").occupied, 0);
}

// Passing him, the detectors lose the standing walker at the image's edge and his track coasts:
// what the view still holds of him is held out of the map, which otherwise keeps his legs.
TEST(PerceptionBench, AWalkerLostAtTheEdgeOfTheViewLeavesNoFootprintWhileHisTrackCoasts) {
  TempDir dir;
  const std::string bag = WriteBag(dir, kPassByScenario, "passby");
  const replay::GroundTruth truth = replay::LoadGroundTruth(bag);
  const auto run = [&](const std::string& hold) {
    return RunPerceptionBench(bag, (dir / hold).string(),
                              {{"paper"}, {}, {"detector.person_source=none", "map.hold_coasting_movers=" + hold}},
                              truth, {}, {});
  };
  const PerceptionBenchResult held = run("true");
  ASSERT_EQ(held.delays.size(), 1u);
  EXPECT_TRUE(held.delays[0].tracked);
  EXPECT_EQ(held.footprint_voxels, 0);
  EXPECT_EQ(held.num_false_dynamic_tracks, 0);
  EXPECT_GT(run("false").footprint_voxels, 0);
}

// With no person boxes, only DBSCAN boxes the walker 4 m ahead; his track goes on through
// them, where it used to end on every frame the U-depth map missed him.
TEST(PerceptionBench, AWalkerAheadBeyondTheUDepthMapsReachStaysTracked) {
  TempDir dir;
  const std::string bag = WriteBag(dir, kWalkAheadScenario, "ahead");
  const replay::GroundTruth truth = replay::LoadGroundTruth(bag);
  // Without either rule that carries a track over frames the U-depth map misses him (movers
  // continued by DBSCAN boxes, tracks kept unseen), the walker is lost.
  const auto run = [&](const std::string& confirm, const std::string& keep_s) {
    return RunPerceptionBench(bag, (dir / confirm).string(),
                              {{"paper"},
                               {},
                               {"detector.person_source=none", "detector.movers_confirm_single_depth_box=" + confirm,
                                "tracker.keep_unseen_s=" + keep_s}},
                              truth, {}, {});
  };
  const PerceptionBenchResult kept = run("true", "0.15");
  ASSERT_GT(kept.visible_pedestrian_frames, 150);
  EXPECT_GT(kept.matched_pedestrian_frames, 3 * kept.visible_pedestrian_frames / 4);
  EXPECT_EQ(kept.num_dynamic_tracks, 1);
  EXPECT_EQ(kept.num_false_dynamic_tracks, 0);
  EXPECT_LE(kept.velocity_error_mps.median, 0.05);
  const PerceptionBenchResult dropped = run("false", "0");
  EXPECT_LT(dropped.matched_pedestrian_frames, kept.visible_pedestrian_frames / 4);
}

}  // namespace
}  // namespace pccbf::analysis
