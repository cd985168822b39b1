#include "samples/top_view.hpp"

#include <gtest/gtest.h>

#include "samples/builtin_scenarios.hpp"

namespace pccbf::samples {
namespace {

// The pixel's colour (B, G, R) at world point p, for a view made with the default config.
struct Pixel {
  int b = 0, g = 0, r = 0;
};

TEST(TopView, DrawsObstaclesAndPathsWhereTheyAre) {
  // The comparison world with one straight path along y = -1.5: the path's colour is found
  // under it, the cylinder's at (5, 0), and the image spans start to goal at 60 px/m.
  const Scene scene(LoadBuiltinScenario("comparison"));
  TopViewPaths group;
  group.label = "straight";
  group.color = {10, 200, 30};
  group.paths_m = {{{0.0, -1.5}, {14.0, -1.5}}};
  const TopViewConfig config;
  const ColorFrame image = DrawTopView(scene, {group}, config);
  ASSERT_GT(image.width_px, static_cast<int>(15.0 * config.pixels_per_m));
  ASSERT_EQ(image.bgr.size(), static_cast<std::size_t>(image.width_px) * image.height_px * 3);
  // The view's left edge is the start minus the margin; its top the first box's top plus the
  // margin, below the legend (28 px per group plus 16).
  const double left_m = 0.0 - config.margin_m;
  const double top_m = 2.56 + config.margin_m;
  const auto at = [&](double x, double y) {
    const int u = static_cast<int>(std::lround((x - left_m) * config.pixels_per_m));
    const int v = static_cast<int>(std::lround((top_m - y) * config.pixels_per_m)) + 44;
    const std::size_t i = 3 * (static_cast<std::size_t>(v) * image.width_px + u);
    return Pixel{image.bgr[i], image.bgr[i + 1], image.bgr[i + 2]};
  };
  const Pixel path = at(7.0, -1.5);
  EXPECT_EQ(path.r, 10);
  EXPECT_EQ(path.g, 200);
  EXPECT_EQ(path.b, 30);
  const Pixel cylinder = at(5.0, 0.0);  // render's default cylinder colour (90, 120, 160).
  EXPECT_EQ(cylinder.r, 90);
  EXPECT_EQ(cylinder.b, 160);
  const Pixel free = at(11.0, 1.0);
  EXPECT_GT(free.r, 200);
}

}  // namespace
}  // namespace pccbf::samples
