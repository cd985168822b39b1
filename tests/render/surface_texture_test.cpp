#include "render/surface_texture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "render/egl_context.hpp"
#include "render/mesh.hpp"
#include "render/scene_renderer.hpp"

namespace pccbf::render {
namespace {

using Pattern = SurfaceTexture::Pattern;

TEST(SurfaceTexture, NamesRoundTrip) {
  for (const Pattern pattern :
       {Pattern::kPlain, Pattern::kNoise, Pattern::kWood, Pattern::kFabric, Pattern::kChecker}) {
    Pattern parsed = Pattern::kPlain;
    ASSERT_TRUE(ParseTexturePattern(TexturePatternName(pattern), &parsed));
    EXPECT_EQ(parsed, pattern);
  }
  Pattern unchanged = Pattern::kWood;
  EXPECT_FALSE(ParseTexturePattern("marble", &unchanged));
  EXPECT_EQ(unchanged, Pattern::kWood);
}

TEST(SurfaceTexture, OffsetFollowsTheSeedAndStaysInRange) {
  std::set<float> seen;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const std::array<float, 3> offset = TextureOffset(seed);
    EXPECT_EQ(offset, TextureOffset(seed));
    for (const float value : offset) {
      EXPECT_GE(value, 0.0f);
      EXPECT_LT(value, 256.0f);
      seen.insert(value);
    }
  }
  EXPECT_EQ(seen.size(), 150u);  // No two coordinates alike.
}

// A 4 m square plane 1 m below a 97 x 83 camera, looking straight down, fills its view.
class TexturedPlaneTest : public ::testing::Test {
 protected:
  // The grey levels of the green channel of the rendered plane.
  std::vector<int> Render(const SurfaceTexture& texture) {
    Mesh plane = MakePlane(4.0, 4.0, ColorRgb{150, 150, 150});
    plane.texture = texture;
    CameraIntrinsics k;
    k.width_px = 97;
    k.height_px = 83;
    k.fx_px = 80.0;
    k.fy_px = 80.0;
    k.cx_px = 48.0;
    k.cy_px = 41.0;
    // The camera looks down -z_W at the plane in z = 0 from 1 m above it.
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    X_WC.translation() = Eigen::Vector3d(0.3, -0.2, 1.0);
    SceneRendererConfig config;
    config.to_light_W = Eigen::Vector3d(0.0, 0.0, 1.0);
    SceneRenderer renderer(&context_, config);
    ColorFrame color;
    renderer.Render(k, X_WC, {{&plane, Eigen::Isometry3d::Identity()}}, nullptr, &color);
    std::vector<int> green;
    for (std::size_t i = 1; i < color.bgr.size(); i += 3) green.push_back(color.bgr[i]);
    return green;
  }

  static double StdDev(const std::vector<int>& values) {
    double sum = 0.0;
    double sum_sq = 0.0;
    for (const int v : values) {
      sum += v;
      sum_sq += static_cast<double>(v) * v;
    }
    const double mean = sum / values.size();
    return std::sqrt(sum_sq / values.size() - mean * mean);
  }

  EglContext context_;
};

TEST_F(TexturedPlaneTest, PlainIsFlatAndEveryPatternHasContrast) {
  // Lit head-on (ambient + full Lambert): plain is the colour itself everywhere.
  const std::vector<int> plain = Render(SurfaceTexture{});
  EXPECT_EQ(std::set<int>(plain.begin(), plain.end()), std::set<int>{150});
  for (const Pattern pattern : {Pattern::kNoise, Pattern::kWood, Pattern::kFabric, Pattern::kChecker}) {
    EXPECT_GT(StdDev(Render(SurfaceTexture{pattern, 0.1, 4})), 10.0) << TexturePatternName(pattern);
  }
  // A checker of 0.3 m cubes shows its two levels, 0.45 and 1.25 of the colour (clamped).
  const std::vector<int> checker = Render(SurfaceTexture{Pattern::kChecker, 0.3, 0});
  EXPECT_EQ(std::set<int>(checker.begin(), checker.end()), (std::set<int>{68, 188}));
}

TEST_F(TexturedPlaneTest, TheSeedPicksTheLookAndRepeatsIt) {
  const std::vector<int> a = Render(SurfaceTexture{Pattern::kNoise, 0.1, 7});
  EXPECT_EQ(Render(SurfaceTexture{Pattern::kNoise, 0.1, 7}), a);
  EXPECT_NE(Render(SurfaceTexture{Pattern::kNoise, 0.1, 8}), a);
}

}  // namespace
}  // namespace pccbf::render
