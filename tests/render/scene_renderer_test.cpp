#include "render/scene_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "render/egl_context.hpp"
#include "render/mesh.hpp"

namespace pccbf::render {
namespace {

// An atypical camera: odd size, fx != fy, principal point off centre by fractions of a pixel.
CameraIntrinsics OddCamera() {
  CameraIntrinsics k;
  k.width_px = 161;
  k.height_px = 97;
  k.fx_px = 120.0;
  k.fy_px = 110.0;
  k.cx_px = 77.3;
  k.cy_px = 45.6;
  return k;
}

// A camera pose that is neither identity nor axis-aligned.
Eigen::Isometry3d SomeCameraPose() {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  X_WC.translation() = Eigen::Vector3d(1.5, -2.0, 0.8);
  return X_WC;
}

// A rectangle facing the camera at depth z_m whose image spans the fractional pinhole
// coordinates u in [u0, u1], v in [v0, v1]: its size and its pose in W for the camera pose X_WC.
struct FrontRect {
  Eigen::Vector2d size_m;
  Eigen::Isometry3d X_WM;
};

FrontRect MakeFrontRect(const CameraIntrinsics& k, const Eigen::Isometry3d& X_WC, double z_m,
                        double u0, double u1, double v0, double v1) {
  const double x0 = (u0 - k.cx_px) * z_m / k.fx_px;
  const double x1 = (u1 - k.cx_px) * z_m / k.fx_px;
  const double y0 = (v0 - k.cy_px) * z_m / k.fy_px;
  const double y1 = (v1 - k.cy_px) * z_m / k.fy_px;
  // The plane's normal +z_M must face the camera (-z_C): a half turn about x.
  Eigen::Isometry3d X_CM = Eigen::Isometry3d::Identity();
  X_CM.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_CM.translation() = Eigen::Vector3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), z_m);
  return {Eigen::Vector2d(x1 - x0, y1 - y0), X_WC * X_CM};
}

class SceneRendererTest : public ::testing::Test {
 protected:
  EglContext context_;
};

TEST_F(SceneRendererTest, FrontoParallelWallHasItsDepthExactlyWhereItCoversPixelCentres) {
  const CameraIntrinsics k = OddCamera();
  const Eigen::Isometry3d X_WC = SomeCameraPose();
  // Edges between pixel centres: columns 21..60 and rows 11..40 have their centres inside.
  const FrontRect rect = MakeFrontRect(k, X_WC, 2.37, 20.3, 60.7, 10.2, 40.8);
  const Mesh wall = MakePlane(rect.size_m.x(), rect.size_m.y(), {40, 160, 90});
  const MeshInstance instance{&wall, rect.X_WM};

  SceneRenderer renderer(&context_, SceneRendererConfig{});
  DepthFrame depth;
  ColorFrame color;
  renderer.Render(k, X_WC, {instance}, &depth, &color);
  ASSERT_EQ(depth.width_px, 161);
  ASSERT_EQ(depth.height_px, 97);
  ASSERT_EQ(depth.depth_m.size(), 161u * 97u);
  ASSERT_EQ(color.bgr.size(), 161u * 97u * 3u);
  int covered = 0;
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      const bool inside = u >= 21 && u <= 60 && v >= 11 && v <= 40;
      const float z = depth.at(u, v);
      if (inside) {
        ++covered;
        EXPECT_NEAR(z, 2.37, 1e-4) << "pixel " << u << "," << v;
      } else {
        EXPECT_TRUE(std::isnan(z)) << "pixel " << u << "," << v << " holds " << z;
      }
      const std::uint8_t* bgr = &color.bgr[(static_cast<std::size_t>(v) * k.width_px + u) * 3];
      const ColorRgb empty = SceneRendererConfig{}.background;
      const bool background = bgr[0] == empty.b && bgr[1] == empty.g && bgr[2] == empty.r;
      EXPECT_EQ(background, !inside) << "pixel " << u << "," << v;
    }
  }
  EXPECT_EQ(covered, 40 * 30);
}

