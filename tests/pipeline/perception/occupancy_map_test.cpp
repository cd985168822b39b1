#include "pipeline/perception/occupancy_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "common/error.hpp"
#include "pipeline/perception/depth_projection.hpp"
#include "pipeline/perception/voxel_raycast.hpp"
#include "tests/pipeline/perception/synthetic_depth.hpp"

namespace pccbf::pipeline {
namespace {

using testing::RenderDepth;
using testing::TestCamera;

// A small map so tests stay light: 12 x 8 x 2 m, 0.1 m voxels, starting 0.1 m above the floor.
OccupancyMapConfig SmallMap() {
  OccupancyMapConfig config;
  config.size_x_m = 12.0;
  config.size_y_m = 8.0;
  config.size_z_m = 2.0;
  return config;
}

DepthSampling Sampling(const OccupancyMapConfig& map) {
  return MapDepthSampling(DepthProjectionConfig{}, CameraConfig{}, map);
}

// Integrates `frames` renders of `boxes` seen from the origin.
OccupancyMap MapOf(const std::vector<Box3>& boxes, int frames, const OccupancyMapConfig& config, double noise_m = 0.0) {
  const CameraModel camera = TestCamera();
  const Eigen::Isometry3d X_WC = camera.X_BC;  // Robot at the origin.
  OccupancyMap map(config);
  for (int f = 0; f < frames; ++f) {
    const DepthFrame depth = RenderDepth(camera, X_WC, boxes, f, noise_m, 10 + f);
    map.Integrate(ProjectDepth(depth, camera.intrinsics, X_WC, Sampling(config)));
  }
  return map;
}

TEST(LogOdds, MatchesUpstreamLogits) {
  // upstream-algorithms.md §2.1: +0.847, -1.099, -1.992, +3.476, +1.386.
  EXPECT_NEAR(LogOdds(0.70), 0.847, 1e-3);
  EXPECT_NEAR(LogOdds(0.25), -1.099, 1e-3);
  EXPECT_NEAR(LogOdds(0.12), -1.992, 1e-3);
  EXPECT_NEAR(LogOdds(0.97), 3.476, 1e-3);
  EXPECT_NEAR(LogOdds(0.80), 1.386, 1e-3);
}

TEST(VoxelRaycast, WalksFaceNeighboursFromStartToEnd) {
  const Eigen::Vector3d origin(0, 0, 0);
  const auto voxels = VoxelsOnSegment({0.05, 0.05, 0.05}, {0.35, 0.17, 0.05}, origin, 0.1);
  ASSERT_FALSE(voxels.empty());
  EXPECT_EQ(voxels.front(), Eigen::Vector3i(0, 0, 0));
  EXPECT_EQ(voxels.back(), Eigen::Vector3i(3, 1, 0));
  // 3 steps in x and 1 in y: 5 voxels, each a face neighbour of the previous one.
  ASSERT_EQ(voxels.size(), 5u);
  for (std::size_t k = 1; k < voxels.size(); ++k) {
    EXPECT_EQ((voxels[k] - voxels[k - 1]).cwiseAbs().sum(), 1);
  }
  const auto backwards = VoxelsOnSegment({-0.05, 0.0, 0.0}, {-0.25, 0.0, 0.0}, origin, 0.1);
  EXPECT_EQ(backwards.size(), 3u);
  EXPECT_EQ(backwards.back(), Eigen::Vector3i(-3, 0, 0));
}

TEST(OccupancyMap, DepthImageOfBoxGivesItsFrontFaceVoxels) {
  // A box 0.4 m deep whose front face is at x = 2.03 m, 0.8 m wide (|y| <= 0.4), 0.2..0.9 m high.
  const Box3 box = BoxFromCorners({2.03, -0.4, 0.2}, {2.43, 0.4, 0.9});
  const OccupancyMap map = MapOf({box}, 4, SmallMap());
  const auto occupied = map.OccupiedCentres();
  ASSERT_FALSE(occupied.empty());
  for (const Eigen::Vector3d& c : occupied) {
    // Only the front layer of voxels, x in [2.0, 2.1), is seen and occupied.
    EXPECT_NEAR(c.x(), 2.05, 1e-9);
    EXPECT_LT(std::abs(c.y()), 0.45);
    EXPECT_GT(c.z(), 0.2);
    EXPECT_LT(c.z(), 0.9);
  }
  // Every voxel well inside the face (not on its rim) is occupied: y in -0.25..0.25, z 0.35..0.75.
  int inner = 0;
  for (double y = -0.25; y <= 0.2501; y += 0.1)
    for (double z = 0.35; z <= 0.7501; z += 0.1) {
      EXPECT_EQ(map.StateAt({2.05, y, z}), VoxelState::kOccupied) << y << " " << z;
      ++inner;
    }
  EXPECT_EQ(inner, 30);
  // Space between the camera and the face is free; behind it stays unknown.
  EXPECT_EQ(map.StateAt({1.05, 0.05, 0.55}), VoxelState::kFree);
  EXPECT_EQ(map.StateAt({2.55, 0.05, 0.55}), VoxelState::kUnknown);
  // Outside the map counts as occupied.
  EXPECT_EQ(map.StateAt({0.0, 0.0, -1.0}), VoxelState::kOccupied);
}

TEST(OccupancyMap, ThreeHitFramesAreNotEnoughFourAre) {
  // From unknown, l = -2.002 + n 0.847 reaches l_occ = 1.386 at n = 4 (upstream §2.2).
  const Box3 box = BoxFromCorners({2.03, -0.4, 0.2}, {2.43, 0.4, 0.9});
  EXPECT_EQ(MapOf({box}, 3, SmallMap()).StateAt({2.05, 0.05, 0.55}), VoxelState::kFree);
  EXPECT_EQ(MapOf({box}, 4, SmallMap()).StateAt({2.05, 0.05, 0.55}), VoxelState::kOccupied);
}

TEST(OccupancyMap, NoisyFloorNeverOccupiedButLowObstacleIs) {
  // A 0.25 m high step 1.5 m ahead and a floor seen with 2 cm depth noise, 8 frames.
  const Box3 step = BoxFromCorners({1.53, -0.3, 0.0}, {1.83, 0.3, 0.25});
  const OccupancyMap map = MapOf({step}, 8, SmallMap(), 0.02);
  int step_voxels = 0;
  for (const Eigen::Vector3d& c : map.OccupiedCentres()) {
    // Occupied voxels are the step's: its front (x 1.5..1.6) and, seen at a grazing angle, its
    // top (the 0.2..0.3 m layer), nothing of the floor.
    EXPECT_GT(c.x(), 1.5) << c.transpose();
    EXPECT_LT(c.x(), 1.85) << c.transpose();
    EXPECT_LT(std::abs(c.y()), 0.35) << c.transpose();
    ++step_voxels;
  }
  EXPECT_GE(step_voxels, 5);
  // The floor in front of the step was seen and is free at the map's lowest layer.
  EXPECT_EQ(map.StateAt({1.0, 0.05, 0.15}), VoxelState::kFree);
}

TEST(OccupancyMap, DynamicBoxBecomesFreeAndStaysOut) {
  const Box3 person = BoxFromCorners({2.03, -0.25, 0.0}, {2.43, 0.25, 1.7});
  OccupancyMapConfig config = SmallMap();
  const CameraModel camera = TestCamera();
  OccupancyMap map(config);
  const DepthPoints scan =
      ProjectDepth(RenderDepth(camera, camera.X_BC, {person}), camera.intrinsics, camera.X_BC, Sampling(config));
  for (int f = 0; f < 4; ++f) map.Integrate(scan);
  ASSERT_EQ(map.StateAt({2.05, 0.05, 0.85}), VoxelState::kOccupied);
  map.AddDynamicBoxes({MovingBox{person}});
  EXPECT_TRUE(map.OccupiedCentres().empty());
  // The person's returns are dropped while the region is in force.
  for (int f = 0; f < 4; ++f) {
    const IntegrateSummary summary = map.Integrate(scan);
    EXPECT_GT(summary.num_dropped_free_region, 0);
  }
  EXPECT_TRUE(map.OccupiedCentres().empty());
  const Box3 region = FreeRegionOfBox({person}, config);
  EXPECT_NEAR(region.min_m().x(), 2.03 - 0.1, 1e-12);
  EXPECT_NEAR(region.max_m().y(), 0.25 + 0.1, 1e-12);
  EXPECT_NEAR(region.max_m().z(), 1.7 + 0.3, 1e-12);
  // Walking at 1 m/s along +x, the region reaches back to where the box was 0.5 s ago.
  const Box3 swept = FreeRegionOfBox({person, Eigen::Vector2d(1.0, 0.0)}, config);
  EXPECT_NEAR(swept.min_m().x(), 2.03 - 0.5 - 0.1, 1e-12);
  EXPECT_NEAR(swept.max_m().x(), 2.43 + 0.1, 1e-12);
  EXPECT_NEAR(swept.max_m().y(), 0.25 + 0.1, 1e-12);
  // Walking towards -x and +y, it reaches back towards +x and -y; the height is the box's.
  const Box3 diagonal = FreeRegionOfBox({person, Eigen::Vector2d(-0.6, 0.8)}, config);
  EXPECT_NEAR(diagonal.min_m().x(), 2.03 - 0.1, 1e-12);
  EXPECT_NEAR(diagonal.max_m().x(), 2.43 + 0.3 + 0.1, 1e-12);
  EXPECT_NEAR(diagonal.min_m().y(), -0.25 - 0.4 - 0.1, 1e-12);
  EXPECT_NEAR(diagonal.max_m().y(), 0.25 + 0.1, 1e-12);
  EXPECT_NEAR(diagonal.min_m().z(), 0.0, 1e-12);
  EXPECT_NEAR(diagonal.max_m().z(), 1.7 + 0.3, 1e-12);
}

// Every occupied voxel's centre, by asking each voxel of the map.
std::vector<Eigen::Vector3d> OccupiedByScan(const OccupancyMap& map) {
  std::vector<Eigen::Vector3d> centres;
  const Eigen::Vector3i lo = map.window_min_voxel(), hi = lo + map.num_voxels();
  for (int z = lo.z(); z < hi.z(); ++z)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int x = lo.x(); x < hi.x(); ++x) {
        if (map.StateOf({x, y, z}) == VoxelState::kOccupied) centres.push_back(map.CentreOf({x, y, z}));
      }
  return centres;
}

TEST(OccupancyMap, OccupiedCentresAreEveryOccupiedVoxelAsTheMapChanges) {
  // A box that moves away, frame by frame, a wall along x beside the path and a person beside
  // it removed as dynamic (which frees a stretch of the wall's rows): voxels become occupied,
  // are cleared by misses and are set free; the list must follow each change.
  const OccupancyMapConfig config = SmallMap();
  const CameraModel camera = TestCamera();
  OccupancyMap map(config);
  std::size_t most = 0;
  for (int f = 0; f < 24; ++f) {
    const double x = 2.0 + 0.05 * f;
    const std::vector<Box3> boxes = {BoxFromCorners({x, -0.6, 0.0}, {x + 0.3, -0.2, 1.0}),
                                     BoxFromCorners({3.0, 0.3, 0.0}, {3.3, 0.7, 1.7}),
                                     BoxFromCorners({1.0, 1.0, 0.0}, {6.0, 1.1, 1.5})};
    const DepthFrame depth = RenderDepth(camera, camera.X_BC, boxes, f, 0.01, 40 + f);
    map.Integrate(ProjectDepth(depth, camera.intrinsics, camera.X_BC, Sampling(config)));
    if (f == 12) map.AddDynamicBoxes({MovingBox{boxes[1]}});
    const std::vector<Eigen::Vector3d> listed = map.OccupiedCentres();
    EXPECT_EQ(listed, OccupiedByScan(map)) << "frame " << f;
    most = std::max(most, listed.size());
  }
  EXPECT_GT(most, 50u);
}

TEST(OccupancyMap, TheWindowFollowsTheRobotAndForgetsWhatItLeaves) {
  // The camera drives 30 m along x past a box every 3 m, in a 12 x 8 m window that moves when
  // the camera is 2 m from its centre. Rays reach 3.5 m, less than the 4 m the window keeps
  // ahead, so the window must hold exactly what an 80 m window that never moves holds (both
  // grids are anchored at the world origin).
  OccupancyMapConfig rolling = SmallMap();
  rolling.local_update_x_m = rolling.raycast_max_m = 3.5;
  OccupancyMapConfig fixed = rolling;
  fixed.size_x_m = 80.0;
  fixed.recentre_distance_m = 39.0;
  OccupancyMapConfig short_fixed = rolling;
  short_fixed.follow_robot = false;
  std::vector<Box3> boxes;
  for (int k = 1; k <= 11; ++k) {
    const double x = 3.0 * k + 0.03, y = k % 2 == 0 ? 0.6 : -0.6;
    boxes.push_back(BoxFromCorners({x, y - 0.25, 0.0}, {x + 0.3, y + 0.25, 0.8}));
  }
  const CameraModel camera = TestCamera();
  OccupancyMap map(rolling), whole(fixed), box_at_origin(short_fixed);
  const std::size_t voxels = static_cast<std::size_t>(map.num_voxels().prod());
  int moves = 0, frames_outside_box = 0;
  Eigen::Vector3i window = map.window_min_voxel();
  for (int f = 0; f <= 150; ++f) {
    Eigen::Isometry3d X_WC = camera.X_BC;
    X_WC.translation().x() += 0.2 * f;
    const DepthFrame depth = RenderDepth(camera, X_WC, boxes, f, 0.0, 60 + f);
    const DepthPoints scan = ProjectDepth(depth, camera.intrinsics, X_WC, Sampling(rolling));
    EXPECT_TRUE(map.Integrate(scan).camera_in_map) << "frame " << f;
    whole.Integrate(scan);
    frames_outside_box += box_at_origin.Integrate(scan).camera_in_map ? 0 : 1;
    moves += map.window_min_voxel() != window ? 1 : 0;
    window = map.window_min_voxel();
    ASSERT_EQ(static_cast<std::size_t>(map.num_voxels().prod()), voxels);
  }
  EXPECT_EQ(moves, 13);                // At the first 0.2 m frame more than 2 m (20 voxels) on: every 2.2 m.
  EXPECT_GT(frames_outside_box, 100);  // The fixed 12 m box sees nothing past x = 6 m.
  const std::vector<Eigen::Vector3d> occupied = map.OccupiedCentres();
  EXPECT_EQ(occupied, OccupiedByScan(map));
  ASSERT_FALSE(occupied.empty());
  const Eigen::Vector3i lo = map.window_min_voxel(), hi = lo + map.num_voxels();
  int differences = 0;
  for (int z = lo.z(); z < hi.z(); ++z)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int x = lo.x(); x < hi.x(); ++x) {
        const Eigen::Vector3i v(x, y, z);
        differences += map.StateOf(v) != whole.StateOf(v);
      }
  EXPECT_EQ(differences, 0);
  // The window is around the camera at x = 30 m: the first boxes are forgotten, and read as
  // unknown when the window comes back over them (the ring buffer's slots were cleared).
  EXPECT_FALSE(map.Contains(map.VoxelOf({3.05, -0.55, 0.45})));
  EXPECT_EQ(whole.StateAt({3.05, -0.55, 0.45}), VoxelState::kOccupied);
  for (const Eigen::Vector3d& c : occupied) EXPECT_GT(c.x(), 24.0);
  DepthPoints back;
  back.camera_W = {3.0, 0.0, 0.3};
  map.Integrate(back);
  EXPECT_TRUE(map.Contains(map.VoxelOf({3.05, -0.55, 0.45})));
  EXPECT_EQ(map.StateAt({3.05, -0.55, 0.45}), VoxelState::kUnknown);
  EXPECT_TRUE(map.OccupiedCentres().empty());
}

