#include "pipeline/perception/dynamic_classifier.hpp"

#include <random>

#include <gtest/gtest.h>

#include "pipeline/perception/depth_projection.hpp"
#include "tests/pipeline/perception/synthetic_depth.hpp"

namespace pccbf::pipeline {
namespace {

// A vertical slab of points (a person's front) centred at (x, y), 0.4 m wide, 0.2..1.6 m high,
// with seeded jitter of `noise_m`.
std::vector<Eigen::Vector3d> Slab(double x, double y, double noise_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_m);
  std::vector<Eigen::Vector3d> pts;
  for (double dy = -0.2; dy <= 0.2001; dy += 0.1)
    for (double z = 0.2; z <= 1.6001; z += 0.1) pts.push_back({x + n(rng), y + dy + n(rng), z});
  return pts;
}

const Eigen::Isometry3d kCamera = testing::TestCamera().X_BC;  // at the origin, looking +x

TEST(DynamicClassifier, InViewFollowsTheFieldOfView) {
  const ClassifierConfig config;
  EXPECT_TRUE(InCameraView({2.0, 0.0, 0.5}, kCamera, config));
  EXPECT_FALSE(InCameraView({-2.0, 0.0, 0.5}, kCamera, config));    // behind
  EXPECT_FALSE(InCameraView({1.0, 1.6, 0.5}, kCamera, config));     // 58 deg left > 55 deg
  EXPECT_FALSE(InCameraView({6.0, 0.0, 0.5}, kCamera, config));     // beyond 5 m
}

TEST(DynamicClassifier, MovingSlabVotesStaticSlabDoesNot) {
  const ClassifierConfig config;
  // 0.33 s apart; the approaching slab went 0.33 m along -x (1 m/s): every point's nearest
  // old point is 0.33 m away, so all 75 vote.
  const auto old_pts = Slab(2.5, 0.0, 0.01, 1);
  const VotingResult moving = VotePointVelocities(Slab(2.17, 0.0, 0.01, 2), old_pts, kCamera,
                                                  0.33, {-0.33, 0.0}, 1.0, config);
  EXPECT_EQ(moving.num_points, 75);
  EXPECT_EQ(moving.num_skipped, 0);
  EXPECT_EQ(moving.num_votes, 75);
  EXPECT_TRUE(moving.is_candidate);
  // Points whose match moved against the box's motion are skipped.
  const VotingResult against = VotePointVelocities(Slab(2.17, 0.0, 0.01, 2), old_pts, kCamera,
                                                   0.33, {0.33, 0.0}, 1.0, config);
  EXPECT_EQ(against.num_skipped, 75);
  EXPECT_FALSE(against.is_candidate);
  const VotingResult still = VotePointVelocities(Slab(2.5, 0.0, 0.01, 3), old_pts, kCamera, 0.33,
                                                 {0.0, 0.003}, 0.02, config);
  EXPECT_FALSE(still.is_candidate);
  EXPECT_LT(still.num_votes, 10);
}

// A slab 4.6 m from the camera seen through stereo depth noise: sigma_z = 0.0056 z^2 = 0.12 m
// along the line of sight, fresh each frame.
std::vector<Eigen::Vector3d> StereoSlab(double x, unsigned seed) {
  std::vector<Eigen::Vector3d> pts = Slab(x, 0.0, 0.0, seed);
  std::mt19937 rng(seed);
  std::normal_distribution<double> depth_noise(0.0, 0.0056 * x * x);
  for (Eigen::Vector3d& p : pts) p.x() += depth_noise(rng);
  return pts;
}

TEST(DynamicClassifier, StereoDepthNoiseIsNoMotion) {
  ClassifierConfig paper_voting;
  paper_voting.voting_depth_noise_per_m = 0.0;
  const ClassifierConfig config;
  const auto old_pts = StereoSlab(4.6, 1);
  // The noisy centre moved 0.05 m towards the camera; the filter read 0.38 m/s.
  const VotingResult plain = VotePointVelocities(StereoSlab(4.6, 2), old_pts, kCamera, 0.33,
                                                 {-0.05, 0.0}, 0.38, paper_voting);
  const int remaining = plain.num_points - plain.num_skipped;
  EXPECT_GT(plain.num_votes, remaining / 2);  // of the points moving the box's way, most vote
  const VotingResult allowed = VotePointVelocities(StereoSlab(4.6, 2), old_pts, kCamera, 0.33,
                                                   {-0.05, 0.0}, 0.38, config);
  EXPECT_EQ(allowed.num_skipped, plain.num_skipped);
  EXPECT_LT(allowed.num_votes, remaining / 5);
  EXPECT_FALSE(allowed.is_candidate);
  // A walker there at 1 m/s moves 0.33 m, beyond the noise: every point still votes.
  const VotingResult walker = VotePointVelocities(Slab(4.27, 0.0, 0.01, 2), Slab(4.6, 0.0, 0.01, 1), kCamera,
                                                  0.33, {-0.33, 0.0}, 1.0, config);
  EXPECT_EQ(walker.num_votes, 75);
  EXPECT_TRUE(walker.is_candidate);
}

// The depth the test camera saw of `boxes` (every 2nd pixel), as voting's old frame.
SampledDepthImage SeenDepth(const std::vector<Box3>& boxes) {
  const CameraModel camera = testing::TestCamera();
  DepthSampling sampling;
  sampling.keep_surface_depth = true;
  const DepthFrame frame = testing::RenderDepth(camera, kCamera, boxes);
  return SampledDepthImage(ProjectDepth(frame, camera.intrinsics, kCamera, sampling), sampling);
}

TEST(DynamicClassifier, WallAWalkerUncoversIsNoMotion) {
  const ClassifierConfig config;
  const Box3 wall = BoxFromCorners({3.0, -2.0, 0.0}, {3.1, 2.0, 2.2});
  // Five frames back a walker 2 m ahead hid the wall's strip at y in [-0.5, -0.1], and the
  // cluster held the strip beside it; now he hides that one and the cluster is the first.
  const auto old_strip = Slab(3.0, 0.3, 0.0, 1);
  const auto new_strip = Slab(3.0, -0.3, 0.0, 1);
  const SampledDepthImage old_depth = SeenDepth({wall, BoxFromCorners({1.85, -0.6, 0.0}, {2.15, 0.0, 1.8})});
  const VotingResult blind = VotePointVelocities(new_strip, old_strip, kCamera, 0.33, {0.0, -0.6}, 0.9, config);
  EXPECT_EQ(blind.num_votes, 75);  // its points read 0.6 to 1.8 m/s
  EXPECT_TRUE(blind.is_candidate);
  const VotingResult seeing =
      VotePointVelocities(new_strip, old_strip, kCamera, 0.33, {0.0, -0.6}, 0.9, config, &old_depth);
  EXPECT_EQ(seeing.num_hidden, 75);
  EXPECT_EQ(seeing.num_votes, 0);
  EXPECT_FALSE(seeing.is_candidate);
  ClassifierConfig paper = config;
  paper.voting_skips_hidden_points = false;
  EXPECT_TRUE(VotePointVelocities(new_strip, old_strip, kCamera, 0.33, {0.0, -0.6}, 0.9, paper, &old_depth)
                  .is_candidate);
  // A walker walking away stands where his old self stood in front of him: he still votes.
  const Box3 old_walker = BoxFromCorners({2.5, -0.2, 0.0}, {2.8, 0.2, 1.7});
  const SampledDepthImage walker_depth = SeenDepth({BoxFromCorners({6.0, -3.0, 0.0}, {6.1, 3.0, 2.2}), old_walker});
  const VotingResult away = VotePointVelocities(Slab(2.83, 0.0, 0.0, 2), Slab(2.5, 0.0, 0.0, 1), kCamera, 0.33,
                                                {0.33, 0.0}, 1.0, config, &walker_depth);
  EXPECT_EQ(away.num_hidden, 0);
  EXPECT_EQ(away.num_votes, 75);
  EXPECT_TRUE(away.is_candidate);
}

TEST(DynamicClassifier, SlowFilterSpeedVetoesTheVote) {
  const ClassifierConfig config;
  const VotingResult r = VotePointVelocities(Slab(2.17, 0.0, 0.0, 2), Slab(2.5, 0.0, 0.0, 1),
                                             kCamera, 0.33, {-0.33, 0.0}, 0.05, config);
  EXPECT_EQ(r.num_votes, 75);
  EXPECT_FALSE(r.is_candidate);  // Kalman speed 0.05 m/s < V_dyn 0.1 m/s
}

TEST(DynamicClassifier, SizeFilterKeepsPersonSizedBoxes) {
  const ClassifierConfig config;
  Box3 person;
  person.size_m = {0.5, 0.5, 1.7};
  EXPECT_TRUE(PassesSizeFilter(person, config));
  Box3 wall;
  wall.size_m = {0.2, 3.0, 2.0};
  EXPECT_FALSE(PassesSizeFilter(wall, config));  // |3.0 - 0.4| >= 0.7
}

// Entry `f` of a track seen at 15 Hz from the origin, with `points` as its cluster.
TrackEntry EntryOf(const std::vector<Eigen::Vector3d>& points, int f, bool human) {
  TrackEntry e;
  e.stamp_ns = static_cast<TimeNs>(f) * 66'666'667;
  e.detection.points_W = points;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  e.detection.box.center_m = mean;
  e.detection.box.size_m = {0.2, 0.5, 1.5};
  e.detection.is_human = human;
  e.box = e.detection.box;
  e.X_WC = kCamera;
  return e;
}

// Builds a track from clusters seen at 15 Hz from the origin.
Track TrackOf(const std::vector<std::vector<Eigen::Vector3d>>& clusters_oldest_first,
              const Eigen::Vector2d& velocity, bool human) {
  const TrackerConfig tracker;
  Track track{0, {}, TrackKalmanFilter(tracker, {2.5, 0.0})};
  for (std::size_t f = 0; f < clusters_oldest_first.size(); ++f) {
    track.history.push_front(EntryOf(clusters_oldest_first[f], static_cast<int>(f), human));
  }
  // The filter velocity as the tracker would have it.
  const Eigen::Vector2d end = track.history.front().box.center_m.head<2>();
  track.filter = TrackKalmanFilter(tracker, end - 30 * 0.0667 * velocity);
  for (int k = 1; k <= 30; ++k) {
    Vector6d z = Vector6d::Zero();
    z.head<2>() = end - (30 - k) * 0.0667 * velocity;
    z.segment<2>(2) = velocity;
    track.filter.Step(0.0667, z);
  }
  return track;
}

TEST(DynamicClassifier, StaticTrackNeverBecomesDynamicMovingOneDoes) {
  const ClassifierConfig config;
  const TrackerConfig tracker;
  std::vector<std::vector<Eigen::Vector3d>> still, walking;
  for (int f = 0; f < 12; ++f) {
    still.push_back(Slab(2.5, 0.0, 0.01, 10 + f));
    walking.push_back(Slab(3.5 - f / 15.0, 0.0, 0.01, 30 + f));  // 1 m/s towards the camera
  }
  std::vector<Track> tracks = {TrackOf(still, {0.0, 0.0}, false),
                               TrackOf(walking, {-1.0, 0.0}, false)};
  tracks[1].id = 1;
  const auto obstacles = ClassifyTracks(&tracks, walking.back(), config, tracker);
  EXPECT_FALSE(tracks[0].history.front().is_dynamic);
  EXPECT_TRUE(tracks[1].history.front().is_dynamic);
  ASSERT_EQ(obstacles.size(), 1u);
  EXPECT_EQ(obstacles[0].track_id, 1);
  EXPECT_EQ(obstacles[0].points_W.size(), 75u);
  EXPECT_NEAR(obstacles[0].velocity_mps.x(), -1.0, 0.05);

  // A track kept unseen this frame (tracker.keep_unseen_s) is neither classified nor
  // output: its newest entry is the last frame's.
  tracks[1].unseen = true;
  tracks[1].history.front().is_dynamic = false;
  EXPECT_TRUE(ClassifyTracks(&tracks, walking.back(), config, tracker).empty());
  EXPECT_FALSE(tracks[1].history.front().is_dynamic);

  // Upstream: voting never makes a track dynamic; only YOLO-confirmed people are.
  ClassifierConfig upstream = config;
  upstream.dynamic_from_voting = false;
  std::vector<Track> again = {TrackOf(walking, {-1.0, 0.0}, false),
                              TrackOf(still, {0.0, 0.0}, true)};
  const auto yolo_only = ClassifyTracks(&again, still.back(), upstream, tracker);
  EXPECT_FALSE(again[0].history.front().is_dynamic);
  EXPECT_TRUE(again[1].history.front().is_dynamic);
  EXPECT_EQ(yolo_only.size(), 1u);
}

// A map frame of rays from the camera through each point: to 1.6 times as far, free (the
// point's voxel is crossed and cleared), or ending on it as a hit. The view holds everything.
DepthPoints RaysAt(const std::vector<Eigen::Vector3d>& points, bool hit) {
  DepthPoints rays;
  rays.camera_W = kCamera.translation();
  rays.view.X_CW = kCamera.inverse();
  rays.view.fx_px = rays.view.fy_px = 200.0;
  rays.view.u_min_px = rays.view.v_min_px = -1e9;
  rays.view.u_max_px = rays.view.v_max_px = 1e9;
  for (const Eigen::Vector3d& p : points) {
    rays.points_W.push_back(hit ? p : rays.camera_W + 1.6 * (p - rays.camera_W));
    rays.is_hit.push_back(hit ? 1 : 0);
  }
  return rays;
}

OccupancyMapConfig UnfilteredMap() {
  OccupancyMapConfig config;
  config.size_x_m = config.size_y_m = 12.0;
  config.size_z_m = 2.0;
  config.use_voxel_filter = false;
  return config;
}

TEST(DynamicClassifier, AClusterInSpaceRaysJustClearedIsAMoverAfterThreeFrames) {
  ClassifierConfig config;
  config.dynamic_from_voting = false;  // Free-space evidence alone.
  const TrackerConfig tracker;
  std::vector<std::vector<Eigen::Vector3d>> walking, still;
  for (int f = 0; f < 12; ++f) {
    walking.push_back(Slab(3.5 - f / 15.0, 0.0, 0.01, 30 + f));
    still.push_back(Slab(2.5, 1.0, 0.01, 10 + f));
  }
  // Rays crossed where the walker goes; the still slab's voxels only ever end rays.
  OccupancyMap map(UnfilteredMap());
  for (const auto& cluster : walking) map.Integrate(RaysAt(cluster, false));
  for (int f = 0; f < 4; ++f) map.Integrate(RaysAt(still.back(), true));
  std::vector<Track> tracks = {TrackOf({walking.begin(), walking.begin() + 9}, {-1.0, 0.0}, false),
                               TrackOf({still.begin(), still.begin() + 9}, {0.0, 0.0}, false)};
  tracks[1].id = 1;
  for (int f = 9; f < 12; ++f) {
    if (f > 9) {
      tracks[0].history.push_front(EntryOf(walking[f], f, false));
      tracks[1].history.push_front(EntryOf(still[f], f, false));
    }
    const auto obstacles = ClassifyTracks(&tracks, walking[f], config, tracker, &map);
    EXPECT_TRUE(tracks[0].history.front().free_space_evidence) << f;
    EXPECT_FALSE(tracks[1].history.front().free_space_evidence) << f;
    EXPECT_EQ(tracks[0].history.front().is_dynamic, f == 11) << f;  // classifier.free_space_frames = 3
    EXPECT_FALSE(tracks[1].history.front().is_dynamic) << f;
    EXPECT_EQ(obstacles.size(), f == 11 ? 1u : 0u) << f;
  }
  // Without the map there is no evidence, and neither track moves.
  std::vector<Track> blind = {TrackOf(walking, {-1.0, 0.0}, false)};
  EXPECT_TRUE(ClassifyTracks(&blind, walking.back(), config, tracker).empty());
  // Long after the rays crossed, the space is no longer evidence.
  config.free_space_max_age_frames = 2;
  for (int f = 0; f < 3; ++f) map.Integrate(RaysAt(still.back(), true));
  std::vector<Track> stale = {TrackOf(walking, {-1.0, 0.0}, false)};
  ClassifyTracks(&stale, walking.back(), config, tracker, &map);
  EXPECT_FALSE(stale[0].history.front().free_space_evidence);
}

TEST(DynamicClassifier, AVotingCandidateOnMappedStructureIsStatic) {
  const ClassifierConfig config;
  const TrackerConfig tracker;
  std::vector<std::vector<Eigen::Vector3d>> walking;
  for (int f = 0; f < 12; ++f) walking.push_back(Slab(3.5 - f / 15.0, 0.0, 0.01, 30 + f));
  // Voting alone finds the cluster moving (as a table seen from a new side can); the map holds
  // the voxels of its newest points occupied.
  OccupancyMap map(UnfilteredMap());
  for (int f = 0; f < 4; ++f) map.Integrate(RaysAt(walking.back(), true));
  ASSERT_GT(map.EvidenceOf(walking.back(), 0).OccupiedShare(), 0.5);
  for (const double max_ratio : {0.5, 1.0}) {
    ClassifierConfig veto = config;
    veto.voting_static_map_max_ratio = max_ratio;
    std::vector<Track> tracks = {TrackOf(walking, {-1.0, 0.0}, false)};
    ClassifyTracks(&tracks, walking.back(), veto, tracker, &map);
    EXPECT_EQ(tracks[0].history.front().is_dynamic, max_ratio >= 1.0) << max_ratio;
  }
  // Stereo puts a face's points up to a voxel or two in front of it, in space rays crossed:
  // on the mapped surface within voting_static_map_slack_m, they are still structure.
  std::vector<Eigen::Vector3d> in_front = walking.back();
  for (Eigen::Vector3d& p : in_front) p.x() -= 0.15;
  std::vector<std::vector<Eigen::Vector3d>> shifted = walking;
  shifted.back() = in_front;
  for (const double slack_m : {0.0, 0.2}) {
    ClassifierConfig veto = config;
    veto.voting_static_map_slack_m = slack_m;
    std::vector<Track> tracks = {TrackOf(shifted, {-1.0, 0.0}, false)};
    ClassifyTracks(&tracks, in_front, veto, tracker, &map);
    EXPECT_EQ(tracks[0].history.front().is_dynamic, slack_m == 0.0) << slack_m;
  }
  // Beside mapped structure, not on it, the same votes make it dynamic.
  OccupancyMap beside(UnfilteredMap());
  for (int f = 0; f < 4; ++f) beside.Integrate(RaysAt(Slab(3.5, 1.5, 0.0, 1), true));
  std::vector<Track> tracks = {TrackOf(walking, {-1.0, 0.0}, false)};
  ClassifyTracks(&tracks, walking.back(), config, tracker, &beside);
  EXPECT_TRUE(tracks[0].history.front().is_dynamic);
}

}  // namespace
}  // namespace pccbf::pipeline
