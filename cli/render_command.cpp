// `pccbf render BAG --at T --out pic.png [--view chase|top|camera|panel]`:
// replays the bag up to bag time T (s after its first message) and draws the
// last planner tick at or before T (analysis/render_tick.hpp), for pasting into
// a bug report. The PNG is the frame `pccbf replay
// --frames` writes for that tick, or one view of it.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "analysis/render_tick.hpp"
#include "cli/commands.hpp"
#include "cli/option_checks.hpp"
#include "cli/parameter_options.hpp"
#include "cli/progress.hpp"
#include "cli/topic_options.hpp"
#include "common/output_paths.hpp"
#include "replay/bag_file.hpp"
#include "replay/decode_result.hpp"

namespace pccbf::cli {
namespace {

struct RenderOptions {
  analysis::RenderTickRequest request;
  analysis::ParameterRequest parameters;
  std::string view = "panel";
  std::string timing;
  bool quiet = false;
};

void Run(RenderOptions& options) {
  if (!options.timing.empty()) options.parameters.sets.push_back("scheduler.timing=" + options.timing);
  const analysis::ResolvedParameters parameters = analysis::ResolveParameters(options.parameters);
  replay::RequireReadableBag(options.request.replay.bag_path);
  CheckOutputFile("--out", options.request.out_path);
  options.request.view = render::ParsePanelView(options.view);
  analysis::ReplayHooks hooks;
  const bool quiet = options.quiet;
  hooks.log = [quiet](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "render: %s\n", line.c_str());
  };
  const analysis::RenderTickResult result = WithBagProgress("render", quiet, [&](auto progress) {
    hooks.progress = progress;
    return analysis::RenderTickAt(options.request, parameters.values(), hooks);
  });
  if (!quiet) {
    std::fprintf(stderr,
                 "render: wrote %s (%s, %dx%d px) of planner tick %llu at bag "
                 "time %s s\n",
                 options.request.out_path.c_str(), options.view.c_str(), result.width_px, result.height_px,
                 static_cast<unsigned long long>(result.tick), replay::FormatTimeS(result.tick_time_ns).c_str());
  }
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* command = app.add_subcommand("render", "Draw the planner tick at a bag time into a PNG");
  command->add_option("bag", options->request.replay.bag_path, "The ROS 1 bag to replay")->required();
  command->add_option("--at", options->request.at_s, "Bag time to draw, s after the bag's first message")
      ->required()
      ->check(PositiveNumber("seconds"));
  command->add_option("--out", options->request.out_path, "The PNG to write")->required();
  command->add_option("--view", options->view, "What to draw: the whole panel or one view")
      ->check(OneOf({"panel", "chase", "top", "camera"}));
  command
      ->add_option("--start", options->request.replay.start_s,
                   "Start the replay this many s after the bag's first message")
      ->check(NonNegativeNumber("seconds"));
  command->add_option("--timing", options->timing, "Planner ticks: nominal periods or the recorded /cmd_vel times")
      ->check(OneOf({"nominal", "recorded"}));
  AddTopicOptions(*command, &options->request.replay.topic_remaps, &options->request.replay.camera_ns);
  command->add_flag("--quiet", options->quiet, "No progress or summary on stderr");
  AddParameterOptions(*command, &options->parameters);
  command->callback([options]() { Run(*options); });
}

}  // namespace pccbf::cli
