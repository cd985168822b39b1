// `pccbf replay BAG --out DIR`: runs the bag through the bag-time scheduler and the pipeline's
// stage timers, writes DIR/timeline.csv and the planner's DIR/ticks.csv, risk_points.csv,
// cbf_rows.csv and solve_times.csv (analysis/ticks_csv.hpp), with --frames DIR/frames/NNNNNN.png
// and with --video DIR/video.mp4 (analysis/panel_recorder.hpp), and prints a summary on stderr
// (with the largest difference from the bag's /cmd_vel when it has one).
//
// A DIR that holds pccbf's outputs of an earlier run is refused unless --force, which removes
// them first (DESIGN.md §5), so that a reused folder never mixes two runs; other files in it
// are left alone.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis/golden.hpp"
#include "analysis/replay_run.hpp"
#include "cli/commands.hpp"
#include "cli/force_option.hpp"
#include "cli/option_checks.hpp"
#include "cli/parameter_options.hpp"
#include "cli/progress.hpp"
#include "cli/topic_options.hpp"
#include "common/error.hpp"
#include "common/output_paths.hpp"
#include "replay/bag_file.hpp"
#include "replay/decode_result.hpp"

namespace pccbf::cli {
namespace {

// Every file and folder a replay writes now or DESIGN.md §5 lists, removed before a new run.
const std::vector<std::string> kReplayOutputs = {"timeline.csv",    "ticks.csv",   "risk_points.csv", "cbf_rows.csv",
                                                 "plans.csv",       "solve_times.csv", "report.html", "report.json",     "frames",
                                                 "video.mp4",       "results.bag"};

struct ReplayOptions {
  analysis::ReplayRequest request;
  std::string save_golden;
  bool update_golden = false;
  analysis::ParameterRequest parameters;
  std::string timing;
  bool quiet = false;
  EarlierRun earlier_run = EarlierRun::kRefuse;
};

void PrintSummary(const analysis::ReplaySummary& summary) {
  const double window_s = 1e-9 * static_cast<double>(summary.window_end_ns - summary.window_begin_ns);
  std::fprintf(stderr, "replay: %s camera topics (%s), %.3f s of bag from %s s, %llu events\n",
               summary.topics.camera.c_str(), summary.topics.prefix.c_str(), window_s,
               replay::FormatTimeS(summary.window_begin_ns).c_str(),
               static_cast<unsigned long long>(summary.schedule.events));
  for (const auto& [topic, counts] : summary.decode) {
    std::string skipped;
    for (const auto& [reason, count] : counts.skipped) {
      skipped += (skipped.empty() ? ", skipped: " : ", ") + std::to_string(count) + " " + reason;
    }
    const auto scheduled = summary.schedule.topics.find(topic);
    std::string gaps;
    if (scheduled != summary.schedule.topics.end() && scheduled->second.gaps > 0) {
      gaps = ", " + std::to_string(scheduled->second.gaps) + " gaps (largest " +
             replay::FormatTimeS(scheduled->second.largest_gap_ns) + " s)";
    }
    std::fprintf(stderr, "  %-11s %-50s %6llu received, %6llu decoded%s%s\n", counts.role.c_str(), topic.c_str(),
                 static_cast<unsigned long long>(counts.received), static_cast<unsigned long long>(counts.decoded),
                 skipped.c_str(), gaps.c_str());
  }
  std::string ticks;
  for (std::size_t i = 0; i < summary.timer_names.size(); ++i) {
    ticks += (i == 0 ? "" : ", ") + summary.timer_names[i] + " " + std::to_string(summary.schedule.timer_ticks[i]);
  }
  std::fprintf(stderr, "  timer ticks: %s\n", ticks.c_str());
  std::fprintf(stderr,
               "  perception: %llu map updates, %llu detection ticks, %llu ticks skipped without a pose, "
               "%llu with the nearest pose too far from the frame's stamp, %llu waiting for the camera model\n",
               static_cast<unsigned long long>(summary.map_updates),
               static_cast<unsigned long long>(summary.perception_ticks),
               static_cast<unsigned long long>(summary.ticks_without_pose),
               static_cast<unsigned long long>(summary.ticks_pose_too_far),
               static_cast<unsigned long long>(summary.ticks_waiting_for_camera));
  std::fprintf(stderr, "  person boxes: %s (%s)\n", pipeline::PersonSourceName(summary.person_source.source),
               summary.person_source.reason.c_str());
  std::fprintf(stderr, "  camera: intrinsics from %s, extrinsic from %s\n",
               summary.intrinsics_from_camera_info ? "camera_info" : "the config",
               summary.extrinsic_from_tf ? "tf" : "the config");
  if (!summary.damage.empty()) {
    std::fprintf(stderr, "  incomplete: %zu unreadable part(s) of the bag; their messages are missing\n",
                 summary.damage.size());
  }
  if (summary.planner_ticks > 0) {
    std::fprintf(stderr, "  planner: %llu ticks, %llu could not plan, %llu fell back\n",
                 static_cast<unsigned long long>(summary.planner_ticks),
                 static_cast<unsigned long long>(summary.planner_ticks_skipped),
                 static_cast<unsigned long long>(summary.planner_fallbacks));
  }
  if (summary.commands_compared > 0) {
    // %.17g: a difference of exactly 0 means bit-identical commands.
    std::fprintf(stderr,
                 "  field record: %llu ticks compared with the recorded /cmd_vel, max difference v %.17g m/s, "
                 "omega %.17g rad/s\n",
                 static_cast<unsigned long long>(summary.commands_compared), summary.max_command_diff_v_mps,
                 summary.max_command_diff_omega_radps);
  }
  std::fprintf(stderr, "  wrote %s\n", summary.timeline_path.c_str());
  if (!summary.ticks_path.empty() && summary.planner_ticks > 0) {
    std::fprintf(stderr, "  wrote %s\n", summary.ticks_path.c_str());
  }
  if (!summary.report_path.empty()) {
    std::fprintf(stderr, "  wrote %s (%zu near-collision event(s))\n", summary.report_path.c_str(),
                 summary.events.size());
  }
  if (!summary.report_html_path.empty()) std::fprintf(stderr, "  wrote %s\n", summary.report_html_path.c_str());
  if (!summary.results_bag_path.empty()) std::fprintf(stderr, "  wrote %s\n", summary.results_bag_path.c_str());
  for (const analysis::NearCollisionEvent& event : summary.events) {
    const double worst_s = 1e-9 * static_cast<double>(event.worst_ns - summary.bag_begin_ns);
    std::fprintf(stderr, "    near-collision at %.2f s: clearance %.3f m (%s) to %s%s%s%s\n", worst_s,
                 event.min_clearance_m, analysis::ClearanceSourceName(event.clearance_source), event.obstacle.c_str(),
                 event.name.empty() ? "" : (" " + event.name).c_str(),
                 event.track_id >= 0 ? (" track #" + std::to_string(event.track_id)).c_str() : "",
                 event.causes.empty() ? "" : ("; likely cause: " + event.causes.front().evidence).c_str());
  }
  const analysis::PanelRecordingSummary& pictures = summary.pictures;
  if (!pictures.frames_dir.empty()) {
    std::fprintf(stderr, "  wrote %s (%llu PNG frames, one per planner tick)\n", pictures.frames_dir.c_str(),
                 static_cast<unsigned long long>(pictures.panels));
  }
  if (!pictures.video_path.empty()) {
    std::fprintf(stderr, "  wrote %s (%llu frames at %g frames/s)\n", pictures.video_path.c_str(),
                 static_cast<unsigned long long>(pictures.panels), pictures.video_rate_hz);
  }
}

void Run(ReplayOptions& options) {
  if (!options.timing.empty()) options.parameters.sets.push_back("scheduler.timing=" + options.timing);
  const analysis::ResolvedParameters parameters = analysis::ResolveParameters(options.parameters);
  replay::RequireReadableBag(options.request.bag_path);
  if (!options.save_golden.empty()) {
    CheckOutputFile("--save-golden", options.save_golden);
    PCCBF_THROW_UNLESS(options.update_golden || !std::filesystem::exists(options.save_golden), kConfig,
                       "--save-golden " + options.save_golden + " exists; pass --update to overwrite the golden");
  }
  PrepareOutputFolder("--out", options.request.out_dir, kReplayOutputs, options.earlier_run);
  auto progress = std::make_shared<ProgressReporter>("replay", 0.0, "s of bag", options.quiet);
  analysis::ReplayHooks hooks;
  hooks.progress = [progress](double done_s, double total_s) {
    progress->SetTotal(total_s);
    progress->Update(done_s);
  };
  const bool quiet = options.quiet;
  hooks.log = [quiet](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "replay: %s\n", line.c_str());
  };
  analysis::GoldenRecord golden;
  golden.bag = std::filesystem::path(options.request.bag_path).filename().string();
  if (!options.save_golden.empty()) {
    hooks.planner = [&golden](const analysis::PlannerTick& tick) {
      golden.ticks.push_back(analysis::GoldenTickOf(tick));
    };
  }
  const analysis::ReplaySummary summary = analysis::RunReplay(options.request, parameters.values(), hooks);
  if (!options.save_golden.empty()) analysis::WriteGolden(options.save_golden, golden, options.update_golden);
  progress->Finish(1e-9 * static_cast<double>(summary.window_end_ns - summary.window_begin_ns));
  if (!options.quiet) PrintSummary(summary);
  if (!options.quiet && !options.save_golden.empty()) {
    std::fprintf(stderr, "  wrote the golden %s (%zu ticks)\n", options.save_golden.c_str(), golden.ticks.size());
  }
}

}  // namespace

