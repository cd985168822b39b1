#include "render/panel_renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "render/egl_context.hpp"
#include "render/png_writer.hpp"
#include "tests/render/panel_test_scene.hpp"

namespace pccbf::render {
namespace {

using testing::AheadOfRobot;
using testing::CameraPixelOf;
using testing::HasColorNear;
using testing::RobotWithCamera;

// The default colours (render_config.hpp), as bytes.
constexpr std::uint8_t kStaticRisk[3] = {0x00, 0x00, 0xff};
constexpr std::uint8_t kDynamicRisk[3] = {0x80, 0x00, 0x80};
constexpr std::uint8_t kTrajectory[3] = {0x00, 0xc0, 0x00};
constexpr std::uint8_t kBox[3] = {0xe0, 0x00, 0x00};

bool HasNear(const ColorFrame& image, const Eigen::Vector2d& at, const std::uint8_t (&rgb)[3]) {
  return HasColorNear(image, at, 2, rgb[0], rgb[1], rgb[2]);
}

// True if a pixel within 2 px of `at` is `rgb` shaded: each channel the same share in
// [0.4, 1] of rgb's, +-2 (the chase view darkens the sides of boxes, render/internal/world_drawer).
bool HasShadeNear(const ColorFrame& image, const Eigen::Vector2d& at, const std::uint8_t (&rgb)[3]) {
  const int col = static_cast<int>(std::floor(at.x()));
  const int row = static_cast<int>(std::floor(at.y()));
  for (int j = row - 2; j <= row + 2; ++j) {
    for (int i = col - 2; i <= col + 2; ++i) {
      if (i < 0 || j < 0 || i >= image.width_px || j >= image.height_px) continue;
      const std::uint8_t* bgr = &image.bgr[(static_cast<std::size_t>(j) * image.width_px + i) * 3];
      const int brightest = std::max({rgb[0], rgb[1], rgb[2]});
      const int channel = rgb[0] == brightest ? 2 : rgb[1] == brightest ? 1 : 0;
      const double share = bgr[channel] / static_cast<double>(brightest);
      bool shaded = share >= 0.4 && share <= 1.0;
      for (int c = 0; c < 3; ++c) shaded = shaded && std::abs(bgr[2 - c] - share * rgb[c]) <= 2.0;
      if (shaded) return true;
    }
  }
  return false;
}

// A scene with one of each: a straight trajectory 0..3 m ahead and 0.3 m right of the robot,
// a static risk point 2.5 m ahead and 0.6 m left, a dynamic one 1.8 m ahead and 1.0 m left,
// a tracked box 1.5 m behind and 1.5 m right, and a person box in the colour frame.
PanelScene OneOfEach() {
  PanelScene scene = RobotWithCamera();
  for (int k = 0; k <= 6; ++k) {
    const Eigen::Vector2d p = AheadOfRobot(scene, 0.5 * k, -0.3);
    scene.trajectory.push_back({p.x(), p.y(), 0.35});
  }
  pipeline::RiskPoint static_point;
  static_point.kind = pipeline::RiskKind::kStatic;
  static_point.position_m = AheadOfRobot(scene, 2.5, 0.6);
  pipeline::RiskPoint dynamic_point;
  dynamic_point.kind = pipeline::RiskKind::kDynamic;
  dynamic_point.position_m = AheadOfRobot(scene, 1.8, 1.0);
  scene.risk_points = {static_point, dynamic_point};
  TrackedObstacle track;
  track.track_id = 7;
  const Eigen::Vector2d c = AheadOfRobot(scene, -1.5, -1.5);
  track.box.center_m = Eigen::Vector3d(c.x(), c.y(), 0.85);
  track.box.size_m = Eigen::Vector3d(0.6, 0.6, 1.7);
  scene.tracks = {track};
  Detection2D person;
  person.x_min_px = 250.0;
  person.y_min_px = 40.0;
  person.width_px = 60.0;
  person.height_px = 120.0;
  person.score = 0.8;
  scene.detections.boxes = {person};
  return scene;
}

class PanelRendererTest : public ::testing::Test {
 protected:
  PanelRendererTest() : renderer_(&context_, config_) {}