TEST(OccupancyMap, OnlyLocalBoxIsUpdated) {
  OccupancyMapConfig config = SmallMap();
  config.local_update_x_m = 1.5;  // The face at x = 2.03 lies outside the ±1.5 m box.
  const Box3 box = BoxFromCorners({2.03, -0.4, 0.2}, {2.43, 0.4, 0.9});
  const OccupancyMap map = MapOf({box}, 4, config);
  EXPECT_TRUE(map.OccupiedCentres().empty());
  EXPECT_EQ(map.StateAt({2.05, 0.05, 0.55}), VoxelState::kUnknown);
  EXPECT_EQ(map.StateAt({1.05, 0.05, 0.55}), VoxelState::kFree);
}

TEST(OccupancyMap, AFixedVoxelCountIsARangeCutTheRangeFractionLifts) {
  // A wall 4.0 m ahead: with f = 200 px and skip 2, a 0.1 m voxel holds about
  // (0.1 x 200 / (2 x 4.0))^2 = 6 returns, fewer than a fixed 15, so the wall stays unknown
  // with the fixed count. The range fraction 0.3 asks for ceil(0.3 x 6.25) = 2 there.
  const Box3 wall = BoxFromCorners({4.03, -1.0, 0.0}, {4.13, 1.0, 1.5});
  OccupancyMapConfig config = SmallMap();
  config.voxel_filter_range_fraction = 0.0;
  config.voxel_filter_partial_hits = false;  // The filter's count alone.
  EXPECT_TRUE(MapOf({wall}, 4, config).OccupiedCentres().empty());
  EXPECT_EQ(MapOf({wall}, 4, config).StateAt({4.05, 0.05, 0.55}), VoxelState::kUnknown);
  config.voxel_filter_range_fraction = 0.3;
  EXPECT_EQ(MapOf({wall}, 4, config).StateAt({4.05, 0.05, 0.55}), VoxelState::kOccupied);
  config.use_voxel_filter = false;
  EXPECT_EQ(MapOf({wall}, 4, config).StateAt({4.05, 0.05, 0.55}), VoxelState::kOccupied);
}

