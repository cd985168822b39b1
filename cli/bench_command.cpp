// `pccbf bench perception BAG [--compare P]... [--profile P]... [--config F]... [--set k=v]...
// [--camera-ns NS] [--json] [--quiet]`: replays a synthetic bag (one `pccbf sample` wrote) once
// per run and compares the perception stages with the bag's /sim/ ground truth
// (analysis/perception_bench.hpp). --profile layers as in every command (later wins); each
// --compare P is a run of its own with P layered over them, and --config and --set apply to
// every run. With no --compare, --profile makes one run; with neither, paper and upstream are
// compared. Prints a table per run with each figure and the goal, met or not, or with
// --json the same as one JSON document. Costs are wall times; everything else is deterministic.

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "analysis/perception_bench.hpp"
#include "cli/commands.hpp"
#include "cli/parameter_options.hpp"
#include "cli/progress.hpp"
#include "cli/scratch_dir.hpp"
#include "cli/topic_options.hpp"
#include "common/error.hpp"
#include "replay/decode_ground_truth.hpp"

namespace pccbf::cli {
namespace {

using json = nlohmann::ordered_json;

struct BenchOptions {
  std::string bag;
  analysis::ParameterRequest request;
  std::vector<std::string> compare;
  std::string camera_ns;
  bool json = false;
  bool quiet = false;
};

json DistributionJson(const analysis::Distribution& d, double scale) {
  return {{"count", d.count}, {"median", scale * d.median}, {"p95", scale * d.p95}, {"max", scale * d.max}};
}

json RecallGroupsJson(const std::vector<analysis::RecallGroup>& groups) {
  json out = json::object();
  for (const analysis::RecallGroup& g : groups) out[g.label] = {{"seen", g.seen}, {"occupied", g.occupied}};
  return out;
}

json ResultJson(const analysis::PerceptionBenchResult& r) {
  json delays = json::array();
  for (const analysis::PedestrianDelay& d : r.delays) {
    delays.push_back({{"name", d.name},
                      {"visible", d.visible},
                      {"tracked", d.tracked},
                      {"first_visible_s", d.first_visible_s},
                      {"first_tracked_s", d.first_tracked_s},
                      {"delay_s", d.delay_s}});
  }
  json false_tracks = json::array();
  for (const analysis::FalseTrack& t : r.false_tracks) {
    false_tracks.push_back({{"track_id", t.track_id},
                            {"first_s", t.first_s},
                            {"last_s", t.last_s},
                            {"first_position_m", {t.first_position_m.x(), t.first_position_m.y()}},
                            {"is_human", t.is_human},
                            {"nearest_solid", t.nearest_solid},
                            {"nearest_solid_m", t.nearest_solid_m}});
  }
  json goals = json::array();
  for (const analysis::BenchGoal& g : analysis::EvaluateGoals(r)) {
    goals.push_back({{"name", g.name}, {"value", g.value}, {"unit", g.unit}, {"goal", g.goal}, {"met", g.met}});
  }
  return {{"label", r.label},
          {"profiles", r.profiles},
          {"sets", r.sets},
          {"replayed_s", r.replayed_s},
          {"perception_ticks", r.perception_ticks},
          {"frame_px", {r.frame_width_px, r.frame_height_px}},
          {"tracking",
           {{"pedestrians", r.num_pedestrians},
            {"alive_frames", r.alive_pedestrian_frames},
            {"visible_frames", r.visible_pedestrian_frames},
            {"matched_frames", r.matched_pedestrian_frames},
            {"position_error_m", DistributionJson(r.position_error_m, 1.0)},
            {"velocity_error_mps", DistributionJson(r.velocity_error_mps, 1.0)},
            {"detection_delay_s", DistributionJson(r.detection_delay_s, 1.0)},
            {"per_pedestrian", delays},
            {"dynamic_tracks", r.num_dynamic_tracks},
            {"false_dynamic_tracks", r.num_false_dynamic_tracks},
            {"false_tracks", false_tracks}}},
          {"static_map",
           {{"footprint_voxels", r.footprint_voxels},
            {"surface_voxels", r.surface_voxels},
            {"surface_voxels_seen", r.surface_voxels_seen},
            {"surface_voxels_occupied", r.surface_voxels_occupied},
            {"recall", r.static_recall},
            {"recall_by_type", RecallGroupsJson(r.recall_by_type)},
            {"recall_by_nearest_view", RecallGroupsJson(r.recall_by_distance)},
            {"recall_by_best_view_angle", RecallGroupsJson(r.recall_by_view_angle)},
            {"recall_by_ticks_seen", RecallGroupsJson(r.recall_by_ticks_seen)},
            {"recall_by_sighting", RecallGroupsJson(r.recall_by_sighting)},
            {"occupied_voxels", r.occupied_voxels},
            {"false_occupied_voxels", r.false_occupied_voxels},
            {"false_occupied_rate", r.false_occupied_rate}}},
          {"wall_time_ms",
           {{"map_update", DistributionJson(r.map_cost_s, 1e3)},
            {"detection", DistributionJson(r.detection_cost_s, 1e3)},
            {"tracking", DistributionJson(r.tracking_cost_s, 1e3)},
            {"classification", DistributionJson(r.classification_cost_s, 1e3)},
            {"total", DistributionJson(r.total_cost_s, 1e3)},
            {"person_detector", DistributionJson(r.person_detector_cost_s, 1e3)},
            {"fastestdet", r.fastestdet}}},
          {"goals", goals}};
}

void PrintDistribution(const char* name, const analysis::Distribution& d, double scale, const char* unit) {
  std::printf("  %-34s median %7.3f  p95 %7.3f  max %7.3f %s  (n %d)\n", name, scale * d.median,
              scale * d.p95, scale * d.max, unit, d.count);
}

void PrintTable(const analysis::PerceptionBenchResult& r) {
  std::printf("profile %s: %.1f s replayed, %llu perception ticks, %dx%d frames\n", r.label.c_str(),
              r.replayed_s, static_cast<unsigned long long>(r.perception_ticks), r.frame_width_px,
              r.frame_height_px);
  std::printf("  pedestrians %d: frames alive %d, visible %d, matched %d\n", r.num_pedestrians,
              r.alive_pedestrian_frames, r.visible_pedestrian_frames, r.matched_pedestrian_frames);
  PrintDistribution("position error", r.position_error_m, 1.0, "m");
  PrintDistribution("velocity error", r.velocity_error_mps, 1.0, "m/s");
  PrintDistribution("first visible -> dynamic", r.detection_delay_s, 1.0, "s");
  for (const analysis::PedestrianDelay& d : r.delays) {
    if (!d.visible) {
      std::printf("    %-12s never visible\n", d.name.c_str());
    } else if (!d.tracked) {
      std::printf("    %-12s visible at %.2f s, never tracked\n", d.name.c_str(), d.first_visible_s);
    } else {
      std::printf("    %-12s visible at %.2f s, tracked at %.2f s: %.2f s\n", d.name.c_str(),
                  d.first_visible_s, d.first_tracked_s, d.delay_s);
    }
  }
  std::printf("  dynamic tracks %d, false %d\n", r.num_dynamic_tracks, r.num_false_dynamic_tracks);
  for (const analysis::FalseTrack& t : r.false_tracks) {
    std::printf("    false track %d: %.2f-%.2f s, from (%.2f, %.2f)%s", t.track_id, t.first_s, t.last_s,
                t.first_position_m.x(), t.first_position_m.y(), t.is_human ? ", a person box" : "");
    if (!t.nearest_solid.empty()) std::printf(", %.2f m from %s", t.nearest_solid_m, t.nearest_solid.c_str());
    std::printf("\n");
  }
  std::printf("  static map (each voxel as last held): %d occupied, %d false (%.2f %%), %d in pedestrian sweeps\n",
              r.occupied_voxels, r.false_occupied_voxels, 100.0 * r.false_occupied_rate, r.footprint_voxels);
  std::printf("  surface voxels %d, seen within range %d, occupied %d: recall %.1f %%\n", r.surface_voxels,
              r.surface_voxels_seen, r.surface_voxels_occupied, 100.0 * r.static_recall);
  auto print_groups = [](const char* title, const std::vector<analysis::RecallGroup>& groups) {
    std::printf("    %s:", title);
    for (const analysis::RecallGroup& g : groups) {
      if (g.seen == 0) continue;
      std::printf("  %s %.0f %% of %d", g.label.c_str(), 100.0 * g.occupied / g.seen, g.seen);
    }
    std::printf("\n");
  };
  print_groups("by type", r.recall_by_type);
  print_groups("by nearest view", r.recall_by_distance);
  print_groups("by best view angle", r.recall_by_view_angle);
  print_groups("by ticks seen", r.recall_by_ticks_seen);
  print_groups("by sighting", r.recall_by_sighting);
  PrintDistribution("map update (wall)", r.map_cost_s, 1e3, "ms");
  PrintDistribution("detection (wall)", r.detection_cost_s, 1e3, "ms");
  PrintDistribution("tracking (wall)", r.tracking_cost_s, 1e3, "ms");
  PrintDistribution("classification (wall)", r.classification_cost_s, 1e3, "ms");
  PrintDistribution("all stages (wall)", r.total_cost_s, 1e3, "ms");
  if (r.fastestdet) PrintDistribution("FastestDet, apart (wall)", r.person_detector_cost_s, 1e3, "ms");
  std::printf("  goals:\n");
  for (const analysis::BenchGoal& g : analysis::EvaluateGoals(r)) {
    std::printf("    %-36s %9.3f %-6s goal %-8s %s\n", g.name.c_str(), g.value, g.unit.c_str(), g.goal.c_str(),
                g.met ? "met" : "NOT MET");
  }
}

void Run(const BenchOptions& options) {
  PCCBF_THROW_UNLESS(!options.bag.empty(), kConfig, "bench perception: give the BAG to replay");
  std::vector<std::string> compare = options.compare;
  if (compare.empty() && options.request.profiles.empty()) compare = {"paper", "upstream"};
  std::vector<analysis::ParameterRequest> runs;
  for (const std::string& profile : compare) {
    runs.push_back(options.request);
    runs.back().profiles.push_back(profile);
  }
  if (runs.empty()) runs.push_back(options.request);
  // Resolve every run's parameters before any work, so a bad key fails at once.
  for (const analysis::ParameterRequest& run : runs) analysis::ResolveParameters(run);
  const replay::GroundTruth truth = replay::LoadGroundTruth(options.bag);
  const ScratchDir scratch;
  analysis::PerceptionBenchOptions bench_options;
  bench_options.camera_ns = options.camera_ns;
  std::vector<analysis::PerceptionBenchResult> results;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::string label;
    for (const std::string& profile : runs[i].profiles) label += (label.empty() ? "" : "+") + profile;
    results.push_back(WithBagProgress("bench " + label, options.quiet, [&](auto progress) {
      return analysis::RunPerceptionBench(options.bag, (scratch.path() / ("run" + std::to_string(i))).string(),
                                          runs[i], truth, bench_options, progress);
    }));
  }
  if (options.json) {
    json runs = json::array();
    for (const analysis::PerceptionBenchResult& r : results) runs.push_back(ResultJson(r));
    const json document = {{"bag", options.bag}, {"runs", runs}};
    std::printf("%s\n", document.dump(2).c_str());
    return;
  }
  for (const analysis::PerceptionBenchResult& r : results) PrintTable(r);
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand("bench", "Measure the pipeline against a synthetic bag's ground truth");
  bench->require_subcommand(1);
  CLI::App* perception = bench->add_subcommand(
      "perception", "Replay a `pccbf sample` bag and compare the perception stages with its /sim/ ground truth");
  perception->add_option("bag", options->bag, "The bag (written by pccbf sample)")->required();
  perception
      ->add_option("--compare", options->compare,
                   "A run of its own with profile P layered over the --profile ones, repeatable")
      ->allow_extra_args(false)
      ->type_name("P");
  AddParameterOptions(*perception, &options->request);
  AddTopicOptions(*perception, nullptr, &options->camera_ns);
  perception->add_flag("--json", options->json, "Print one JSON document instead of tables");
  perception->add_flag("--quiet", options->quiet, "No progress on stderr");
  perception->footer(
      "--profile layers as in every command. Each --compare P is a separate run with P over the --profile "
      "layers; with no --compare, --profile makes one run, and with neither, paper and upstream are compared.");
  perception->callback([options]() { Run(*options); });
  AddBenchPlannerCommand(*bench);
  AddBenchCameraCommand(*bench);
  AddBenchTable1Command(*bench);
}

}  // namespace pccbf::cli
