#include "analysis/replay_run.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <utility>

#include "analysis/replay_session.hpp"
#include "analysis/report_html.hpp"
#include "analysis/report_json.hpp"
#include "analysis/results_bag.hpp"
#include "common/error.hpp"
#include "replay/bag_reader.hpp"
#include "replay/decode_ground_truth.hpp"

namespace pccbf::analysis {
namespace {

// The run's metrics from its tick records, with the ground truth's contacts in the window.
RunMetrics MetricsOf(const std::vector<TickRecord>& records, const replay::GroundTruth* truth,
                     const ReplaySummary& summary, const Parameters& parameters) {
  std::vector<PathSample> path;
  for (const TickRecord& r : records) {
    if (!r.has_pose) continue;
    path.push_back({r.time_ns, r.position_m, ClearanceOf(r, ClearanceSource::kGroundTruth)});
  }
  int contacts = 0;
  if (truth != nullptr) {
    for (const replay::CollisionTruth& c : truth->collisions()) {
      contacts += c.stamp_ns >= summary.window_begin_ns && c.stamp_ns <= summary.window_end_ns;
    }
  }
  return ComputeRunMetrics(path, truth != nullptr, contacts,
                           Eigen::Vector2d(parameters.mpc.goal_x_m, parameters.mpc.goal_y_m), parameters.report);
}

}  // namespace

ReplaySummary RunReplay(const ReplayRequest& request, const Parameters& parameters, const ReplayHooks& hooks) {
  const bool pictures = request.write_frames || request.write_video;
  const bool report = request.run_stages && !request.out_dir.empty();
  PCCBF_THROW_UNLESS(!(pictures || request.write_results_bag) || report, kConfig,
                     "frames, video and results.bag need the pipeline's stages and an output folder (not --no-stages)");
  replay::BagReader bag(request.bag_path);
  // The ground truth is read whole beforehand: a tick's pedestrian pose is interpolated
  // between the samples around it.
  std::optional<replay::GroundTruth> truth;
  if (request.run_stages && replay::HasGroundTruth(bag.topics())) truth = replay::LoadGroundTruth(request.bag_path);
  // Each tick is recorded for the report and drawn before the caller's hook sees it; the
  // panel recorder is made once the session has created the output folder.
  std::unique_ptr<PanelRecorder> recorder;
  std::unique_ptr<ResultsBagWriter> results;
  TickRecorder records(parameters);
  ReplayHooks run_hooks = hooks;
  run_hooks.planner_draws_color = hooks.planner_draws_color || pictures;
  run_hooks.planner = [&recorder, &results, &records, &hooks](const PlannerTick& tick) {
    records.Record(tick);
    if (recorder) recorder->Record(tick);
    if (results) results->Write(tick);
    if (hooks.planner) hooks.planner(tick);
  };
  ReplaySession session(
      request, SessionBag{request.bag_path, bag.topics(), bag.begin_ns(), bag.end_ns(), truth ? &*truth : nullptr},
      parameters, run_hooks);
  if (pictures) {
    recorder = std::make_unique<PanelRecorder>(
        parameters, PanelRecording{request.out_dir, request.write_frames, request.write_video, request.video_speed});
  }
  if (request.write_results_bag) {
    results = std::make_unique<ResultsBagWriter>((std::filesystem::path(request.out_dir) / "results.bag").string());
  }
  // Latched topics are read from the start of the bag; the scheduler holds them back.
  auto source = bag.Messages(session.topics(), 0, session.read_end_ns(), request.read_ahead, session.preparer());
  replay::RawMessage message;
  while (source->Next(&message)) session.Push(std::move(message));
  ReplaySummary summary = session.Finish(bag.damage());
  if (recorder) summary.pictures = recorder->Finish();
  if (results) {
    results->Close();
    summary.results_bag_path = (std::filesystem::path(request.out_dir) / "results.bag").string();
  }
  summary.events = FindNearCollisions(records.records(), parameters.report);
  summary.metrics = MetricsOf(records.records(), truth ? &*truth : nullptr, summary, parameters);
  if (report) {
    summary.report_path = (std::filesystem::path(request.out_dir) / "report.json").string();
    WriteReportJson(summary.report_path, request.bag_path, summary, records.records(), summary.events);
    summary.report_html_path = (std::filesystem::path(request.out_dir) / "report.html").string();
    WriteReportHtml(summary.report_html_path, request.bag_path, summary, records.records(), summary.events);
  }
  return summary;
}

}  // namespace pccbf::analysis