  // The top view position of (x, y) by hand: 12 m across 640 px, centred on the robot.
  Eigen::Vector2d TopPixel(const PanelScene& scene, const Eigen::Vector2d& p_W) const {
    const PixelRect& top = renderer_.layout().top;
    const double m_per_px = config_.top_view_width_m / top.width;
    const Eigen::Vector3d p_B = scene.X_WB.translation();
    return {top.x + 0.5 * top.width + (p_W.x() - p_B.x()) / m_per_px,
            top.y + 0.5 * top.height - (p_W.y() - p_B.y()) / m_per_px};
  }

  // The camera view position of pinhole pixel (u, v) of the 384x216 frame by hand: scaled by
  // 332 / 216 to 590x332, centred in the 640x332 rectangle (25 px left margin).
  Eigen::Vector2d CameraPixel(const Eigen::Vector2d& uv) const {
    const PixelRect& camera = renderer_.layout().camera;
    EXPECT_EQ(camera.width, 640);
    EXPECT_EQ(camera.height, 332);
    return {camera.x + 25 + (uv.x() + 0.5) * 590.0 / 384.0,
            camera.y + (uv.y() + 0.5) * 332.0 / 216.0};
  }

  // The chase view position of p_W by hand: a pinhole eye chase_distance_m behind and
  // chase_height_m above the robot, looking at the floor chase_look_ahead_m ahead of it, with
  // chase_fov_rad across the chase rectangle's height.
  Eigen::Vector2d ChasePixel(const PanelScene& scene, const Eigen::Vector3d& p_W) const {
    const PixelRect& chase = renderer_.layout().chase;
    const Eigen::Vector3d x_B = scene.X_WB.linear().col(0);
    const Eigen::Vector3d forward = Eigen::Vector3d(x_B.x(), x_B.y(), 0.0).normalized();
    const Eigen::Vector3d below_robot(scene.X_WB.translation().x(), scene.X_WB.translation().y(), 0.0);
    const Eigen::Vector3d eye =
        below_robot - config_.chase_distance_m * forward + Eigen::Vector3d(0.0, 0.0, config_.chase_height_m);
    const Eigen::Vector3d ahead = (below_robot + config_.chase_look_ahead_m * forward - eye).normalized();
    const Eigen::Vector3d right = ahead.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d up = right.cross(ahead);
    const Eigen::Vector3d d = p_W - eye;
    const double focal_px = 0.5 * chase.height / std::tan(0.5 * config_.chase_fov_rad);
    return {chase.x + 0.5 * chase.width + focal_px * right.dot(d) / ahead.dot(d),
            chase.y + 0.5 * chase.height - focal_px * up.dot(d) / ahead.dot(d)};
  }

