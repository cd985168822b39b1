#include "render/render_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "common/error.hpp"
#include "render/panel_layout.hpp"

namespace pccbf::render {
namespace {

std::string ErrorOf(const RenderConfig& config) {
  try {
    config.Validate();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kConfig);
    return e.what();
  }
  return "";
}

TEST(RenderConfig, TheDefaultsAreValid) { EXPECT_EQ(ErrorOf(RenderConfig{}), ""); }

TEST(RenderConfig, RejectsOddSizesBadColoursAndAStripThatLeavesNoViews) {
  RenderConfig odd;
  odd.height_px = 721;
  EXPECT_EQ(ErrorOf(odd), "invalid parameter: render.height_px = 721: must be even (yuv420p video)");
  RenderConfig color;
  color.previous_trajectory_color = "grey";
  EXPECT_EQ(ErrorOf(color),
            "invalid parameter: render.previous_trajectory_color = \"grey\": a colour is written #rrggbb");
  RenderConfig strip;
  strip.height_px = 300;
  strip.text_strip_height_px = 240;
  EXPECT_EQ(ErrorOf(strip),
            "invalid parameter: render.text_strip_height_px = 240: must leave at least 64 px of "
            "render.height_px = 300 for the views");
}

TEST(PanelLayout, TheViewsTileTheDefaultPanel) {
  const PanelLayout layout = ComputePanelLayout(RenderConfig{});
  // 720 - 56 = 664 rows of views; the left column is 640 wide and its chase view 332 high.
  EXPECT_EQ(layout.chase.x, 0);
  EXPECT_EQ(layout.chase.width, 640);
  EXPECT_EQ(layout.chase.height, 332);
  EXPECT_EQ(layout.camera.y, 332);
  EXPECT_EQ(layout.camera.height, 332);
  EXPECT_EQ(layout.top.x, 640);
  EXPECT_EQ(layout.top.width, 640);
  EXPECT_EQ(layout.top.height, 664);
  EXPECT_EQ(layout.text.y, 664);
  EXPECT_EQ(layout.text.width, 1280);
  EXPECT_EQ(layout.text.height, 56);
}

TEST(PanelLayout, AnAtypicalLayoutStillTilesThePanel) {
  RenderConfig config;
  config.width_px = 994;
  config.height_px = 538;
  config.text_strip_height_px = 41;
  config.left_column_ratio = 0.37;
  config.chase_height_ratio = 0.61;
  const PanelLayout layout = ComputePanelLayout(config);
  // Every pixel belongs to exactly one part.
  for (int row = 0; row < config.height_px; row += 7) {
    for (int col = 0; col < config.width_px; col += 5) {
      const int n = layout.chase.Contains(col + 0.5, row + 0.5) + layout.camera.Contains(col + 0.5, row + 0.5) +
                    layout.top.Contains(col + 0.5, row + 0.5) + layout.text.Contains(col + 0.5, row + 0.5);
      ASSERT_EQ(n, 1) << col << ", " << row;
    }
  }
  EXPECT_EQ(layout.chase.width, 368);  // round(0.37 * 994) = 367.78
}

}  // namespace
}  // namespace pccbf::render

namespace pccbf::render {
namespace {

// A panel whose every pixel holds its own column and row: (col % 256, row % 256, 7).
ColorFrame NumberedPanel(const PanelLayout& layout) {
  ColorFrame panel;
  panel.width_px = layout.top.x + layout.top.width;
  panel.height_px = layout.text.y + layout.text.height;
  panel.bgr.resize(static_cast<std::size_t>(panel.width_px) * panel.height_px * 3);
  for (int row = 0; row < panel.height_px; ++row) {
    for (int col = 0; col < panel.width_px; ++col) {
      std::uint8_t* p = &panel.bgr[(static_cast<std::size_t>(row) * panel.width_px + col) * 3];
      p[0] = static_cast<std::uint8_t>(col % 256);
      p[1] = static_cast<std::uint8_t>(row % 256);
      p[2] = 7;
    }
  }
  return panel;
}

TEST(PanelView, CutViewCopiesExactlyTheViewsRectangle) {
  const PanelLayout layout = ComputePanelLayout(RenderConfig{});
  const ColorFrame panel = NumberedPanel(layout);
  for (PanelView view : {PanelView::kChase, PanelView::kTop, PanelView::kCamera}) {
    const PixelRect rect = view == PanelView::kChase ? layout.chase : view == PanelView::kTop ? layout.top : layout.camera;
    const ColorFrame cut = CutView(panel, layout, view);
    ASSERT_EQ(cut.width_px, rect.width) << PanelViewName(view);
    ASSERT_EQ(cut.height_px, rect.height) << PanelViewName(view);
    // The last pixel of the cut is the rectangle's bottom-right pixel of the panel.
    const std::size_t last = cut.bgr.size() - 3;
    EXPECT_EQ(cut.bgr[last], (rect.x + rect.width - 1) % 256);
    EXPECT_EQ(cut.bgr[last + 1], (rect.y + rect.height - 1) % 256);
    EXPECT_EQ(cut.bgr[0], rect.x % 256);
    EXPECT_EQ(cut.bgr[1], rect.y % 256);
  }
  EXPECT_EQ(CutView(panel, layout, PanelView::kPanel).bgr, panel.bgr);
}

TEST(PanelView, NamesRoundTripAndAnUnknownNameOrAWrongSizeIsAnError) {
  for (PanelView view : {PanelView::kPanel, PanelView::kChase, PanelView::kTop, PanelView::kCamera}) {
    EXPECT_EQ(ParsePanelView(PanelViewName(view)), view);
  }
  try {
    ParsePanelView("side");
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kConfig);
    EXPECT_NE(std::string(error.what()).find("'side' is not one of chase, top, camera, panel"), std::string::npos);
  }
  ColorFrame small;
  small.width_px = 2;
  small.height_px = 2;
  small.bgr.assign(12, 0);
  EXPECT_THROW(CutView(small, ComputePanelLayout(RenderConfig{}), PanelView::kTop), Error);
}

}  // namespace
}  // namespace pccbf::render