void AddReplayCommand(CLI::App& app) {
  auto options = std::make_shared<ReplayOptions>();
  CLI::App* command = app.add_subcommand("replay", "Replay a bag through the bag-time scheduler");
  command->add_option("bag", options->request.bag_path, "The ROS 1 bag to replay")->required();
  command
      ->add_option("--out", options->request.out_dir,
                   "Output folder (created if missing)")
      ->required();
  AddForceOption(*command, &options->earlier_run);
  command->add_option("--start", options->request.start_s, "Start of the window, s after the bag's first message")
      ->check(NonNegativeNumber("seconds"));
  command->add_option("--duration", options->request.duration_s, "Length of the window, s (0: to the end)")
      ->check(NonNegativeNumber("seconds"));
  command->add_option("--timing", options->timing, "Planner ticks: nominal periods or the recorded /cmd_vel times")
      ->check(OneOf({"nominal", "recorded"}));
  AddTopicOptions(*command, &options->request.topic_remaps, &options->request.camera_ns);
  command->add_flag("!--no-stages", options->request.run_stages,
                    "Only read, decode and schedule (timeline.csv); do not run the pipeline's stages");
  command->add_flag("!--no-read-ahead", options->request.read_ahead,
                    "Read the bag on the pipeline's thread, not on a second one (same outputs; for a one-CPU slot)");
  command->add_flag("--frames", options->request.write_frames,
                    "Write DIR/frames/NNNNNN.png, one panel per planner tick");
  command->add_flag("--video", options->request.write_video, "Write DIR/video.mp4 (H.264), one panel per planner tick");
  command
      ->add_option("--video-speed", options->request.video_speed,
                   "Playback speed of video.mp4: 1 real time, 0.5 slow motion")
      ->check(PositiveNumber("times real speed"));
  command->add_flag("--results-bag", options->request.write_results_bag,
                    "Write DIR/results.bag: predicted paths, risk-point and track markers, FTD clouds");
  command->add_option("--save-golden", options->save_golden,
                      "Write the planner's canonical record here, for `pccbf regress`");
  command->add_flag("--update", options->update_golden, "Let --save-golden overwrite an existing golden");
  command->add_flag("--quiet", options->quiet, "No progress or summary on stderr");
  AddParameterOptions(*command, &options->parameters);
  command->callback([options]() { Run(*options); });
}

}  // namespace pccbf::cli