// No rays yet, from a camera at (0, 0.05, 0.55) whose view holds every point.
DepthPoints ViewEverywhere() {
  DepthPoints rays;
  rays.camera_W = {0.0, 0.05, 0.55};
  rays.view.X_CW = TestCamera().X_BC.inverse();
  rays.view.fx_px = rays.view.fy_px = 200.0;
  rays.view.u_max_px = rays.view.v_max_px = 1e9;
  rays.view.u_min_px = rays.view.v_min_px = -1e9;
  return rays;
}

// Rays along y = 0.05, z = 0.55 (ViewEverywhere): `hits` ending at x = hit_x_m and `frees`
// free ends at x = free_x_m, in that order.
DepthPoints RaysAlongX(int hits, double hit_x_m, int frees, double free_x_m) {
  DepthPoints rays = ViewEverywhere();
  for (int k = 0; k < hits + frees; ++k) {
    rays.points_W.push_back({k < hits ? hit_x_m : free_x_m, 0.05 + 0.001 * k, 0.55});
    rays.is_hit.push_back(k < hits ? 1 : 0);
  }
  return rays;
}

TEST(OccupancyMap, AMissClearsOnlyVoxelsWhoseCentreIsInView) {
  // Four frames of returns make a voxel occupied; then rays cross it while its centre is out
  // of view (as when the edge of the view cuts a voxel whose leg has left it).
  const Eigen::Vector3d centre(2.05, 0.05, 0.55);
  DepthPoints hits = ViewEverywhere();
  for (int k = 0; k < 20; ++k) {
    hits.points_W.push_back(centre + Eigen::Vector3d(0.0, 0.002 * k, 0.0));
    hits.is_hit.push_back(1);
  }
  DepthPoints passing = hits;
  passing.points_W = {{4.0, 0.05, 0.55}};  // A free ray end behind the voxel.
  passing.is_hit = {0};
  passing.view.u_min_px = 1e8;  // Nothing is in this view.
  for (const bool clear_only_in_view : {true, false}) {
    OccupancyMapConfig config = SmallMap();
    config.clear_only_in_view = clear_only_in_view;
    OccupancyMap map(config);
    for (int f = 0; f < 4; ++f) map.Integrate(hits);
    ASSERT_EQ(map.StateAt(centre), VoxelState::kOccupied);
    for (int f = 0; f < 4; ++f) map.Integrate(passing);
    EXPECT_EQ(map.StateAt(centre), clear_only_in_view ? VoxelState::kOccupied : VoxelState::kFree);
    // Beyond the voxel only the passing ray went.
    EXPECT_EQ(map.StateAt({3.05, 0.05, 0.55}), clear_only_in_view ? VoxelState::kUnknown : VoxelState::kFree);
  }
}

