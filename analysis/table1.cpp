#include "analysis/table1.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "analysis/internal/unknown_numbers.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace pccbf::analysis {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;
using internal::NumberOrNull;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  PCCBF_THROW_UNLESS(in.good(), kInput, path + ": missing; the run did not finish");
  Json json = Json::parse(in, nullptr, false);
  PCCBF_THROW_UNLESS(!json.is_discarded() && json.is_object(), kInput, path + ": not a JSON object");
  return json;
}

// The number at `key` of `object` (null reads as NaN).
double NumberAt(const Json& object, const std::string& key, const std::string& path) {
  PCCBF_THROW_UNLESS(object.contains(key) && (object[key].is_number() || object[key].is_null()), kInput,
                     path + ": key '" + key + "' missing or not a number");
  return object[key].is_null() ? kNan : object[key].get<double>();
}

bool BoolAt(const Json& object, const std::string& key, const std::string& path) {
  PCCBF_THROW_UNLESS(object.contains(key) && (object[key].is_boolean() || object[key].is_null()), kInput,
                     path + ": key '" + key + "' missing or not true/false");
  return object[key].is_boolean() && object[key].get<bool>();
}

double MeanOf(const std::vector<double>& values) {
  if (values.empty()) return kNan;
  double sum = 0.0;
  for (const double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

const char* OutcomeName(const Table1Run& run) {
  if (!run.outcome.contacts.empty()) return "contact";
  return run.metrics.success ? "goal" : "timeout";
}

}  // namespace

const std::vector<Table1Method>& Table1Methods() {
  static const std::vector<Table1Method> methods = {
      {"pccbf", "Ours", 0.327, 1.000, 1.00, 16.10, 1.0},
      {"dcbf_nmpc", "DCBF-NMPC", 0.609, 1.086, 1.98, 20.75, 0.7},
      {"depth_cbf_qp", "Depth-CBF-QP", 0.0, kNan, kNan, kNan, 0.0},
  };
  return methods;
}

void WriteTable1Outcome(const std::string& run_dir, const Table1Outcome& outcome) {
  Json contacts = Json::array();
  for (const Table1Contact& c : outcome.contacts) {
    contacts.push_back({{"t_s", c.t_s}, {"x_m", c.position_m.x()}, {"y_m", c.position_m.y()}, {"what", c.what}});
  }
  Json path = Json::array();
  for (const Eigen::Vector2d& p : outcome.path_m) path.push_back({p.x(), p.y()});
  const Json json = {{"seconds", outcome.seconds},
                     {"goal_time_s", outcome.goal_time_s >= 0.0 ? Json(outcome.goal_time_s) : Json(nullptr)},
                     {"min_centre_clearance_m", outcome.min_centre_clearance_m},
                     {"contacts", contacts},
                     {"path_m", path}};
  AtomicFile file((fs::path(run_dir) / "outcome.json").string());
  file.stream() << json.dump(1) << '\n';
  file.Commit();
}

Table1Run ReadTable1Run(const std::string& out_dir, const std::string& dir, const std::string& method, int index) {
  Table1Run run;
  run.method = method;
  run.index = index;
  run.dir = dir;
  const std::string report_path = (fs::path(out_dir) / dir / "report.json").string();
  const Json report = ReadJsonFile(report_path);
  PCCBF_THROW_UNLESS(
      report.contains("summary") && report["summary"].contains("metrics") && report["summary"]["metrics"].is_object(),
      kInput, report_path + ": key 'summary.metrics' missing");
  const Json& m = report["summary"]["metrics"];
  run.metrics.has_ground_truth = BoolAt(m, "ground_truth", report_path);
  PCCBF_THROW_UNLESS(
      run.metrics.has_ground_truth, kInput,
      report_path + ": key 'summary.metrics.ground_truth' is false: the bench needs the simulator's ground truth");
  run.metrics.min_obstacle_distance_m = NumberAt(m, "min_obstacle_distance_m", report_path);
  run.metrics.path_length_m = NumberAt(m, "path_length_m", report_path);
  run.metrics.smoothness_per_m2 = NumberAt(m, "smoothness_per_m2", report_path);
  run.metrics.goal_reached = BoolAt(m, "goal_reached", report_path);
  run.metrics.time_to_goal_s = NumberAt(m, "time_to_goal_s", report_path);
  run.metrics.num_contacts = static_cast<int>(NumberAt(m, "contacts", report_path));
  run.metrics.success = BoolAt(m, "success", report_path);
  PCCBF_THROW_UNLESS(report.contains("events") && report["events"].is_array(), kInput,
                     report_path + ": key 'events' missing or not an array");
  const Json* worst = nullptr;
  for (const Json& event : report["events"]) {
    const double clearance = NumberAt(event, "min_clearance_m", report_path);
    if (worst == nullptr || clearance < (*worst)["min_clearance_m"].get<double>()) worst = &event;
  }
  if (worst != nullptr && worst->contains("causes") && (*worst)["causes"].is_array()) {
    for (const Json& cause : (*worst)["causes"]) {
      PCCBF_THROW_UNLESS(cause.is_object() && cause.contains("code") && cause["code"].is_string() &&
                             cause.contains("evidence") && cause["evidence"].is_string(),
                         kInput, report_path + ": key 'events[].causes[]' must hold a code and evidence");
      run.worst_event_causes.push_back(cause["code"].get<std::string>() + ": " + cause["evidence"].get<std::string>());
    }
  }

  const std::string outcome_path = (fs::path(out_dir) / dir / "outcome.json").string();
  const Json outcome = ReadJsonFile(outcome_path);
  run.outcome.seconds = NumberAt(outcome, "seconds", outcome_path);
  const double goal_time_s = NumberAt(outcome, "goal_time_s", outcome_path);
  run.outcome.goal_time_s = std::isfinite(goal_time_s) ? goal_time_s : -1.0;
  run.outcome.min_centre_clearance_m = NumberAt(outcome, "min_centre_clearance_m", outcome_path);
  PCCBF_THROW_UNLESS(outcome.contains("contacts") && outcome["contacts"].is_array() && outcome.contains("path_m") &&
                         outcome["path_m"].is_array(),
                     kInput, outcome_path + ": keys 'contacts' and 'path_m' must be arrays");
  for (const Json& c : outcome["contacts"]) {
    PCCBF_THROW_UNLESS(c.is_object() && c.contains("what") && c["what"].is_string(), kInput,
                       outcome_path + ": key 'contacts[].what' missing");
    run.outcome.contacts.push_back({NumberAt(c, "t_s", outcome_path),
                                    {NumberAt(c, "x_m", outcome_path), NumberAt(c, "y_m", outcome_path)},
                                    c["what"].get<std::string>()});
  }
  for (const Json& p : outcome["path_m"]) {
    PCCBF_THROW_UNLESS(p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number(), kInput,
                       outcome_path + ": key 'path_m' must hold [x, y] pairs");
    run.outcome.path_m.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return run;
}

std::vector<Table1Row> SummarizeTable1(const std::vector<Table1Run>& runs) {
  std::vector<Table1Row> rows;
  for (const Table1Method& method : Table1Methods()) {
    Table1Row row;
    row.method = method;
    std::vector<double> clearances, centre_clearances, lengths, smoothness, times;
    row.min_clearance_m = kNan;
    for (const Table1Run& run : runs) {
      if (run.method != method.method) continue;
      ++row.runs;
      const double clearance = run.metrics.min_obstacle_distance_m;
      if (std::isfinite(clearance) && !(row.min_clearance_m <= clearance)) row.min_clearance_m = clearance;
      if (!run.outcome.contacts.empty()) {
        ++row.contacts;
      } else if (!run.metrics.success) {
        ++row.goal_not_reached;
      }
      if (!run.metrics.success) continue;
      ++row.successes;
      clearances.push_back(clearance);
      centre_clearances.push_back(run.outcome.min_centre_clearance_m);
      lengths.push_back(run.metrics.path_length_m);
      smoothness.push_back(run.metrics.smoothness_per_m2);
      times.push_back(run.metrics.time_to_goal_s);
    }
    if (row.runs == 0) continue;
    row.success_rate = static_cast<double>(row.successes) / row.runs;
    row.mu_d_m = MeanOf(clearances);
    row.mu_d_centre_m = MeanOf(centre_clearances);
    row.mean_path_length_m = MeanOf(lengths);
    row.mean_smoothness_per_m2 = MeanOf(smoothness);
    row.mu_t_s = MeanOf(times);
    rows.push_back(row);
  }
  // Relative to ours (the first method), when ours has runs.
  const bool has_ours = !rows.empty() && rows.front().method.method == Table1Methods().front().method;
  for (Table1Row& row : rows) {
    row.relative_path_length = has_ours ? row.mean_path_length_m / rows.front().mean_path_length_m : kNan;
    row.relative_smoothness = has_ours ? row.mean_smoothness_per_m2 / rows.front().mean_smoothness_per_m2 : kNan;
  }
  return rows;
}

Json Table1Json(const Table1Setup& setup, const std::vector<Table1Row>& rows, const std::vector<Table1Run>& runs) {
  Json methods = Json::array();
  for (const Table1Row& r : rows) {
    methods.push_back({{"method", r.method.method},
                       {"label", r.method.label},
                       {"runs", r.runs},
                       {"successes", r.successes},
                       {"success_rate", r.success_rate},
                       {"mu_d_m", NumberOrNull(r.mu_d_m)},
                       {"mu_d_centre_m", NumberOrNull(r.mu_d_centre_m)},
                       {"mean_path_length_m", NumberOrNull(r.mean_path_length_m)},
                       {"mean_smoothness_per_m2", NumberOrNull(r.mean_smoothness_per_m2)},
                       {"relative_path_length", NumberOrNull(r.relative_path_length)},
                       {"relative_smoothness", NumberOrNull(r.relative_smoothness)},
                       {"mu_t_s", NumberOrNull(r.mu_t_s)},
                       {"min_clearance_m", NumberOrNull(r.min_clearance_m)},
                       {"contacts", r.contacts},
                       {"goal_not_reached", r.goal_not_reached},
                       {"paper",
                        {{"mu_d_m", NumberOrNull(r.method.paper_mu_d_m)},
                         {"relative_path_length", NumberOrNull(r.method.paper_relative_path_length)},
                         {"relative_smoothness", NumberOrNull(r.method.paper_relative_smoothness)},
                         {"mu_t_s", NumberOrNull(r.method.paper_mu_t_s)},
                         {"success_rate", r.method.paper_success_rate}}}});
  }
  Json list = Json::array();
  for (const Table1Run& run : runs) {
    const Table1Contact* contact = run.outcome.contacts.empty() ? nullptr : &run.outcome.contacts.front();
    list.push_back({{"method", run.method},
                    {"index", run.index},
                    {"dir", run.dir},
                    {"success", run.metrics.success},
                    {"min_clearance_m", NumberOrNull(run.metrics.min_obstacle_distance_m)},
                    {"path_length_m", run.metrics.path_length_m},
                    {"smoothness_per_m2", run.metrics.smoothness_per_m2},
                    {"time_to_goal_s", NumberOrNull(run.metrics.time_to_goal_s)},
                    {"min_centre_clearance_m", run.outcome.min_centre_clearance_m},
                    {"outcome", OutcomeName(run)},
                    {"contact", contact == nullptr ? Json(nullptr)
                                                   : Json{{"t_s", contact->t_s},
                                                          {"x_m", contact->position_m.x()},
                                                          {"y_m", contact->position_m.y()},
                                                          {"what", contact->what}}}});
  }
  return {{"schema_version", 1}, {"scenario", setup.scenario},         {"runs_per_method", setup.runs_per_method},
          {"seed", setup.seed},  {"time_limit_s", setup.time_limit_s}, {"methods", methods},
          {"runs", list}};
}

void WriteTable1(const std::string& out_dir, const Table1Setup& setup, const std::vector<Table1Row>& rows,
                 const std::vector<Table1Run>& runs) {
  AtomicFile json((fs::path(out_dir) / "table1.json").string());
  json.stream() << Table1Json(setup, rows, runs).dump(2) << '\n';
  json.Commit();
  AtomicFile md((fs::path(out_dir) / "table1.md").string());
  md.stream() << Table1Markdown(setup, rows, runs);
  md.Commit();
}

}  // namespace pccbf::analysis