TEST_F(SceneRendererTest, BoxInFrontOfARobotCameraLandsOnItsPinholePixels) {
  // The camera looks along +x of W like a robot's: z_C = x_W, x_C = -y_W, y_C = -z_W.
  CameraIntrinsics k = OddCamera();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 0, 0, 1,  //
      -1, 0, 0,              //
      0, -1, 0;
  X_WC.translation() = Eigen::Vector3d(0.0, 0.0, 0.5);
  // A 1 m cube centred 3 m ahead, 0.2 m to the left: its front face is at z_C = 2.5 and spans
  // x_C in [-0.7, 0.3], y_C in [-0.5, 0.5] (it sits on z_W in [0, 1]).
  const Mesh cube = MakeBox({1.0, 1.0, 1.0}, {250, 20, 10});
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  X_WM.translation() = Eigen::Vector3d(3.0, 0.2, 0.5);
  SceneRendererConfig config;
  config.to_light_W = Eigen::Vector3d(-1.0, 0.0, 0.0);  // Lights the front face fully.
  SceneRenderer renderer(&context_, config);
  DepthFrame depth;
  ColorFrame color;
  renderer.Render(k, X_WC, {{&cube, X_WM}}, &depth, &color);

  const double u_left = k.fx_px * -0.7 / 2.5 + k.cx_px;   // 43.7
  const double u_right = k.fx_px * 0.3 / 2.5 + k.cx_px;   // 91.7
  const double v_top = k.fy_px * -0.5 / 2.5 + k.cy_px;    // 23.6
  const double v_bottom = k.fy_px * 0.5 / 2.5 + k.cy_px;  // 67.6
  const int v_mid = 45;
  const int u_mid = 67;
  EXPECT_TRUE(std::isnan(depth.at(static_cast<int>(std::floor(u_left)), v_mid)));
  EXPECT_NEAR(depth.at(static_cast<int>(std::ceil(u_left)), v_mid), 2.5, 1e-4);
  EXPECT_NEAR(depth.at(static_cast<int>(std::floor(u_right)), v_mid), 2.5, 1e-4);
  EXPECT_TRUE(std::isnan(depth.at(static_cast<int>(std::ceil(u_right)), v_mid)));
  EXPECT_TRUE(std::isnan(depth.at(u_mid, static_cast<int>(std::floor(v_top)))));
  EXPECT_NEAR(depth.at(u_mid, static_cast<int>(std::ceil(v_top))), 2.5, 1e-4);
  EXPECT_NEAR(depth.at(u_mid, static_cast<int>(std::floor(v_bottom))), 2.5, 1e-4);
  EXPECT_TRUE(std::isnan(depth.at(u_mid, static_cast<int>(std::ceil(v_bottom)))));
  // Fully lit front face: the mesh colour itself, as B, G, R.
  const std::uint8_t* bgr = &color.bgr[(static_cast<std::size_t>(v_mid) * k.width_px + u_mid) * 3];
  EXPECT_NEAR(bgr[0], 10, 1);
  EXPECT_NEAR(bgr[1], 20, 1);
  EXPECT_NEAR(bgr[2], 250, 1);
}

TEST_F(SceneRendererTest, SmallMarkerAtAPointLandsOnThePixelItProjectsTo) {
  const CameraIntrinsics k = OddCamera();
  const Eigen::Isometry3d X_WC = SomeCameraPose();
  // p_C chosen to project to the pixel centre (120, 70): u = fx x / z + cx, v = fy y / z + cy.
  const double z = 3.1;
  const Eigen::Vector3d p_C((120.0 - k.cx_px) * z / k.fx_px, (70.0 - k.cy_px) * z / k.fy_px, z);
  // A cube of 0.02 m spans about 0.8 px at 3.1 m: only the centre pixel is covered.
  const Mesh marker = MakeBox({0.02, 0.02, 0.02}, {255, 255, 255});
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  X_WM.translation() = X_WC * p_C;
  SceneRenderer renderer(&context_, SceneRendererConfig{});
  DepthFrame depth;
  renderer.Render(k, X_WC, {{&marker, X_WM}}, &depth, nullptr);
  int hits = 0;
  for (float value : depth.depth_m) hits += std::isnan(value) ? 0 : 1;
  EXPECT_EQ(hits, 1);
  // The cube is not aligned with C: its nearest point is up to half its diagonal (0.0173 m)
  // closer than its centre.
  EXPECT_LE(depth.at(120, 70), z);
  EXPECT_GE(depth.at(120, 70), z - 0.0174);
}

