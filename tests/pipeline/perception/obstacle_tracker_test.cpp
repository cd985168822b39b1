#include "pipeline/perception/obstacle_tracker.hpp"

#include <gtest/gtest.h>

#include "pipeline/perception/data_association.hpp"

namespace pccbf::pipeline {
namespace {

DetectedBox BoxAt(double x, double y, double width_m = 0.4) {
  DetectedBox d;
  d.box.center_m = {x, y, 0.85};
  d.box.size_m = {width_m, width_m, 1.7};
  d.point_mean_m = d.box.center_m;
  d.point_std_m = {0.05, 0.1, 0.4};
  d.points_W.assign(40, d.box.center_m);
  return d;
}

// A 640 x 360 camera (fx 264, half-angle 50.5 deg) 0.3 m up at the origin, looking along +x.
Eigen::Isometry3d Camera() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // Optical axes: z along x_W, x along -y_W.
  X.translation().z() = 0.3;
  return X;
}

// The association settings of a test: gate (0 = none), one box per track, overlap margin.
TrackerConfig Association(double max_distance_m, bool one_box_per_track, double overlap_margin_m = 0.0) {
  TrackerConfig config;
  config.similarity_threshold = 0.02;
  config.max_match_distance_m = max_distance_m;
  config.one_box_per_track = one_box_per_track;
  config.overlap_margin_m = overlap_margin_m;
  return config;
}

ImageView View() {
  ImageView view;
  view.X_CW = Camera().inverse();
  view.fx_px = view.fy_px = 264.0;
  view.cx_px = 320.0;
  view.cy_px = 180.0;
  view.u_max_px = 639.0;
  view.v_max_px = 359.0;
  return view;
}

TEST(DataAssociation, FeatureAndCosineSimilarity) {
  const DetectedBox a = BoxAt(2.0, 0.0);
  const AssociationFeature f = AssociationFeatureOf(a, {0, 0, 0.3});
  EXPECT_NEAR(f[0], 4.0, 1e-12);   // 2 (x - x_cam)
  EXPECT_NEAR(f[2], 1.1, 1e-12);   // 2 (0.85 - 0.3)
  EXPECT_NEAR(f[5], 1.7, 1e-12);
  EXPECT_NEAR(f[6], 20.0, 1e-12);  // 0.5 x 40 points
  EXPECT_NEAR(CosineSimilarity(f, f), 1.0, 1e-12);
  EXPECT_EQ(CosineSimilarity(f, AssociationFeature::Zero()), 0.0);
}

TEST(DataAssociation, OverlapIsRequired) {
  const std::vector<DetectedBox> tracks = {BoxAt(2.0, 0.0), BoxAt(2.0, 1.5)};
  const std::vector<DetectedBox> now = {BoxAt(2.0, 1.45), BoxAt(2.05, 0.02), BoxAt(4.0, -2.0)};
  const auto match = AssociateBoxes(now, tracks, {0, 0, 0.3}, Association(0.0, false));
  EXPECT_EQ(match, (std::vector<int>{1, 0, -1}));
}

TEST(DataAssociation, TheGateKeepsAFarTrackOfTheSameShapeAway) {
  // The cosine of the features ignores scale: a track 1.4 times as far from the camera and
  // 1.4 times as large (points and spread too) matches a new box perfectly, 0.8 m away. A
  // track 0.1 m away matches a little less well.
  const Eigen::Vector3d camera(0, 0, 0.3);
  const DetectedBox now = BoxAt(2.0, 0.0, 1.2);
  DetectedBox far = now;
  far.box.center_m = camera + 1.4 * (now.box.center_m - camera);
  far.box.size_m *= 1.4;
  far.point_std_m *= 1.4;
  far.points_W.assign(56, far.box.center_m);
  const std::vector<DetectedBox> tracks = {far, BoxAt(2.1, 0.0, 1.2)};
  ASSERT_NEAR(CosineSimilarity(AssociationFeatureOf(now, camera), AssociationFeatureOf(far, camera)), 1.0, 1e-12);
  EXPECT_EQ(AssociateBoxes({now}, tracks, camera, Association(0.0, false)), (std::vector<int>{0}));  // upstream
  EXPECT_EQ(AssociateBoxes({now}, tracks, camera, Association(0.6, false)), (std::vector<int>{1}));
}

// A walker's track, and this frame the walker and a table's edge beside him, 8 points, both
// overlapping the walker's propagated box.
TEST(DataAssociation, OneBoxPerTrackLeavesTheLessSimilarBoxATrackOfItsOwn) {
  const std::vector<DetectedBox> tracks = {BoxAt(2.0, 0.0)};
  DetectedBox edge = BoxAt(2.1, 0.25, 0.2);
  edge.points_W.resize(8);
  const std::vector<DetectedBox> now = {edge, BoxAt(2.05, 0.0)};
  const Eigen::Vector3d camera(0, 0, 0.3);
  EXPECT_EQ(AssociateBoxes(now, tracks, camera, Association(0.6, false)), (std::vector<int>{0, 0}));  // upstream
  EXPECT_EQ(AssociateBoxes(now, tracks, camera, Association(0.6, true)), (std::vector<int>{-1, 0}));
}

// A person at arm's length: the track's propagated box is a 0.19 m patch at the filter's
// position, and this frame's box a 0.14 m patch 0.2 m on, 2.5 cm beside it.
TEST(DataAssociation, TheOverlapMarginKeepsASmallShiftingBoxOnItsTrack) {
  const std::vector<DetectedBox> tracks = {BoxAt(1.95, 0.40, 0.19)};
  const std::vector<DetectedBox> now = {BoxAt(2.14, 0.49, 0.14)};
  const Eigen::Vector3d camera(1.6, 0.2, 0.3);
  EXPECT_EQ(AssociateBoxes(now, tracks, camera, Association(0.6, true)), (std::vector<int>{-1}));  // upstream
  EXPECT_EQ(AssociateBoxes(now, tracks, camera, Association(0.6, true, 0.1)), (std::vector<int>{0}));
  // The margin is no licence to take a neighbour's track: a box 0.2 m beside it starts its own.
  const std::vector<DetectedBox> apart = {BoxAt(2.32, 0.49, 0.14)};
  EXPECT_EQ(AssociateBoxes(apart, tracks, camera, Association(0.6, true, 0.1)), (std::vector<int>{-1}));
}

TEST(ObstacleTracker, ASecondBoxOnATrackStartsAfreshOrTakesACopyUpstream) {
  for (const bool one_box_per_track : {true, false}) {
    TrackerConfig config;
    config.one_box_per_track = one_box_per_track;
    ObstacleTracker tracker(config);
    for (int k = 0; k < 5; ++k) tracker.Update(k * 66'000'000, {BoxAt(2.0 - 0.066 * k, 0.0)}, Camera(), View());
    DetectedBox edge = BoxAt(1.75, 0.25, 0.2);
    edge.points_W.resize(8);
    tracker.Update(5 * 66'000'000, {edge, BoxAt(1.67, 0.0)}, Camera(), View());
    ASSERT_EQ(tracker.tracks().size(), 2u);
    const Track& walker = tracker.tracks()[1];
    const Track& beside = tracker.tracks()[0];
    EXPECT_EQ(walker.history.size(), 6u);
    EXPECT_EQ(beside.history.size(), one_box_per_track ? 1u : 6u) << one_box_per_track;
    EXPECT_NE(beside.id, walker.id);
  }
}

TEST(ObstacleTracker, KeepsIdsAndEstimatesVelocity) {
  const TrackerConfig config;
  ObstacleTracker tracker(config);
  // Two walkers, 1.5 m apart, at +0.6 and -0.3 m/s along x, 15 Hz for 3 s.
  const TimeNs period = 66'666'667;
  for (int f = 0; f < 45; ++f) {
    const double t = f * period * 1e-9;
    tracker.Update(f * period, {BoxAt(2.0 + 0.6 * t, 0.0), BoxAt(3.0 - 0.3 * t, 1.5)}, Camera(), View());
  }
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].id, 0);
  EXPECT_EQ(tracker.tracks()[1].id, 1);
  EXPECT_EQ(tracker.tracks()[0].history.size(), 45u);
  EXPECT_NEAR(tracker.tracks()[0].filter.velocity_mps().x(), 0.6, 0.03);
  EXPECT_NEAR(tracker.tracks()[1].filter.velocity_mps().x(), -0.3, 0.03);
  EXPECT_NEAR(tracker.tracks()[0].history.front().box.center_m.x(), 2.0 + 0.6 * 44 / 15.0, 0.03);
  // A box far from both starts a third track; the tracks nobody continued are kept unseen.
  tracker.Update(45 * period, {BoxAt(6.0, -2.0)}, Camera(), View());
  ASSERT_EQ(tracker.tracks().size(), 3u);
  EXPECT_EQ(tracker.tracks()[0].id, 2);
  EXPECT_FALSE(tracker.tracks()[0].unseen);
  EXPECT_TRUE(tracker.tracks()[1].unseen && tracker.tracks()[2].unseen);
}