TEST(OccupancyMap, RaysThatClearAVoxelLeaveFreeSpaceEvidenceUntilItIsOccupied) {
  OccupancyMapConfig config = SmallMap();
  config.use_voxel_filter = false;
  OccupancyMap map(config);
  const Eigen::Vector3d walked(2.05, 0.05, 0.55), beside(2.05, 1.05, 0.55), far_away(50.0, 0.0, 0.55);
  const Eigen::Vector3i voxel = map.VoxelOf(walked);
  map.Integrate(RaysAlongX(0, 0.0, 1, 4.0));  // A free ray along y = 0.05 crosses it.
  EXPECT_EQ(map.FramesSinceCleared(voxel), 0);
  EXPECT_EQ(map.FramesSinceCleared(map.VoxelOf(beside)), -1);  // No ray went there.
  EXPECT_EQ(map.FramesSinceCleared(map.VoxelOf(far_away)), -1);  // Outside the window.
  // Something steps in: hit once, the voxel is still free, and rays had cleared it a frame ago.
  map.Integrate(RaysAlongX(1, 2.05, 0, 0.0));
  EXPECT_EQ(map.FramesSinceCleared(voxel), 1);
  EXPECT_EQ(map.StateAt(walked), VoxelState::kFree);
  MapEvidence evidence = map.EvidenceOf({walked, beside, far_away}, 1);
  EXPECT_EQ(evidence.num_points, 3);
  EXPECT_EQ(evidence.num_recently_free, 1);
  EXPECT_EQ(evidence.num_occupied, 0);
  EXPECT_EQ(map.EvidenceOf({walked}, 0).num_recently_free, 0);  // Older than the age asked.
  // Hit for good, it is occupied: structure, not evidence of a mover.
  for (int f = 0; f < 4; ++f) map.Integrate(RaysAlongX(1, 2.05, 0, 0.0));
  evidence = map.EvidenceOf({walked, beside, far_away}, 100);
  EXPECT_EQ(evidence.num_occupied, 1);
  EXPECT_EQ(evidence.num_recently_free, 0);
  EXPECT_DOUBLE_EQ(evidence.OccupiedShare(), 1.0 / 3.0);
  // A free region is no ray: it frees the voxel without evidence.
  map.AddDynamicBoxes({MovingBox{BoxFromCorners({1.9, 0.9, 0.0}, {2.2, 1.2, 1.0})}});
  EXPECT_EQ(map.StateAt(beside), VoxelState::kFree);
  EXPECT_EQ(map.FramesSinceCleared(map.VoxelOf(beside)), -1);
}

