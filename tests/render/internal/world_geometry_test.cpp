#include "render/internal/world_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "render/internal/view_cameras.hpp"
#include "render/panel_layout.hpp"

namespace pccbf::render::internal {
namespace {

TEST(HeightColor, RampsFromLightToDarkAndClamps) {
  EXPECT_EQ(HeightColor(0.0, 0.0, 2.5), (Rgb{217, 210, 181}));
  EXPECT_EQ(HeightColor(2.5, 0.0, 2.5), (Rgb{90, 70, 50}));
  EXPECT_EQ(HeightColor(-3.0, 0.0, 2.5), HeightColor(0.0, 0.0, 2.5));
  EXPECT_EQ(HeightColor(9.0, 0.0, 2.5), HeightColor(2.5, 0.0, 2.5));
  // A third of the way up is the second stop.
  EXPECT_EQ(HeightColor(1.0, 0.5, 2.0), (Rgb{184, 162, 122}));
}

TEST(Fade, MovesTowardsTheBackground) {
  EXPECT_EQ(Fade({255, 96, 0}, {255, 255, 255}, 1.0), (Rgb{255, 96, 0}));
  EXPECT_EQ(Fade({255, 96, 0}, {255, 255, 255}, 0.0), (Rgb{255, 255, 255}));
  EXPECT_EQ(Fade({255, 96, 0}, {255, 255, 255}, 0.5), (Rgb{255, 176, 128}));  // 175.5, 127.5 rounded
}

TEST(ParseHexColor, ReadsRrGgBb) { EXPECT_EQ(ParseHexColor("#0a80Ff"), (Rgb{10, 128, 255})); }

TEST(BuildWorldGeometry, HidesVoxelFacesAgainstNeighboursAndDropsEnclosedVoxels) {
  PanelScene scene;
  RenderConfig config;
  // A 3x3x3 block of 0.1 m voxels: the centre one is enclosed, a corner shows three faces.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) scene.static_voxels_W.emplace_back(1.0 + 0.1 * i, -0.5 + 0.1 * j, 0.05 + 0.1 * k);
    }
  }
  WorldGeometry geometry;
  BuildWorldGeometry(scene, config, &geometry);
  ASSERT_EQ(geometry.map.size(), 26u);
  const Cuboid& corner = geometry.map.front();  // (1.0, -0.5, 0.05)
  EXPECT_EQ(corner.hidden_faces, kFaceTop | kFacePlusX | kFacePlusY);
  EXPECT_FLOAT_EQ(corner.half_size[0], 0.05f);
}

TEST(BuildWorldGeometry, AnEmptySceneDrawsOnlyTheRobot) {
  WorldGeometry geometry;
  BuildWorldGeometry(PanelScene{}, RenderConfig{}, &geometry);
  EXPECT_TRUE(geometry.map.empty());
  EXPECT_TRUE(geometry.labels.empty());
  // Three circles of 48 segments and the heading line.
  EXPECT_EQ(geometry.overlay.size(), 3u * 48u + 1u);
}

TEST(ChaseCamera, SitsBehindAndAboveTheRobotAndLooksAtThePointAhead) {
  PanelScene scene;
  scene.X_WB = Eigen::Translation3d(2.0, 1.0, 0.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  RenderConfig config;
  const Eigen::Vector3d eye = ChaseEye(scene, config);
  // Heading +y: the eye is chase_distance_m = 2.5 m towards -y, 2.2 m up.
  EXPECT_NEAR(eye.x(), 2.0, 1e-12);
  EXPECT_NEAR(eye.y(), 1.0 - 2.5, 1e-12);
  EXPECT_NEAR(eye.z(), 2.2, 1e-12);
  const PixelRect rect{0, 0, 640, 332};
  const auto centre = ProjectToPanel(ChaseViewProjection(scene, config, 640.0 / 332.0), rect,
                                     Eigen::Vector3d(2.0, 1.0 + 2.0, 0.0));
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x(), 320.0, 1e-6);
  EXPECT_NEAR(centre->y(), 166.0, 1e-6);
  // A point behind the camera does not project.
  EXPECT_FALSE(ProjectToPanel(ChaseViewProjection(scene, config, 640.0 / 332.0), rect,
                              Eigen::Vector3d(2.0, -5.0, 1.0)).has_value());
}

TEST(TopCamera, AgreesWithTopViewPixel) {
  PanelScene scene;
  scene.X_WB = Eigen::Translation3d(-3.0, 4.0, 0.0) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  RenderConfig config;
  const PanelLayout layout = ComputePanelLayout(config);
  const Eigen::Vector3d p_W(-1.3, 5.1, 0.4);
  const auto projected = ProjectToPanel(TopViewProjection(scene, config, layout.top), layout.top, p_W);
  ASSERT_TRUE(projected.has_value());
  const Eigen::Vector2d expected = TopViewPixel(config, layout, Eigen::Vector2d(-3.0, 4.0), p_W.head<2>());
  EXPECT_NEAR(projected->x(), expected.x(), 1e-9);
  EXPECT_NEAR(projected->y(), expected.y(), 1e-9);
}

}  // namespace
}  // namespace pccbf::render::internal