TEST(ObstacleTracker, ATrackNoBoxContinuedInViewIsKeptUnseenForAWhile) {
  const TimeNs period = 66'666'667;
  TrackerConfig config;
  config.keep_unseen_s = 0.15;
  const auto walker_at = [&](int f) { return BoxAt(2.0 + 0.6 * f * period * 1e-9, 0.0); };
  ObstacleTracker tracker(config);
  for (int f = 0; f < 10; ++f) tracker.Update(f * period, {walker_at(f)}, Camera(), View());
  // A frame the detectors missed him: the track is kept as it was.
  tracker.Update(10 * period, {}, Camera(), View());
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_TRUE(tracker.tracks()[0].unseen);
  EXPECT_EQ(tracker.tracks()[0].history.size(), 10u);
  EXPECT_EQ(tracker.tracks()[0].history.front().stamp_ns, 9 * period);
  // The next frame's box continues it, the filter stepping over both frames.
  tracker.Update(11 * period, {walker_at(11)}, Camera(), View());
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const Track& walker = tracker.tracks()[0];
  EXPECT_EQ(walker.id, 0);
  EXPECT_FALSE(walker.unseen);
  EXPECT_EQ(walker.history.size(), 11u);
  EXPECT_NEAR(walker.filter.velocity_mps().x(), 0.6, 0.1);
  // Unseen for 2 frames (0.13 s) it is still kept, for 3 (0.2 s) it ends.
  tracker.Update(12 * period, {}, Camera(), View());
  tracker.Update(13 * period, {}, Camera(), View());
  EXPECT_EQ(tracker.tracks().size(), 1u);
  tracker.Update(14 * period, {}, Camera(), View());
  EXPECT_TRUE(tracker.tracks().empty());
  // 0: it ends on the first frame no box continued it (upstream).
  config.keep_unseen_s = 0.0;
  ObstacleTracker at_once(config);
  at_once.Update(0, {walker_at(0)}, Camera(), View());
  at_once.Update(period, {}, Camera(), View());
  EXPECT_TRUE(at_once.tracks().empty());
}