TEST_F(SceneRendererTest, SurfacesBeyondTheFarPlaneAreNaN) {
  const CameraIntrinsics k = OddCamera();
  SceneRendererConfig config;
  config.far_m = 5.0;
  SceneRenderer renderer(&context_, config);
  const Mesh big = MakePlane(100.0, 100.0, {});
  const Eigen::Isometry3d X_WC = SomeCameraPose();
  const MeshInstance far_wall{&big, MakeFrontRect(k, X_WC, 6.0, 0.0, 1.0, 0.0, 1.0).X_WM};
  DepthFrame depth;
  renderer.Render(k, X_WC, {far_wall}, &depth, nullptr);
  for (float value : depth.depth_m) ASSERT_TRUE(std::isnan(value));
  // The same wall at 4.99 m is inside and covers the whole image.
  const MeshInstance near_wall{&big, MakeFrontRect(k, X_WC, 4.99, 0.0, 1.0, 0.0, 1.0).X_WM};
  renderer.Render(k, X_WC, {near_wall}, &depth, nullptr);
  for (float value : depth.depth_m) ASSERT_NEAR(value, 4.99, 1e-3);
}

TEST_F(SceneRendererTest, ProjectionMatrixMapsNearAndFarToTheDepthRange) {
  const CameraIntrinsics k = OddCamera();
  const Eigen::Matrix4d p = PinholeProjectionMatrix(k, 0.1, 20.0);
  // A point on the optical axis at z_C = near (p_E = (0, 0, -near)) lands at NDC depth -1 and
  // at the far plane at +1; the principal point maps to window x = cx + 0.5.
  const Eigen::Vector4d at_near = p * Eigen::Vector4d(0.0, 0.0, -0.1, 1.0);
  const Eigen::Vector4d at_far = p * Eigen::Vector4d(0.0, 0.0, -20.0, 1.0);
  EXPECT_NEAR(at_near.z() / at_near.w(), -1.0, 1e-12);
  EXPECT_NEAR(at_far.z() / at_far.w(), 1.0, 1e-12);
  const double window_x = (at_near.x() / at_near.w() + 1.0) * 0.5 * k.width_px;
  const double window_y = (at_near.y() / at_near.w() + 1.0) * 0.5 * k.height_px;
  EXPECT_NEAR(window_x, k.cx_px + 0.5, 1e-9);
  EXPECT_NEAR(window_y, k.height_px - k.cy_px - 0.5, 1e-9);
}

TEST_F(SceneRendererTest, RejectsBadConfigAndIntrinsicsByName) {
  SceneRendererConfig config;
  config.far_m = 0.01;
  try {
    SceneRenderer renderer(&context_, config);
    FAIL() << "far_m < near_m was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "invalid parameters: renderer.far_m = 0.01 must be > renderer.near_m = 0.05 (the "
              "clip planes must leave a range)");
  }
  config = SceneRendererConfig{};
  config.ambient = 1.5;
  try {
    config.Validate();
    FAIL() << "ambient 1.5 was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "invalid parameter: renderer.ambient = 1.5 is out of range [0, 1]");
  }
  SceneRenderer renderer(&context_, SceneRendererConfig{});
  CameraIntrinsics k = OddCamera();
  k.fx_px = 0.0;
  DepthFrame depth;
  EXPECT_THROW(renderer.Render(k, Eigen::Isometry3d::Identity(), {}, &depth, nullptr), Error);
}

}  // namespace
}  // namespace pccbf::render