TEST(OccupancyMap, OnlyMeasuredRaysLeaveFreeSpaceEvidence) {
  // A pixel without depth (stereo on a plain wall) casts a free ray that only assumes the space
  // empty; a ray that ended on a return measured it.
  const Eigen::Vector3d walked(2.05, 0.05, 0.55);
  DepthPoints assumed = RaysAlongX(0, 0.0, 1, 4.0);
  assumed.is_assumed_free = {1};
  DepthPoints assumed_then_measured = RaysAlongX(1, 3.05, 1, 4.0);
  std::swap(assumed_then_measured.points_W[0], assumed_then_measured.points_W[1]);
  std::swap(assumed_then_measured.is_hit[0], assumed_then_measured.is_hit[1]);
  assumed_then_measured.is_assumed_free = {1, 0};
  for (const bool measured_only : {true, false}) {
    OccupancyMapConfig config = SmallMap();
    config.use_voxel_filter = false;
    config.evidence_from_measured_rays = measured_only;
    OccupancyMap map(config);
    map.Integrate(assumed);
    EXPECT_EQ(map.StateAt(walked), VoxelState::kFree) << measured_only;  // Cleared all the same.
    EXPECT_EQ(map.FramesSinceCleared(map.VoxelOf(walked)), measured_only ? -1 : 0);
    // The measured ray stops its walk where the assumed one passed, and still marks the rest.
    OccupancyMap second(config);
    second.Integrate(assumed_then_measured);
    EXPECT_EQ(second.FramesSinceCleared(second.VoxelOf(walked)), 0) << measured_only;
    EXPECT_EQ(second.FramesSinceCleared(second.VoxelOf({3.55, 0.05, 0.55})), measured_only ? -1 : 0);
  }
}

TEST(OccupancyMap, APointJustInFrontOfAnOccupiedVoxelAlongItsRayCountsAsOnIt) {
  OccupancyMapConfig config = SmallMap();
  config.use_voxel_filter = false;
  OccupancyMap map(config);
  for (int f = 0; f < 4; ++f) map.Integrate(RaysAlongX(1, 2.05, 0, 0.0));  // A face at x = 2.05.
  const Eigen::Vector3d camera = ViewEverywhere().camera_W;
  const Eigen::Vector3d in_front(1.87, 0.05, 0.55), farther_in_front(1.65, 0.05, 0.55), beside(2.05, 0.25, 0.55);
  ASSERT_EQ(map.StateAt(in_front), VoxelState::kFree);
  ASSERT_EQ(map.StateAt(beside), VoxelState::kUnknown);
  const MapEvidence slack = map.EvidenceOf({in_front, farther_in_front, beside}, 0, camera, 0.2);
  EXPECT_EQ(slack.num_occupied, 0);
  EXPECT_EQ(slack.num_in_front_of_occupied, 1);  // Not 0.4 m short of it, nor beside it.
  EXPECT_DOUBLE_EQ(slack.StaticShare(), 1.0 / 3.0);
  EXPECT_EQ(map.EvidenceOf({in_front}, 0, camera, 0.0).num_in_front_of_occupied, 0);
  // 0.13 m before the occupied voxel [2.0, 2.1): a slack of 0.1 m does not reach it, 0.15 m
  // does (sampled at 0.075 m, not only at a whole voxel).
  EXPECT_EQ(map.EvidenceOf({in_front}, 0, camera, 0.1).num_in_front_of_occupied, 0);
  EXPECT_EQ(map.EvidenceOf({in_front}, 0, camera, 0.15).num_in_front_of_occupied, 1);

  // Behind the face, seen from beyond it, the face is not behind the point.
  EXPECT_EQ(map.EvidenceOf({in_front}, 0, {4.0, 0.05, 0.55}, 0.2).num_in_front_of_occupied, 0);
}