TEST(ObstacleTracker, StickySizeAfterEnoughFrames) {
  TrackerConfig config;
  config.fix_size_history = 3;
  ObstacleTracker tracker(config);
  for (int f = 0; f < 4; ++f) tracker.Update(f * 50'000'000, {BoxAt(2.0, 0.0, 0.4)}, Camera(), View());
  // 0.4 -> 0.5 is a 25 % change (<= 40 %): the old size stays. 0.4 -> 0.7 (75 %) is taken.
  tracker.Update(4 * 50'000'000, {BoxAt(2.0, 0.0, 0.5)}, Camera(), View());
  EXPECT_NEAR(tracker.tracks()[0].history.front().box.size_m.x(), 0.4, 1e-12);
  tracker.Update(5 * 50'000'000, {BoxAt(2.0, 0.0, 0.7)}, Camera(), View());
  EXPECT_NEAR(tracker.tracks()[0].history.front().box.size_m.x(), 0.7, 1e-12);
}

// A dynamic walker crossing at 1 m/s, 1 m ahead, from y = 0 toward +y, last seen at y = 1.07
// (47 deg: its centre in view, its box cut by the edge of the view at 50.5 deg).
ObstacleTracker TrackerWithAWalkerLeavingTheView(const TrackerConfig& config, TimeNs period) {
  ObstacleTracker tracker(config);
  for (int f = 0; f <= 16; ++f) {
    tracker.Update(f * period, {BoxAt(1.0, f * period * 1e-9, 0.4)}, Camera(), View());
    tracker.mutable_tracks().front().history.front().is_dynamic = true;  // As the classifier would.
  }
  return tracker;
}

