#include "analysis/report_json.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "analysis/internal/unknown_numbers.hpp"
#include "analysis/panel_recorder.hpp"
#include "common/atomic_file.hpp"

namespace pccbf::analysis {
namespace {

using Json = nlohmann::ordered_json;
using internal::NumberOrNull;

// 2: clearances from ground truth when the bag has it, with their source; summary.metrics.
constexpr int kSchemaVersion = 2;

double SecondsAfter(TimeNs begin_ns, TimeNs time_ns) { return 1e-9 * static_cast<double>(time_ns - begin_ns); }

Json MetricsJson(const RunMetrics& m) {
  const bool truth = m.has_ground_truth;
  return {{"ground_truth", truth},
          {"min_obstacle_distance_m", NumberOrNull(m.min_obstacle_distance_m)},
          {"path_length_m", m.path_length_m},
          {"smoothness_per_m2", m.smoothness_per_m2},
          {"goal_reached", m.goal_reached},
          {"time_to_goal_s", NumberOrNull(m.time_to_goal_s)},
          {"contacts", truth ? Json(m.num_contacts) : Json(nullptr)},
          {"success", truth ? Json(m.success) : Json(nullptr)}};
}

}  // namespace

Json ReportJson(const std::string& bag_path, const ReplaySummary& summary, const std::vector<TickRecord>& records,
                const std::vector<NearCollisionEvent>& events) {
  const TimeNs begin_ns = summary.bag_begin_ns;
  const ClearanceSource source = ClearanceSourceOf(records);
  int planned = 0;
  int fallbacks = 0;
  const TickRecord* closest = nullptr;
  for (const TickRecord& r : records) {
    planned += r.planned;
    fallbacks += r.fell_back();
    const double clearance = ClearanceOf(r, source);
    if (std::isfinite(clearance) && (closest == nullptr || clearance < ClearanceOf(*closest, source))) closest = &r;
  }
  Json field = nullptr;
  if (summary.commands_compared > 0) {
    field = {{"max_cmd_diff", std::max(summary.max_command_diff_v_mps, summary.max_command_diff_omega_radps)},
             {"max_v_mps", summary.max_command_diff_v_mps},
             {"max_omega_radps", summary.max_command_diff_omega_radps}};
  }
  Json report;
  report["schema_version"] = kSchemaVersion;
  report["bag"] = std::filesystem::path(bag_path).filename().string();
  report["summary"] = {{"ticks", records.size()},
                       {"planned", planned},
                       {"fallbacks", fallbacks},
                       {"near_collision_events", events.size()},
                       {"clearance_source", ClearanceSourceName(source)},
                       {"min_clearance_m", closest ? NumberOrNull(ClearanceOf(*closest, source)) : Json(nullptr)},
                       {"min_clearance_s", closest ? Json(SecondsAfter(begin_ns, closest->time_ns)) : Json(nullptr)},
                       {"field_divergence", field},
                       {"metrics", MetricsJson(summary.metrics)},
                       {"complete", summary.damage.empty()}};
  Json list = Json::array();
  for (const NearCollisionEvent& e : events) {
    Json causes = Json::array();
    for (const EventCause& cause : e.causes) causes.push_back({{"code", cause.code}, {"evidence", cause.evidence}});
    list.push_back(
        {{"start_s", SecondsAfter(begin_ns, e.start_ns)},
         {"end_s", SecondsAfter(begin_ns, e.end_ns)},
         {"worst_s", SecondsAfter(begin_ns, e.worst_ns)},
         {"worst_tick", e.worst_tick},
         {"min_clearance_m", NumberOrNull(e.min_clearance_m)},
         {"clearance_source", ClearanceSourceName(e.clearance_source)},
         {"obstacle",
          {{"kind", e.obstacle},
           {"track_id", e.track_id >= 0 ? Json(e.track_id) : Json()},
           {"name", e.name.empty() ? Json() : Json(e.name)}}},
         {"frame", summary.pictures.frames_dir.empty() ? Json(nullptr) : Json("frames/" + FrameFileName(e.worst_tick))},
         {"causes", causes}});
  }
  report["events"] = list;
  return report;
}

std::string ReportJsonText(const std::string& bag_path, const ReplaySummary& summary,
                           const std::vector<TickRecord>& records, const std::vector<NearCollisionEvent>& events) {
  return ReportJson(bag_path, summary, records, events).dump(2) + "\n";
}

void WriteReportJson(const std::string& path, const std::string& bag_path, const ReplaySummary& summary,
                     const std::vector<TickRecord>& records, const std::vector<NearCollisionEvent>& events) {
  AtomicFile file(path);
  file.stream() << ReportJsonText(bag_path, summary, records, events);
  file.Commit();
}

}  // namespace pccbf::analysis