TEST(OccupancyMap, AMissDoesNotClearAConfirmedVoxelNearerThanTheCameraSees) {
  // A leg 0.35 m ahead and another 0.65 m ahead are mapped; then the camera sees nothing
  // nearer than 0.3 m (a ZED's minimum depth) and only rays beside the legs cross their
  // voxels. The near voxel reaches within the blind depth (its centre at 0.35 m less its half
  // diagonal, 0.087 m), where the leg could not have returned a ray: hit in 6 frames, it keeps
  // its evidence; made occupied by its 4th hit only (one noisy frame more), it is cleared.
  const Eigen::Vector3d camera = ViewEverywhere().camera_W;
  const Eigen::Vector3d near_leg = camera + Eigen::Vector3d(0.35, 0.0, 0.0);
  const Eigen::Vector3d far_leg = camera + Eigen::Vector3d(0.65, 0.0, 0.0);
  DepthPoints hits = ViewEverywhere();
  for (const Eigen::Vector3d& leg : {near_leg, far_leg}) {
    for (int k = 0; k < 20; ++k) {
      hits.points_W.push_back(leg + Eigen::Vector3d(0.0, 0.001 * k, 0.0));
      hits.is_hit.push_back(1);
    }
  }
  DepthPoints passing = ViewEverywhere();
  passing.points_W = {camera + Eigen::Vector3d(3.0, 0.0, 0.0)};  // A free end behind both.
  passing.is_hit = {0};
  passing.view.min_depth_m = 0.3;
  for (const int hit_frames : {6, 4}) {
    OccupancyMap map(SmallMap());
    for (int f = 0; f < hit_frames; ++f) map.Integrate(hits);
    ASSERT_EQ(map.StateAt(near_leg), VoxelState::kOccupied);
    ASSERT_EQ(map.StateAt(far_leg), VoxelState::kOccupied);
    for (int f = 0; f < 6; ++f) map.Integrate(passing);  // Enough misses to clear six hits (p_miss 0.4).
    EXPECT_EQ(map.StateAt(near_leg), hit_frames == 6 ? VoxelState::kOccupied : VoxelState::kFree) << hit_frames;
    EXPECT_EQ(map.StateAt(far_leg), VoxelState::kFree);
  }
}

TEST(OccupancyMap, StrayRaysForTwoFramesDoNotClearASurfaceSeenForASecond) {
  // A surface hit for 15 frames (a second at 15 Hz), then two frames in which the rays pass
  // through its voxel (a stereo matcher's wrong depths at an edge). The paper profile's miss
  // (OctoMap's 0.4) keeps it; upstream's 0.25 clears it in those two frames.
  const Eigen::Vector3d surface(2.05, 0.05, 0.55);
  const DepthPoints hits = RaysAlongX(20, 2.05, 0, 0.0);
  const DepthPoints passing = RaysAlongX(0, 0.0, 1, 4.0);
  for (const double p_miss : {0.4, 0.25}) {
    OccupancyMapConfig config = SmallMap();
    config.p_miss = p_miss;
    OccupancyMap map(config);
    for (int f = 0; f < 15; ++f) map.Integrate(hits);
    ASSERT_EQ(map.StateAt(surface), VoxelState::kOccupied);
    for (int f = 0; f < 2; ++f) map.Integrate(passing);
    EXPECT_EQ(map.StateAt(surface), p_miss == 0.4 ? VoxelState::kOccupied : VoxelState::kFree) << p_miss;
    for (int f = 0; f < 4; ++f) map.Integrate(passing);  // Six frames of misses clear it.
    EXPECT_EQ(map.StateAt(surface), VoxelState::kFree) << p_miss;
  }
}

TEST(OccupancyMap, AHeldReturnKeepsItsVoxelFromTheRaysThatPassThrough) {
  // A pillar mapped for a second; then a person box covers it (the people mask holds its
  // returns) while rays pass through its voxel. Held, it stays occupied and no ray clears it;
  // dropped, as before, those rays clear it and leave free-space evidence where it stands.
  const Eigen::Vector3d pillar(2.05, 0.05, 0.55);
  const DepthPoints hits = RaysAlongX(20, 2.05, 0, 0.0);
  DepthPoints masked = RaysAlongX(0, 0.0, 1, 4.0);
  for (const bool held : {true, false}) {
    masked.held_W = held ? hits.points_W : std::vector<Eigen::Vector3d>{};
    OccupancyMap map(SmallMap());
    for (int f = 0; f < 15; ++f) map.Integrate(hits);
    ASSERT_EQ(map.StateAt(pillar), VoxelState::kOccupied);
    for (int f = 0; f < 8; ++f) map.Integrate(masked);
    EXPECT_EQ(map.StateAt(pillar), held ? VoxelState::kOccupied : VoxelState::kFree) << held;
    EXPECT_EQ(map.EvidenceOf({pillar}, 45).num_recently_free, held ? 0 : 1) << held;
    // The ray still clears the space in front of what is held.
    EXPECT_EQ(map.StateAt({1.05, 0.05, 0.55}), VoxelState::kFree) << held;
  }
}