TEST(ObstacleTracker, ADynamicTrackOutOfViewCoastsAndEnds) {
  const TimeNs period = 66'666'667;
  TrackerConfig config;
  config.coast_out_of_view_s = 0.5;
  ObstacleTracker tracker = TrackerWithAWalkerLeavingTheView(config, period);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const double y_seen = tracker.tracks()[0].history.front().box.center_m.y();
  // No box for 7 frames (0.47 s): it walks on, out of view, as its filter predicts.
  for (int f = 17; f < 24; ++f) {
    tracker.Update(f * period, {}, Camera(), View());
    ASSERT_EQ(tracker.tracks().size(), 1u) << f;
    const TrackEntry& now = tracker.tracks()[0].history.front();
    EXPECT_TRUE(now.coasting);
    EXPECT_EQ(now.stamp_ns, f * period);
    EXPECT_NEAR(now.box.center_m.y(), y_seen + (f - 16) * period * 1e-9, 0.05) << f;
    EXPECT_NEAR(now.detection.points_W.front().y(), now.box.center_m.y(), 0.05);
  }
  EXPECT_EQ(tracker.tracks()[0].id, 0);
  // Past 0.5 s since it was last seen, it ends.
  tracker.Update(24 * period, {}, Camera(), View());
  EXPECT_TRUE(tracker.tracks().empty());

  // A box where the prediction put it continues the track under its id.
  ObstacleTracker found = TrackerWithAWalkerLeavingTheView(config, period);
  found.Update(17 * period, {}, Camera(), View());
  found.Update(18 * period, {BoxAt(1.0, 18 * period * 1e-9, 0.4)}, Camera(), View());
  ASSERT_EQ(found.tracks().size(), 1u);
  EXPECT_EQ(found.tracks()[0].id, 0);
  EXPECT_FALSE(found.tracks()[0].history.front().coasting);
}

TEST(ObstacleTracker, ACoastingTrackWalksOnWithTheVelocityItHadWhenLastWhollyInView) {
  // The walker of TrackerWithAWalkerLeavingTheView, but once the edge of the view cuts his box
  // (y > 0.77 m at x = 1 m) his measured centre slides back in x, as a cut body's points pull it.
  const TimeNs period = 66'666'667;
  TrackerConfig config;
  config.coast_out_of_view_s = 0.5;
  ObstacleTracker tracker(config);
  Eigen::Vector2d last_whole_velocity = Eigen::Vector2d::Zero();
  for (int f = 0; f <= 16; ++f) {
    const double y = f * period * 1e-9;
    const double pull_m = y > 0.77 ? 0.1 * (f - 11) : 0.0;
    tracker.Update(f * period, {BoxAt(1.0 - pull_m, y, 0.4)}, Camera(), View());
    ASSERT_EQ(tracker.tracks().size(), 1u) << f;
    TrackEntry& now = tracker.mutable_tracks().front().history.front();
    now.is_dynamic = true;
    if (now.box_in_view) last_whole_velocity = now.velocity_mps;
  }
  ASSERT_LT(tracker.tracks()[0].filter.velocity_mps().x(), -0.3);  // What the pull made of it.
  ASSERT_GT(last_whole_velocity.y(), 0.8);
  tracker.Update(17 * period, {}, Camera(), View());
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const TrackEntry& coasting = tracker.tracks()[0].history.front();
  EXPECT_TRUE(coasting.coasting);
  EXPECT_NEAR((coasting.velocity_mps - last_whole_velocity).norm(), 0.0, 1e-9);
}

