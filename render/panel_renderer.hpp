#pragma once

/// @file
/// The composed panel of one planner tick (issue 12, DESIGN.md §5): a 3-D chase view, a
/// top-down orthographic view, the camera view and a text strip, in one BGR8 image of
/// render.width_px x render.height_px (layout in render_config.hpp and panel_layout.hpp).
///
/// - Chase view (OpenGL 3.3 core on an EglContext): behind and above the robot, looking
///   ahead. The static voxel map as cubes coloured by height; the current dynamic points; the
///   predicted dynamic clouds P_dyn,k fading with k; static risk points blue and dynamic risk
///   points purple; the optimised trajectory green and the previous tick's grey; the robot's
///   footprint with its heading and the delta_s and delta_d circles; tracked boxes with
///   velocity arrows (1 s of motion) and track ids; the goal; a floor grid.
/// - Top view: the same seen from above (orthographic, world-aligned, centred on the robot;
///   panel_layout.hpp gives the exact mapping), with the metric grid (render.grid_step_m),
///   a scale bar and a legend. Map cubes are drawn first; everything else is painted on top
///   of them, so no risk point hides under a wall.
/// - Camera view: the colour frame (letterboxed), the 2-D person boxes, and the trajectory
///   and risk points on the floor projected through the camera model.
/// - Text strip: bag time, tick, clearance to the nearest static and dynamic point, solver
///   status, iterations, solve time, fallback, the replayed command and, when recorded, the
///   field command. Text is rendered by FreeType (OpenCV's freetype module) from
///   render.font_path.
///
/// Determinism: the same scene and config give the same pixels on the same Mesa (llvmpipe
/// renders the same bytes on every run; no multisampling, no blending in the 3-D views).
///
/// Usage:
/// @code
///   render::EglContext context;
///   render::PanelRenderer panels(&context, config.render);   // throws if the font is missing
///   render::PanelScene scene = ...;                           // from the tick's outputs
///   ColorFrame panel;
///   panels.Render(scene, &panel);
///   render::WritePng("frames/000042.png", panel, config.render.png_compression);
/// @endcode

#include <memory>

#include "pipeline/inputs.hpp"
#include "render/panel_layout.hpp"
#include "render/panel_scene.hpp"
#include "render/render_config.hpp"

namespace pccbf::render {

class EglContext;

/// Draws panels. Holds a shader program and buffers in `context` (not owned; it must outlive
/// the renderer) and the loaded font. Move-only; not thread-safe (one context, one thread).
class PanelRenderer {
 public:
  /// @throws pccbf::Error (kConfig) if the config fails its ranges or Validate(), or when
  ///   render.font_path is missing or not a font FreeType can load (the message names the
  ///   Debian package fonts-dejavu-core).
  PanelRenderer(EglContext* context, RenderConfig config);
  ~PanelRenderer();
  PanelRenderer(PanelRenderer&&) noexcept;
  PanelRenderer& operator=(PanelRenderer&&) noexcept;
  PanelRenderer(const PanelRenderer&) = delete;
  PanelRenderer& operator=(const PanelRenderer&) = delete;

  /// Renders one panel. `panel`'s width_px, height_px and bgr are overwritten (row 0 at the
  /// top); its stamp_ns is set to scene.bag_time_ns and frame_id is left as it is.
  void Render(const PanelScene& scene, ColorFrame* panel);

  const RenderConfig& config() const;
  const PanelLayout& layout() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::render