TEST(OccupancyMap, AWalkersFreeRegionClearsHisTrailAndSparesTheTableBesideHim) {
  // A voxel the walker left 0.25 m behind him (his trail, before he was tracked) and a table
  // top 0.35 m to his side. The swept region frees the trail and keeps the table; upstream's
  // region (the box with 0.3 / 0.5 m margins) frees both.
  const Box3 walker = BoxFromCorners({2.8, -0.2, 0.0}, {3.2, 0.2, 1.7});
  const Eigen::Vector3d trail(2.55, 0.05, 0.55), table(3.05, 0.55, 0.55);
  OccupancyMapConfig config = SmallMap();
  config.use_voxel_filter = false;
  DepthPoints hits = ViewEverywhere();
  for (const Eigen::Vector3d& p : {trail, table}) {
    hits.points_W.push_back(p);
    hits.is_hit.push_back(1);
  }
  for (const bool upstream : {false, true}) {
    if (upstream) {
      config.free_sweep_s = 0.0;
      config.free_margin_x_m = 0.3;
      config.free_margin_y_m = 0.5;
    }
    OccupancyMap map(config);
    for (int f = 0; f < 4; ++f) map.Integrate(hits);
    ASSERT_EQ(map.StateAt(trail), VoxelState::kOccupied);
    ASSERT_EQ(map.StateAt(table), VoxelState::kOccupied);
    map.AddDynamicBoxes({{walker, Eigen::Vector2d(1.0, 0.0)}});
    EXPECT_EQ(map.StateAt(trail), VoxelState::kFree) << upstream;
    EXPECT_EQ(map.StateAt(table), upstream ? VoxelState::kFree : VoxelState::kOccupied);
  }
}

TEST(OccupancyMap, UpstreamRayCountingAddsTheMissesOfFreeEndsAndWalkStops) {
  const Eigen::Vector3d voxel(2.05, 0.05, 0.55);
  OccupancyMapConfig config = SmallMap();
  config.use_voxel_filter = false;
  // Two returns in a voxel and two free ray ends there (rays cut short by something, as at
  // the map's edge). Ours: 2 hits, 1 miss (the first return's walk): a hit. Upstream: each
  // free end counts a miss of its own: 2 hits, 3 misses.
  const DepthPoints cut_short = RaysAlongX(2, 2.05, 2, 2.06);
  // One return, then a free ray through it from beyond, whose walk stops where the return's
  // walk began. Ours stops before the voxel: 1 hit, 1 miss. Upstream counts the stop: 1, 2.
  const DepthPoints passing = RaysAlongX(1, 2.05, 1, 3.05);
  for (const bool upstream : {false, true}) {
    config.upstream_ray_counting = upstream;
    for (const DepthPoints* rays : {&cut_short, &passing}) {
      OccupancyMap map(config);
      for (int f = 0; f < 4; ++f) map.Integrate(*rays);
      EXPECT_EQ(map.StateAt(voxel), upstream ? VoxelState::kFree : VoxelState::kOccupied)
          << (upstream ? "upstream" : "ours") << (rays == &passing ? ", passing" : ", cut short");
      EXPECT_EQ(map.StateAt({1.05, 0.05, 0.55}), VoxelState::kFree);
    }
  }
}

TEST(OccupancyMap, TooFewReturnsForTheFilterAddUpAsPartialHits) {
  // Two returns a frame where the fixed filter asks 15 (a table top seen edge-on): each frame
  // adds 2/15 of a hit, so (1.386 + 2.002) / (0.847 x 2 / 15) = 30 frames make it occupied.
  const Eigen::Vector3d voxel(2.05, 0.05, 0.55);
  OccupancyMapConfig config = SmallMap();
  config.voxel_filter_range_fraction = 0.0;
  const DepthPoints two_returns = RaysAlongX(2, voxel.x(), 0, 0.0);
  for (const bool partial : {false, true}) {
    config.voxel_filter_partial_hits = partial;
    OccupancyMap map(config);
    for (int f = 0; f < 29; ++f) map.Integrate(two_returns);
    EXPECT_EQ(map.StateAt(voxel), partial ? VoxelState::kFree : VoxelState::kUnknown);
    map.Integrate(two_returns);
    EXPECT_EQ(map.StateAt(voxel), partial ? VoxelState::kOccupied : VoxelState::kUnknown);
  }
}

TEST(OccupancyMap, UpstreamFreeRegionOverCoversAndFreesEveryVoxelItTouches) {
  // The person box's region starts at x = 2.08 - 0.3 = 1.78: it covers the voxel [1.7, 1.8)
  // in part, not its centre.
  const Box3 person = BoxFromCorners({2.08, -0.25, 0.0}, {2.48, 0.25, 1.7});
  const Eigen::Vector3d partly_covered(1.75, 0.05, 0.55);
  OccupancyMapConfig config = SmallMap();
  config.use_voxel_filter = false;
  config.free_sweep_s = 0.0;  // Upstream's region: the box with 0.3 / 0.5 m margins.
  config.free_margin_x_m = 0.3;
  config.free_margin_y_m = 0.5;
  for (const bool upstream : {false, true}) {
    config.upstream_free_region = upstream;
    EXPECT_NEAR(FreeRegionOfBox({person}, config).max_m().z(), upstream ? 0.85 + 1.7 + 0.3 : 1.7 + 0.3, 1e-12);
    OccupancyMap map(config);
    for (int f = 0; f < 4; ++f) map.Integrate(RaysAlongX(1, partly_covered.x(), 0, 0.0));
    ASSERT_EQ(map.StateAt(partly_covered), VoxelState::kOccupied);
    map.AddDynamicBoxes({MovingBox{person}});
    EXPECT_EQ(map.StateAt(partly_covered), upstream ? VoxelState::kFree : VoxelState::kOccupied);
  }
}

