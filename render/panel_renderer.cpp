#include "render/panel_renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "common/error.hpp"
#include "common/params/param_table.hpp"
#include "render/egl_context.hpp"
#include "render/internal/overlays.hpp"
#include "render/internal/text_painter.hpp"
#include "render/internal/view_cameras.hpp"
#include "render/internal/world_drawer.hpp"
#include "render/internal/world_geometry.hpp"

namespace pccbf::render {

struct PanelRenderer::Impl {
  EglContext* context = nullptr;
  RenderConfig config;
  PanelLayout layout;
  std::unique_ptr<internal::TextPainter> text;
  std::unique_ptr<internal::WorldDrawer> drawer;
  internal::WorldGeometry geometry;
  std::vector<std::uint8_t> rows;
  std::vector<internal::PanelLabel> labels;

  ~Impl() {
    if (drawer == nullptr) return;
    context->MakeCurrent();
    drawer.reset();
  }

  // Draws one 3-D view into its rectangle of the framebuffer (GL rows count from the bottom)
  // and collects its track labels. The top view's grid lines are one pixel wide, so that all
  // look alike; the chase view's reach kChaseGridReach_m, beyond which they would alias.
  void DrawWorldView(const PanelScene& scene, const PixelRect& rect, bool top_view) {
    constexpr double kChaseGridReach_m = 12.0;
    const Eigen::Matrix4d view_projection =
        top_view ? internal::TopViewProjection(scene, config, rect)
                 : internal::ChaseViewProjection(scene, config,
                                                 static_cast<double>(rect.width) / rect.height);
    if (top_view) {
      const double m_per_px = config.top_view_width_m / rect.width;
      const double reach = 0.5 * m_per_px * std::max(rect.width, rect.height) + config.grid_step_m;
      internal::BuildGrid(scene, config, reach, m_per_px, &geometry.grid);
    } else {
      internal::BuildGrid(scene, config, kChaseGridReach_m, 0.4 * config.line_width_m,
                          &geometry.grid);
    }
    const std::optional<Eigen::Vector3d> eye_W =
        top_view ? std::nullopt : std::optional<Eigen::Vector3d>(internal::ChaseEye(scene, config));
    drawer->Draw(geometry, view_projection, eye_W, rect.x,
                 config.height_px - rect.y - rect.height, rect.width, rect.height,
                 internal::ParseHexColor(config.background_color));
    for (const internal::WorldLabel& label : geometry.labels) {
      const auto at = internal::ProjectToPanel(view_projection, rect,
                                               top_view ? label.corner_W : label.above_W);
      if (at) labels.push_back({cv::Point2d(at->x(), at->y()), label.text, rect, !top_view});
    }
  }
};

PanelRenderer::PanelRenderer(EglContext* context, RenderConfig config)
    : impl_(std::make_unique<Impl>()) {
  PCCBF_DEMAND(context != nullptr);
  RenderConfig copy = config;
  params::ParamTable table;
  params::TableBuilder(&table).Section(RenderConfig::kSection, &copy);
  table.CheckRanges();
  config.Validate();
  impl_->config = config;
  impl_->layout = ComputePanelLayout(config);
  impl_->text = std::make_unique<internal::TextPainter>(
      config.font_path, "render.font_path", config.font_height_px);
  context->MakeCurrent();
  impl_->drawer = std::make_unique<internal::WorldDrawer>();
  impl_->context = context;
}

PanelRenderer::~PanelRenderer() = default;
PanelRenderer::PanelRenderer(PanelRenderer&&) noexcept = default;
PanelRenderer& PanelRenderer::operator=(PanelRenderer&&) noexcept = default;

const RenderConfig& PanelRenderer::config() const { return impl_->config; }
const PanelLayout& PanelRenderer::layout() const { return impl_->layout; }

void PanelRenderer::Render(const PanelScene& scene, ColorFrame* panel) {
  PCCBF_DEMAND(panel != nullptr);
  Impl& impl = *impl_;
  const RenderConfig& config = impl.config;
  const int width = config.width_px;
  const int height = config.height_px;
  impl.context->BindFramebuffer(width, height);

  internal::BuildWorldGeometry(scene, config, &impl.geometry);
  impl.labels.clear();
  impl.DrawWorldView(scene, impl.layout.chase, false);
  impl.DrawWorldView(scene, impl.layout.top, true);
  glFinish();

  const std::size_t row_bytes = static_cast<std::size_t>(width) * 3;
  impl.rows.resize(row_bytes * height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_BGR, GL_UNSIGNED_BYTE, impl.rows.data());
  panel->width_px = width;
  panel->height_px = height;
  panel->stamp_ns = scene.bag_time_ns;
  panel->bgr.resize(row_bytes * height);
  for (int row = 0; row < height; ++row) {
    std::memcpy(panel->bgr.data() + static_cast<std::size_t>(row) * row_bytes,
                impl.rows.data() + static_cast<std::size_t>(height - 1 - row) * row_bytes,
                row_bytes);
  }

  cv::Mat image(height, width, CV_8UC3, panel->bgr.data());
  internal::DrawCameraView(scene, config, impl.layout, *impl.text, &image);
  internal::DrawTextStrip(scene, config, impl.layout, *impl.text, &image);
  internal::DrawViewDecorations(config, impl.layout, impl.labels, *impl.text, &image);
}

}  // namespace pccbf::render