TEST(ObstacleTracker, ATrackUnseenInsideTheViewOrNotDynamicOrUpstreamEndsAtOnce) {
  const TimeNs period = 66'666'667;
  TrackerConfig config;
  config.keep_unseen_s = 0.0;  // Coasting alone.
  // Wholly in view at y = 0: not seen there means not there.
  ObstacleTracker in_view(config);
  in_view.Update(0, {BoxAt(2.0, 0.0)}, Camera(), View());
  in_view.mutable_tracks().front().history.front().is_dynamic = true;
  in_view.Update(period, {}, Camera(), View());
  EXPECT_TRUE(in_view.tracks().empty());
  // Static tracks never coast.
  ObstacleTracker still(config);
  still.Update(0, {BoxAt(1.0, 1.5)}, Camera(), View());
  still.Update(period, {}, Camera(), View());
  EXPECT_TRUE(still.tracks().empty());
  // Upstream: every track no box continued ends.
  config.coast_out_of_view_s = 0.0;
  EXPECT_TRUE(TrackerWithAWalkerLeavingTheView(config, period).tracks().size() == 1u);
  ObstacleTracker upstream = TrackerWithAWalkerLeavingTheView(config, period);
  upstream.Update(17 * period, {}, Camera(), View());
  EXPECT_TRUE(upstream.tracks().empty());
}

// Three dynamic tracks 3 m ahead: a walker at 0.8 m/s, a still one a person box once named,
// and a still one nothing named. Only the non-dynamic fourth and the tracks below the unnamed
// speed are left out; the walker's box is moved on to the asked stamp.
TEST(ObstacleTracker, MoverBoxesAreTheDynamicTracksInViewNamedOrMoving) {
  const TimeNs period = 66'666'667;
  ObstacleTracker tracker{TrackerConfig{}};
  for (int f = 0; f < 20; ++f) {
    const double t = f * period * 1e-9;
    DetectedBox named = BoxAt(3.0, 0.8);
    named.is_human = f == 3;
    tracker.Update(f * period, {BoxAt(3.0 + 0.8 * t, -0.8), named, BoxAt(3.5, 0.0), BoxAt(4.0, 1.6)}, Camera(),
                   View());
    for (std::size_t k = 0; k < 3; ++k) tracker.mutable_tracks()[k].history.front().is_dynamic = true;
  }
  ASSERT_EQ(tracker.tracks().size(), 4u);
  const TimeNs next = 20 * period;
  const std::vector<Box3> movers = tracker.MoverBoxesInView(next, View(), 0.3, 0.3);
  ASSERT_EQ(movers.size(), 2u);
  EXPECT_NEAR(movers[0].center_m.x(), 3.0 + 0.8 * next * 1e-9, 0.05);
  EXPECT_NEAR(movers[1].center_m.y(), 0.8, 1e-9);
  EXPECT_EQ(tracker.MoverBoxesInView(next, View(), 0.3, 0.0).size(), 3u);
  // Out of view (behind the camera) a mover is not asked for.
  ImageView behind = View();
  behind.X_CW = (Eigen::Isometry3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())) * Camera()).inverse();
  EXPECT_TRUE(tracker.MoverBoxesInView(next, behind, 0.3, 0.0).empty());
}

TEST(ObstacleTracker, UpstreamClearsOnMissedTick) {
  TrackerConfig config;
  ObstacleTracker keep(config);
  keep.Update(0, {BoxAt(2.0, 0.0)}, Camera(), View());
  keep.MissedTick();
  EXPECT_EQ(keep.tracks().size(), 1u);
  config.clear_on_missed_tick = true;
  ObstacleTracker upstream(config);
  upstream.Update(0, {BoxAt(2.0, 0.0)}, Camera(), View());
  upstream.MissedTick();
  EXPECT_TRUE(upstream.tracks().empty());
}

}  // namespace
}  // namespace pccbf::pipeline
