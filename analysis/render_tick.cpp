#include "analysis/render_tick.hpp"

#include <optional>
#include <string>

#include "analysis/tick_scene.hpp"
#include "common/error.hpp"
#include "render/egl_context.hpp"
#include "render/panel_renderer.hpp"
#include "render/png_writer.hpp"

namespace pccbf::analysis {

RenderTickResult RenderTickAt(const RenderTickRequest& request, const Parameters& parameters,
                              const ReplayHooks& hooks) {
  PCCBF_THROW_UNLESS(request.at_s > request.replay.start_s, kConfig,
                     "--at " + std::to_string(request.at_s) + " s must be after --start " +
                         std::to_string(request.replay.start_s) + " s");
  ReplayRequest replay = request.replay;
  replay.out_dir.clear();
  replay.run_stages = true;
  replay.write_frames = replay.write_video = replay.write_results_bag = false;
  // One nanosecond more, so that a tick exactly at T is in the window.
  replay.duration_s = request.at_s - request.replay.start_s + 1e-9;

  TickSceneBuilder scenes(parameters);
  std::optional<render::PanelScene> last;
  ReplayHooks run_hooks = hooks;
  run_hooks.planner_draws_color = true;
  run_hooks.planner = [&](const PlannerTick& tick) {
    last = scenes.Build(tick);
    if (hooks.planner) hooks.planner(tick);
  };
  RenderTickResult result;
  result.replay = RunReplay(replay, parameters, run_hooks);
  PCCBF_THROW_UNLESS(last.has_value(), kInput,
                     request.replay.bag_path + ": no planner tick by --at " + std::to_string(request.at_s) +
                         " s; the planner starts with the first depth frame "
                         "once the camera model is known");

  render::EglContext context;
  render::PanelRenderer renderer(&context, parameters.render);
  ColorFrame panel;
  renderer.Render(*last, &panel);
  const ColorFrame picture = render::CutView(panel, renderer.layout(), request.view);
  render::WritePng(request.out_path, picture, parameters.render.png_compression);
  result.tick_time_ns = last->bag_time_ns;
  result.tick = static_cast<std::uint64_t>(last->tick);
  result.width_px = picture.width_px;
  result.height_px = picture.height_px;
  return result;
}

}  // namespace pccbf::analysis
