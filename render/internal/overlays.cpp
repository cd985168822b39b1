#include "render/internal/overlays.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "pipeline/coco_classes.hpp"

namespace pccbf::render::internal {
namespace {

// OpenCV draws with sub-pixel coordinates scaled by 2^kShift; its integer coordinates are
// pixel centres, ours (panel_layout.hpp) put centres at +0.5.
constexpr int kShift = 4;
constexpr double kScale = 1 << kShift;

cv::Point Fixed(const Eigen::Vector2d& c) {
  return {static_cast<int>(std::lround((c.x() - 0.5) * kScale)),
          static_cast<int>(std::lround((c.y() - 0.5) * kScale))};
}

cv::Rect ToCv(const PixelRect& r) { return {r.x, r.y, r.width, r.height}; }

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kDarkGrey(48, 48, 48);

// "-" for NaN, else the value with `digits` decimals and the unit.
std::string Number(double value, int digits, const char* unit) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f %s", digits, value, unit);
  return buffer;
}

std::string CommandText(const pipeline::UnicycleInput& u) {
  return "v " + Number(u.v_mps, 2, "m/s") + "  \u03c9 " + Number(u.omega_radps, 2, "rad/s");
}

// Projects p_W to the colour frame's pixels, or nothing behind the near plane.
struct CameraProjector {
  Eigen::Isometry3d X_KW;
  double fx, fy, cx, cy;
  double near_m = 0.1;

  std::optional<Eigen::Vector2d> operator()(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p_K = X_KW * p_W;
    if (p_K.z() < near_m) return std::nullopt;
    return Eigen::Vector2d(fx * p_K.x() / p_K.z() + cx, fy * p_K.y() / p_K.z() + cy);
  }
};

// The camera's intrinsics scaled from their own image size to the colour frame's.
CameraProjector MakeProjector(const PanelScene& scene) {
  const CameraIntrinsics& k = scene.camera.intrinsics;
  const double sx = static_cast<double>(scene.color.width_px) / k.width_px;
  const double sy = static_cast<double>(scene.color.height_px) / k.height_px;
  CameraProjector p;
  p.X_KW = (scene.X_WB * scene.camera.X_BC).inverse();
  p.fx = sx * k.fx_px;
  p.fy = sy * k.fy_px;
  p.cx = sx * (k.cx_px + 0.5) - 0.5;
  p.cy = sy * (k.cy_px + 0.5) - 0.5;
  return p;
}

void DrawProjectedPath(const std::vector<pipeline::UnicycleState>& states,
                       const CameraProjector& project, const PanelLayout& layout,
                       const PanelScene& scene, const cv::Scalar& color, int thickness,
                       cv::Mat* view) {
  const Eigen::Vector2d origin(layout.camera.x, layout.camera.y);
  const auto to_view = [&](const Eigen::Vector2d& uv) {
    return Fixed(CameraViewPixel(layout, scene.color.width_px, scene.color.height_px, uv) - origin);
  };
  for (std::size_t i = 1; i < states.size(); ++i) {
    Eigen::Vector3d a(states[i - 1].x_m, states[i - 1].y_m, 0.0);
    Eigen::Vector3d b(states[i].x_m, states[i].y_m, 0.0);
    // Clip the segment to the part in front of the near plane.
    const double za = (project.X_KW * a).z() - project.near_m;
    const double zb = (project.X_KW * b).z() - project.near_m;
    if (za < 0.0 && zb < 0.0) continue;
    if (za < 0.0) a = a + (b - a) * (za / (za - zb));
    if (zb < 0.0) b = b + (a - b) * (zb / (zb - za));
    const auto ua = project(a);
    const auto ub = project(b);
    if (!ua || !ub) continue;
    cv::line(*view, to_view(*ua), to_view(*ub), color, thickness, cv::LINE_AA, kShift);
  }
}

}  // namespace

cv::Scalar Bgr(const Rgb& rgb) { return cv::Scalar(rgb[2], rgb[1], rgb[0]); }