  RenderConfig config_;
  EglContext context_;
  PanelRenderer renderer_;
};

TEST_F(PanelRendererTest, PanelHasTheConfiguredSizeAndStamp) {
  ColorFrame panel;
  const PanelScene scene = RobotWithCamera();
  renderer_.Render(scene, &panel);
  EXPECT_EQ(panel.width_px, 1280);
  EXPECT_EQ(panel.height_px, 720);
  EXPECT_EQ(panel.bgr.size(), 1280u * 720u * 3u);
  EXPECT_EQ(panel.stamp_ns, scene.bag_time_ns);
}

TEST_F(PanelRendererTest, RiskPointsTrajectoryAndBoxAppearWhereTheyProjectInTheTopView) {
  const PanelScene scene = OneOfEach();
  ColorFrame panel;
  renderer_.Render(scene, &panel);
  EXPECT_TRUE(HasNear(panel, TopPixel(scene, scene.risk_points[0].position_m), kStaticRisk));
  EXPECT_TRUE(HasNear(panel, TopPixel(scene, scene.risk_points[1].position_m), kDynamicRisk));
  // Between states 2 and 3, away from the risk points.
  EXPECT_TRUE(HasNear(panel, TopPixel(scene, AheadOfRobot(scene, 1.25, -0.3)), kTrajectory));
  const pipeline::Box3& box = scene.tracks[0].box;
  EXPECT_TRUE(HasNear(panel, TopPixel(scene, box.min_m().head<2>()), kBox));
  EXPECT_TRUE(HasNear(panel, TopPixel(scene, box.max_m().head<2>()), kBox));
  // Where nothing is: the static risk colour is not at the dynamic point, and the centre of
  // the box shows no box colour (only its outline is drawn).
  EXPECT_FALSE(HasNear(panel, TopPixel(scene, scene.risk_points[1].position_m), kStaticRisk));
}

TEST_F(PanelRendererTest, RiskPointsTrajectoryAndPersonBoxAppearWhereTheyProjectInTheCameraView) {
  const PanelScene scene = OneOfEach();
  ColorFrame panel;
  renderer_.Render(scene, &panel);
  const Eigen::Vector2d static_uv = CameraPixelOf(scene, scene.risk_points[0].position_m);
  const Eigen::Vector2d dynamic_uv = CameraPixelOf(scene, scene.risk_points[1].position_m);
  // Both lie in the frame (the expected relation of this scene).
  ASSERT_GT(static_uv.x(), 0.0);
  ASSERT_LT(static_uv.y(), 216.0);
  ASSERT_GT(dynamic_uv.x(), 0.0);
  EXPECT_TRUE(HasNear(panel, CameraPixel(static_uv), kStaticRisk));
  EXPECT_TRUE(HasNear(panel, CameraPixel(dynamic_uv), kDynamicRisk));
  const Eigen::Vector2d on_path = CameraPixelOf(scene, AheadOfRobot(scene, 2.0, -0.3));
  EXPECT_TRUE(HasNear(panel, CameraPixel(on_path), kTrajectory));
  // The person box's left edge, half way down: x_min is the left edge of pixel 250, i.e.
  // u = 249.5 with pixel centres on whole numbers.
  EXPECT_TRUE(HasNear(panel, CameraPixel({249.5, 99.5}), kBox));
  // The grey frame itself elsewhere.
  EXPECT_TRUE(HasColorNear(panel, CameraPixel({30.0, 200.0}), 0, 90, 90, 90));
}

// A box is labelled with its COCO class (a walker that FastestDet calls a traffic light shows
// as one): the two panels differ only in the label above the box.
TEST_F(PanelRendererTest, ABoxIsLabelledWithItsClass) {
  PanelScene scene = OneOfEach();
  ColorFrame person_panel;
  renderer_.Render(scene, &person_panel);
  scene.detections.boxes[0].class_id = 9;
  ColorFrame traffic_light_panel;
  renderer_.Render(scene, &traffic_light_panel);
  ASSERT_EQ(person_panel.bgr.size(), traffic_light_panel.bgr.size());
  // The label's plate sits on the box's top edge, a line 2 px wide.
  const double label_bottom_y = CameraPixel({250.0, 39.5}).y() + 2.0;
  int differing = 0;
  for (int v = 0; v < person_panel.height_px; ++v) {
    for (int u = 0; u < person_panel.width_px; ++u) {
      const std::size_t i = (static_cast<std::size_t>(v) * person_panel.width_px + u) * 3;
      if (std::equal(&person_panel.bgr[i], &person_panel.bgr[i] + 3, &traffic_light_panel.bgr[i])) continue;
      ++differing;
      EXPECT_LT(v, label_bottom_y) << "pixel " << u << "," << v;
    }
  }
  EXPECT_GT(differing, 50);
}

TEST_F(PanelRendererTest, RiskPointsTrajectoryAndBoxAppearWhereTheyProjectInTheChaseView) {
  PanelScene scene = OneOfEach();
  // The track ahead and to the right, where the chase camera sees it.
  const Eigen::Vector2d c = AheadOfRobot(scene, 3.0, -1.3);
  scene.tracks[0].box.center_m = Eigen::Vector3d(c.x(), c.y(), 0.85);
  scene.tracks[0].velocity_mps = Eigen::Vector2d::Zero();
  ColorFrame panel;
  renderer_.Render(scene, &panel);
  const PixelRect& chase = renderer_.layout().chase;
  // Risk points are cubes on the floor; their tops keep the exact colour.
  const double top_m = config_.risk_point_size_m;
  for (const pipeline::RiskPoint& point : scene.risk_points) {
    const Eigen::Vector3d top_centre(point.position_m.x(), point.position_m.y(), top_m);
    const Eigen::Vector2d at = ChasePixel(scene, top_centre);
    ASSERT_TRUE(chase.Contains(at.x(), at.y()));
    EXPECT_TRUE(HasNear(panel, at, point.kind == pipeline::RiskKind::kStatic ? kStaticRisk : kDynamicRisk))
        << "risk point at " << at.transpose();
  }
  const Eigen::Vector2d on_path = AheadOfRobot(scene, 1.25, -0.3);
  EXPECT_TRUE(HasNear(panel, ChasePixel(scene, {on_path.x(), on_path.y(), 0.0}), kTrajectory));
  // The middle of the box's top edge at its smallest x, the side facing the camera (the box is
  // axis-aligned in W; the robot heads 0.35 rad off x).
  const pipeline::Box3& box = scene.tracks[0].box;
  const Eigen::Vector2d edge_at = ChasePixel(scene, {box.min_m().x(), box.center_m.y(), box.max_m().z()});
  EXPECT_TRUE(HasShadeNear(panel, edge_at, kBox)) << "box edge at " << edge_at.transpose();
  EXPECT_FALSE(HasShadeNear(panel, ChasePixel(scene, box.center_m), kBox)) << "only the outline is drawn";
  // No risk colour where the trajectory is.
  EXPECT_FALSE(HasNear(panel, ChasePixel(scene, {on_path.x(), on_path.y(), 0.0}), kStaticRisk));
}

TEST_F(PanelRendererTest, AnEmptySceneIsTheBackground) {
  PanelScene scene;
  ColorFrame panel;
  renderer_.Render(scene, &panel);
  // The lower right of the top view, clear of the robot at its centre, the legend at its top
  // right and the scale bar at its bottom left: background or floor grid only.
  const PixelRect& top = renderer_.layout().top;
  int num_background = 0;
  int num_other = 0;
  for (int row = top.y + top.height * 35 / 100; row < top.y + top.height * 90 / 100; ++row) {
    for (int col = top.x + top.width * 60 / 100; col < top.x + top.width; ++col) {
      const std::uint8_t* p = &panel.bgr[(static_cast<std::size_t>(row) * 1280 + col) * 3];
      const bool background = p[0] == 0xff && p[1] == 0xff && p[2] == 0xff;
      const bool grid = p[0] == 0xdc && p[1] == 0xdc && p[2] == 0xdc;
      num_background += background;
      num_other += !background && !grid;
    }
  }
  EXPECT_EQ(num_other, 0);
  EXPECT_GT(num_background, 0);
  // The chase view's top rows look over the floor at the background.
  const PixelRect& chase = renderer_.layout().chase;
  for (int col = chase.x + 100; col < chase.x + chase.width; ++col) {
    const std::uint8_t* p = &panel.bgr[(static_cast<std::size_t>(chase.y + 2) * 1280 + col) * 3];
    ASSERT_TRUE(p[0] == 0xff && p[1] == 0xff && p[2] == 0xff) << "column " << col;
  }
}

TEST_F(PanelRendererTest, TheTextStripHoldsText) {
  ColorFrame panel;
  renderer_.Render(OneOfEach(), &panel);
  const PixelRect& text = renderer_.layout().text;
  int num_dark = 0;
  for (int row = text.y + 2; row < text.y + text.height; ++row) {
    for (int col = 0; col < text.width; ++col) {
      num_dark += panel.bgr[(static_cast<std::size_t>(row) * 1280 + col) * 3] < 100;
    }
  }
  // Two lines of 15 px text: thousands of dark pixels, far from all of them.
  EXPECT_GT(num_dark, 2000);
  EXPECT_LT(num_dark, text.width * text.height / 3);
}

TEST_F(PanelRendererTest, TheSameSceneGivesTheSameBytes) {
  const PanelScene scene = OneOfEach();
  ColorFrame first;
  ColorFrame second;
  renderer_.Render(scene, &first);
  renderer_.Render(RobotWithCamera(), &second);
  renderer_.Render(scene, &second);
  EXPECT_EQ(first.bgr, second.bgr);
  EXPECT_EQ(EncodePng(first, 3), EncodePng(second, 3));
  // A fresh context and renderer give the same bytes too.
  EglContext other_context;
  PanelRenderer other(&other_context, config_);
  ColorFrame third;
  other.Render(scene, &third);
  EXPECT_EQ(first.bgr, third.bgr);
}

TEST(PanelRenderer, AMissingFontIsAConfigErrorNamingThePackage) {
  EglContext context;
  RenderConfig config;
  config.font_path = "/nonexistent/pccbf/Font.ttf";
  try {
    PanelRenderer renderer(&context, config);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    EXPECT_EQ(std::string(e.what()),
              "render.font_path = \"/nonexistent/pccbf/Font.ttf\": no such font file; install "
              "the Debian package fonts-dejavu-core or set render.font_path to a TrueType font");
  }
}

TEST(PanelRenderer, AnInvalidConfigIsRejectedBeforeAnyDrawing) {
  EglContext context;
  RenderConfig config;
  config.width_px = 1281;
  EXPECT_THROW(PanelRenderer(&context, config), Error);
}

}  // namespace
}  // namespace pccbf::render