TEST(DepthProjection, BackProjectsWithMarginAndSkip) {
  CameraModel camera = TestCamera(20, 12, 10.0);
  DepthFrame frame = testing::RenderDepth(camera, camera.X_BC, {});
  for (float& d : frame.depth_m) d = 2.0f;
  frame.depth_m[3 * 20 + 5] = std::numeric_limits<float>::quiet_NaN();  // (u 5, v 3): no return.
  frame.depth_m[5 * 20 + 7] = 0.1f;                                     // too near: skipped.
  DepthSampling s;
  s.margin_px = 3;
  s.skip_px = 2;
  const DepthPoints pts = ProjectDepth(frame, camera.intrinsics, Eigen::Isometry3d::Identity(), s);
  // u in {3, 5, ..., 15} (7), v in {3, 5, 7} (3), minus the skipped too-near pixel.
  ASSERT_EQ(pts.size(), 20u);
  EXPECT_EQ(pts.pixel_u[0], 3);
  EXPECT_EQ(pts.pixel_v[0], 3);
  EXPECT_TRUE(pts.points_W[0].isApprox(Eigen::Vector3d((3 - 10) * 0.2, (3 - 6) * 0.2, 2.0)));
  EXPECT_EQ(pts.pixel_u[1], 5);
  EXPECT_EQ(pts.is_hit[1], 0);
  EXPECT_FLOAT_EQ(pts.depth_m[1], 5.0f);  // A free ray of the raycast length.
  EXPECT_EQ(pts.is_assumed_free[1], 1);   // ... that nothing measured.
  EXPECT_EQ(pts.is_hit[0], 1);
  EXPECT_EQ(pts.is_assumed_free[0], 0);
}

TEST(DepthProjection, ItsViewHoldsWhatTheSampledPixelsSee) {
  const CameraModel camera = TestCamera(20, 12, 10.0);
  DepthFrame frame = testing::RenderDepth(camera, camera.X_BC, {});
  DepthSampling s;
  s.margin_px = 3;
  const DepthPoints pts = ProjectDepth(frame, camera.intrinsics, camera.X_BC, s);
  // 2 m ahead, one pixel is 0.2 m: the image spans y in [-2, 2]; the margin leaves
  // columns 3..16, that is y in (-(16.5 - 10), 10 - 2.5] x 0.2.
  EXPECT_TRUE(pts.view.Contains({2.0, 0.0, 0.5}));
  EXPECT_TRUE(pts.view.Contains({2.0, 1.4, 0.5}));
  EXPECT_FALSE(pts.view.Contains({2.0, 1.6, 0.5}));
  EXPECT_TRUE(pts.view.Contains({2.0, -1.2, 0.5}));
  EXPECT_FALSE(pts.view.Contains({2.0, -1.4, 0.5}));
  EXPECT_FALSE(pts.view.Contains({-2.0, 0.0, 0.5}));  // Behind the camera.
  // Skipped too-near pixels: nothing nearer than the minimum depth is seen.
  EXPECT_EQ(pts.view.min_depth_m, s.min_depth_m);
  EXPECT_FALSE(pts.view.Contains({0.25, 0.0, 0.5}));
  EXPECT_TRUE(pts.view.Contains({0.35, 0.0, 0.5}));
  EXPECT_FALSE(pts.view.Contains({0.35, 0.0, 0.5}, 0.1));
  s.too_near = DepthPixelRule::kClamp;  // Upstream: a too-near return is a hit at the minimum.
  EXPECT_EQ(ProjectDepth(frame, camera.intrinsics, camera.X_BC, s).view.min_depth_m, 0.0);
  EXPECT_DOUBLE_EQ(pts.samples_per_radian, 10.0 / s.skip_px);
  // Project gives the pixel and the optical depth that Contains tests.
  double u = 0.0, v = 0.0, z = 0.0;
  ASSERT_TRUE(pts.view.Project(pts.view.X_CW.inverse() * Eigen::Vector3d(0.4, -0.2, 2.0), &u, &v, &z));
  EXPECT_NEAR(u, pts.view.cx_px + 10.0 * 0.2, 1e-9);
  EXPECT_NEAR(v, pts.view.cy_px - 10.0 * 0.1, 1e-9);
  EXPECT_NEAR(z, 2.0, 1e-9);
  EXPECT_FALSE(pts.view.Project(pts.view.X_CW.inverse() * Eigen::Vector3d(0.0, 0.0, -1.0), &u, &v, &z));
  EXPECT_NEAR(z, -1.0, 1e-9);
}

TEST(DepthProjection, QuantisesLikeUpstream) {
  CameraModel camera = TestCamera(8, 8, 10.0);
  DepthFrame frame = testing::RenderDepth(camera, camera.X_BC, {});
  for (float& d : frame.depth_m) d = 1.234f;
  DepthSampling s;
  s.margin_px = 0;
  s.skip_px = 4;
  s.depth_scale = 10.0;  // decimetres, the map's upstream scale
  const DepthPoints pts = ProjectDepth(frame, camera.intrinsics, Eigen::Isometry3d::Identity(), s);
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_FLOAT_EQ(pts.depth_m[0], 1.2f);
}

TEST(DepthProjection, SizeMismatchNamesTheFrame) {
  CameraModel camera = TestCamera(8, 8, 10.0);
  DepthFrame frame = testing::RenderDepth(camera, camera.X_BC, {});
  frame.width_px = 9;
  EXPECT_THROW(ProjectDepth(frame, camera.intrinsics, Eigen::Isometry3d::Identity(), {}), Error);
}

}  // namespace
}  // namespace pccbf::pipeline