void DrawCameraView(const PanelScene& scene, const RenderConfig& config,
                    const PanelLayout& layout, const TextPainter& text, cv::Mat* panel) {
  const PixelRect& rect = layout.camera;
  cv::Mat view = (*panel)(ToCv(rect));
  view.setTo(kDarkGrey);
  const ColorFrame& color = scene.color;
  if (color.width_px <= 0 || color.height_px <= 0 ||
      color.bgr.size() != static_cast<std::size_t>(color.width_px) * color.height_px * 3) {
    text.Put(panel, "no colour frame",
             {rect.x + rect.width / 2 - text.Measure("no colour frame").width / 2,
              rect.y + rect.height / 2},
             cv::Scalar(200, 200, 200));
    return;
  }
  const cv::Mat image(color.height_px, color.width_px, CV_8UC3,
                      const_cast<std::uint8_t*>(color.bgr.data()));
  const Eigen::Vector2d lo = CameraViewPixel(layout, color.width_px, color.height_px, {-0.5, -0.5});
  const Eigen::Vector2d hi = CameraViewPixel(layout, color.width_px, color.height_px,
                                             {color.width_px - 0.5, color.height_px - 0.5});
  const cv::Rect target(static_cast<int>(std::lround(lo.x())), static_cast<int>(std::lround(lo.y())),
                        static_cast<int>(std::lround(hi.x() - lo.x())),
                        static_cast<int>(std::lround(hi.y() - lo.y())));
  cv::Mat scaled = (*panel)(target);
  cv::resize(image, scaled, target.size(), 0, 0, cv::INTER_AREA);

  const Eigen::Vector2d origin(rect.x, rect.y);
  const cv::Scalar box_color = Bgr(ParseHexColor(config.box_color));
  for (const Detection2D& d : scene.detections.boxes) {
    const Eigen::Vector2d a = CameraViewPixel(layout, color.width_px, color.height_px,
                                              {d.x_min_px - 0.5, d.y_min_px - 0.5});
    const Eigen::Vector2d b = CameraViewPixel(
        layout, color.width_px, color.height_px,
        {d.x_min_px + d.width_px - 0.5, d.y_min_px + d.height_px - 0.5});
    cv::rectangle(view, Fixed(a - origin), Fixed(b - origin), box_color, 2, cv::LINE_AA, kShift);
    char label[48];
    std::snprintf(label, sizeof(label), "%s %.2f", pipeline::CocoClassName(d.class_id).c_str(), d.score);
    text.PutBoxed(&view, label,
                  {static_cast<int>(a.x() - origin.x()) + 3, static_cast<int>(a.y() - origin.y()) - 4},
                  kWhite, box_color);
  }

  const CameraIntrinsics& k = scene.camera.intrinsics;
  if (k.width_px <= 0 || k.height_px <= 0 || k.fx_px <= 0.0 || k.fy_px <= 0.0) return;
  const CameraProjector project = MakeProjector(scene);
  DrawProjectedPath(scene.previous_trajectory, project, layout, scene,
                    Bgr(ParseHexColor(config.previous_trajectory_color)), 2, &view);
  DrawProjectedPath(scene.trajectory, project, layout, scene,
                    Bgr(ParseHexColor(config.trajectory_color)), 3, &view);
  const cv::Scalar static_color = Bgr(ParseHexColor(config.static_risk_color));
  const cv::Scalar dynamic_color = Bgr(ParseHexColor(config.dynamic_risk_color));
  for (const pipeline::RiskPoint& p : scene.risk_points) {
    const auto uv = project(Eigen::Vector3d(p.position_m.x(), p.position_m.y(), 0.0));
    if (!uv) continue;
    const Eigen::Vector2d c = CameraViewPixel(layout, color.width_px, color.height_px, *uv);
    cv::circle(view, Fixed(c - origin), 5 << kShift, kWhite, cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(view, Fixed(c - origin), 4 << kShift,
               p.kind == pipeline::RiskKind::kStatic ? static_color : dynamic_color, cv::FILLED,
               cv::LINE_AA, kShift);
  }
}

void DrawTextStrip(const PanelScene& scene, const RenderConfig& config,
                   const PanelLayout& layout, const TextPainter& text, cv::Mat* panel) {
  const PixelRect& rect = layout.text;
  (*panel)(ToCv(rect)).setTo(Bgr(ParseHexColor(config.background_color)));
  cv::line(*panel, {rect.x, rect.y}, {rect.x + rect.width - 1, rect.y}, cv::Scalar(160, 160, 160));
  char time_text[64];
  std::snprintf(time_text, sizeof(time_text), "t %.3f s", static_cast<double>(scene.bag_time_ns) * 1e-9);
  const std::string line1 = std::string(time_text) + "    tick " + std::to_string(scene.tick) +
                            "    nearest static " + Number(scene.nearest_static_m, 2, "m") +
                            "    nearest dynamic " + Number(scene.nearest_dynamic_m, 2, "m");
  std::string line2 = std::string("solver ") + pipeline::SolveStatusName(scene.status) + ", " +
                      std::to_string(scene.iterations) + " it, " +
                      Number(scene.solve_wall_s * 1e3, 1, "ms") + "    fallback " +
                      (scene.fallback_used ? "yes" : "no") + "    command " +
                      CommandText(scene.command);
  if (scene.field_command) line2 += "    field " + CommandText(*scene.field_command);
  const int gap = (rect.height - 2 * text.height_px()) / 3;
  const int x = rect.x + 8;
  text.Put(panel, line1, {x, rect.y + gap + text.height_px()}, kBlack);
  text.Put(panel, line2, {x, rect.y + 2 * (gap + text.height_px())},
           scene.fallback_used ? cv::Scalar(0, 0, 200) : kBlack);
}

void DrawViewDecorations(const RenderConfig& config, const PanelLayout& layout,
                         const std::vector<PanelLabel>& labels, const TextPainter& text,
                         cv::Mat* panel) {
  const cv::Scalar label_box(255, 255, 255);
  for (const PanelLabel& label : labels) {
    const cv::Size size = text.Measure(label.text);
    const PixelRect& r = label.within;
    int x = static_cast<int>(std::lround(label.at.x)) - (label.centred ? size.width / 2 : -4);
    int y = static_cast<int>(std::lround(label.at.y)) - (label.centred ? 0 : 4);
    x = std::clamp(x, r.x + 4, std::max(r.x + 4, r.x + r.width - size.width - 4));
    y = std::clamp(y, r.y + size.height + 4, std::max(r.y + size.height + 4, r.y + r.height - 8));
    text.PutBoxed(panel, label.text, {x, y}, Bgr(ParseHexColor(config.box_color)), label_box);
  }
  const cv::Scalar title_box(235, 235, 235);
  text.PutBoxed(panel, "chase", {layout.chase.x + 8, layout.chase.y + 8 + text.height_px()}, kBlack, title_box);
  text.PutBoxed(panel, "top", {layout.top.x + 8, layout.top.y + 8 + text.height_px()}, kBlack, title_box);
  text.PutBoxed(panel, "camera", {layout.camera.x + 8, layout.camera.y + 8 + text.height_px()}, kWhite, kDarkGrey);

  // Scale bar at the bottom left of the top view.
  const PixelRect& top = layout.top;
  const double px_per_m = top.width / config.top_view_width_m;
  const int length = static_cast<int>(std::lround(config.scale_bar_m * px_per_m));
  const int x0 = top.x + 16;
  const int y0 = top.y + top.height - 16;
  cv::rectangle(*panel, cv::Rect(x0, y0 - 3, length, 4), kBlack, cv::FILLED);
  cv::rectangle(*panel, cv::Rect(x0, y0 - 9, 2, 10), kBlack, cv::FILLED);
  cv::rectangle(*panel, cv::Rect(x0 + length - 2, y0 - 9, 2, 10), kBlack, cv::FILLED);
  char scale[32];
  std::snprintf(scale, sizeof(scale), "%g m", config.scale_bar_m);
  text.Put(panel, scale, {x0 + length + 6, y0}, kBlack);

  // A legend at the top right of the top view.
  const std::pair<const char*, const std::string*> entries[] = {
      {"static risk point", &config.static_risk_color},
      {"dynamic risk point", &config.dynamic_risk_color},
      {"trajectory", &config.trajectory_color},
      {"previous trajectory", &config.previous_trajectory_color},
      {"dynamic points, FTD", &config.dynamic_point_color},
      {"tracks", &config.box_color},
      {"goal", &config.goal_color}};
  int widest = 0;
  for (const auto& entry : entries) widest = std::max(widest, text.Measure(entry.first).width);
  const int row = text.height_px() + 4;
  const int lx = top.x + top.width - widest - 30;
  int ly = top.y + 10;
  cv::rectangle(*panel, cv::Rect(lx - 6, ly - 4, widest + 32, row * 7 + 8), cv::Scalar(245, 245, 245), cv::FILLED);
  for (const auto& [name, color] : entries) {
    cv::rectangle(*panel, cv::Rect(lx, ly + 2, row - 6, row - 6), Bgr(ParseHexColor(*color)), cv::FILLED);
    text.Put(panel, name, {lx + row, ly + text.height_px()}, kBlack);
    ly += row;
  }

  const cv::Scalar separator(160, 160, 160);
  cv::line(*panel, {layout.top.x, 0}, {layout.top.x, layout.top.height - 1}, separator);
  cv::line(*panel, {0, layout.camera.y}, {layout.camera.width - 1, layout.camera.y}, separator);
}

}  // namespace pccbf::render::internal
