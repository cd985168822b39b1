#include "analysis/whatif.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "analysis/internal/html_page.hpp"
#include "analysis/internal/unknown_numbers.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace pccbf::analysis {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using internal::NumberOrNull;

constexpr int kSchemaVersion = 1;

// "key=value" split at the first '='; throws naming `option` when either side is empty.
std::pair<std::string, std::string> SplitAssignment(const std::string& option, const std::string& text) {
  const std::size_t eq = text.find('=');
  PCCBF_THROW_UNLESS(eq != std::string::npos && eq > 0 && eq + 1 < text.size(), kConfig,
                     option + " " + text + ": expected key=value" + (option == "--sweep" ? ",value..." : ""));
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::vector<std::string> SplitList(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, separator)) out.push_back(item);
  return out;
}

// The planner ticks of a run's ticks.csv that the comparison plots.
struct TickRow {
  TimeNs time_ns = 0;
  bool planned = false;
  double v_mps = 0.0;
  double omega_radps = 0.0;
  double static_distance_m = NAN;  // NaN: empty in the file.
  double dynamic_distance_m = NAN;
};

double NumberOrNan(const std::string& text, const std::string& where) {
  if (text.empty()) return NAN;
  std::size_t used = 0;
  double value = NAN;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  PCCBF_THROW_UNLESS(used == text.size(), kInput, where + ": '" + text + "' is not a number");
  return value;
}

TimeNs TimeOf(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  TimeNs value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  PCCBF_THROW_UNLESS(!text.empty() && used == text.size(), kInput,
                     where + ": bag_time_ns '" + text + "' is not a time");
  return value;
}

std::vector<TickRow> ReadTicks(const std::string& path) {
  std::ifstream in(path);
  PCCBF_THROW_UNLESS(in.good(), kInput, path + ": missing; the run wrote no ticks.csv");
  std::string line;
  PCCBF_THROW_UNLESS(static_cast<bool>(std::getline(in, line)), kInput, path + ": empty; expected a header");
  const std::vector<std::string> header = SplitList(line, ',');
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  const auto index = [&](const std::string& name) {
    const auto found = column.find(name);
    PCCBF_THROW_UNLESS(found != column.end(), kInput, path + ": no column " + name);
    return found->second;
  };
  const std::size_t time = index("bag_time_ns"), planned = index("planned"), v = index("command_v_mps"),
                    omega = index("command_omega_radps"), static_m = index("static_distance_m"),
                    dynamic_m = index("dynamic_distance_m");
  std::vector<TickRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    std::vector<std::string> cells = SplitList(line, ',');
    cells.resize(header.size());
    const std::string where = path + " line " + std::to_string(number);
    TickRow row;
    row.time_ns = TimeOf(cells[time], where);
    row.planned = cells[planned] == "1";
    row.v_mps = NumberOrNan(cells[v], where);
    row.omega_radps = NumberOrNan(cells[omega], where);
    row.static_distance_m = NumberOrNan(cells[static_m], where);
    row.dynamic_distance_m = NumberOrNan(cells[dynamic_m], where);
    rows.push_back(row);
  }
  return rows;
}

// plans.csv as {"t": [tick s], "x": [[m per step]], "y": [[m per step]]}, ticks in file order.
Json ReadPlans(const std::string& path, TimeNs start_ns) {
  std::ifstream in(path);
  PCCBF_THROW_UNLESS(in.good(), kInput, path + ": missing; the run wrote no plans.csv");
  std::string line;
  PCCBF_THROW_UNLESS(static_cast<bool>(std::getline(in, line)) && line.rfind("bag_time_ns,tick,step,x_m,y_m", 0) == 0,
                     kInput, path + ": expected the header bag_time_ns,tick,step,x_m,y_m,...");
  Json t = Json::array(), x = Json::array(), y = Json::array();
  TimeNs current = 0;
  for (int number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string> cells = SplitList(line, ',');
    const std::string where = path + " line " + std::to_string(number);
    PCCBF_THROW_UNLESS(cells.size() >= 5, kInput, where + ": expected at least 5 columns");
    const TimeNs time_ns = TimeOf(cells[0], where);
    if (t.empty() || time_ns != current) {
      current = time_ns;
      t.push_back(1e-9 * static_cast<double>(time_ns - start_ns));
      x.push_back(Json::array());
      y.push_back(Json::array());
    }
    x.back().push_back(NumberOrNull(NumberOrNan(cells[3], where)));
    y.back().push_back(NumberOrNull(NumberOrNan(cells[4], where)));
  }
  return {{"t", t}, {"x", x}, {"y", y}};
}

Json ReadReport(const std::string& path) {
  std::ifstream in(path);
  PCCBF_THROW_UNLESS(in.good(), kInput, path + ": missing; the run wrote no report.json");
  Json report = Json::parse(in, nullptr, false);
  PCCBF_THROW_UNLESS(!report.is_discarded() && report.contains("summary") && report.contains("events"), kInput,
                     path + ": not a pccbf report.json (no summary or events)");
  return report;
}

bool Overlaps(const Json& a, const Json& b) {
  return a["start_s"].get<double>() <= b["end_s"].get<double>() &&
         b["start_s"].get<double>() <= a["end_s"].get<double>();
}

// The events of `from` that overlap none of `against`.
Json Unmatched(const Json& from, const Json& against) {
  Json out = Json::array();
  for (const Json& event : from) {
    const bool matched =
        std::any_of(against.begin(), against.end(), [&](const Json& other) { return Overlaps(event, other); });
    if (!matched) out.push_back(event);
  }
  return out;
}

Json Series(const std::vector<TickRow>& ticks, TimeNs start_ns) {
  Json t = Json::array(), v = Json::array(), omega = Json::array(), static_m = Json::array(), dynamic_m = Json::array();
  for (const TickRow& row : ticks) {
    t.push_back(1e-9 * static_cast<double>(row.time_ns - start_ns));
    v.push_back(NumberOrNull(row.v_mps));
    omega.push_back(NumberOrNull(row.omega_radps));
    static_m.push_back(NumberOrNull(row.static_distance_m));
    dynamic_m.push_back(NumberOrNull(row.dynamic_distance_m));
  }
  return {{"t", t},
          {"v_mps", v},
          {"omega_radps", omega},
          {"static_distance_m", static_m},
          {"dynamic_distance_m", dynamic_m}};
}

// The variant's commands against the baseline's at the ticks both planned at the same time;
// fills `series` with |dv| and |domega| on the variant's ticks (null where not compared).
Json Divergence(const std::vector<TickRow>& baseline, const std::vector<TickRow>& variant, TimeNs start_ns,
                Json* series) {
  std::map<TimeNs, const TickRow*> base;
  for (const TickRow& row : baseline) {
    if (row.planned) base[row.time_ns] = &row;
  }
  std::uint64_t compared = 0;
  double max_v = 0.0, max_omega = 0.0;
  Json first = nullptr;
  Json dv = Json::array(), domega = Json::array();
  for (const TickRow& row : variant) {
    const auto found = base.find(row.time_ns);
    if (!row.planned || found == base.end()) {
      dv.push_back(nullptr);
      domega.push_back(nullptr);
      continue;
    }
    ++compared;
    const double diff_v = std::abs(row.v_mps - found->second->v_mps);
    const double diff_omega = std::abs(row.omega_radps - found->second->omega_radps);
    max_v = std::max(max_v, diff_v);
    max_omega = std::max(max_omega, diff_omega);
    if (first.is_null() && (diff_v > 0.0 || diff_omega > 0.0)) {
      first = 1e-9 * static_cast<double>(row.time_ns - start_ns);
    }
    dv.push_back(diff_v);
    domega.push_back(diff_omega);
  }
  (*series)["abs_dv_mps"] = dv;
  (*series)["abs_domega_radps"] = domega;
  return {
      {"compared_ticks", compared}, {"max_v_mps", max_v}, {"max_omega_radps", max_omega}, {"first_diverging_s", first}};
}

constexpr const char* kStyle = R"(
body { font-family: DejaVu Sans, sans-serif; margin: 16px 24px; color: #222; }
h1 { font-size: 20px; } h2 { font-size: 16px; margin-top: 24px; }
table.metrics { border-collapse: collapse; } table.metrics td, table.metrics th { border: 1px solid #ccc; padding: 3px 10px; }
table.metrics th { background: #f4f4f4; } .changed { background: #fff3e0; }
.code { font-family: monospace; } .plots > div { margin: 8px 0; }
)";

constexpr const char* kScript = R"(
const C = JSON.parse(document.getElementById('whatif-data').textContent);
const runs = C.runs, base = runs[0];
const fmt = (x, d) => (x === null || x === undefined) ? '-' : (typeof x === 'number' ? Number(x).toFixed(d) : String(x));
const el = (tag, text, cls) => { const e = document.createElement(tag); if (text !== undefined) e.textContent = text; if (cls) e.className = cls; return e; };

const table = document.getElementById('metrics');
const head = table.insertRow();
head.appendChild(el('th', ''));
runs.forEach((r) => { const th = el('th'); const a = el('a', r.name); a.href = r.dir + '/report.html'; th.appendChild(a);
                      th.appendChild(el('div', r.assignments.join(', ') || 'baseline', 'code')); head.appendChild(th); });
const metric = (label, get, digits) => {
  const row = table.insertRow(); row.insertCell().textContent = label;
  runs.forEach((r) => { const c = row.insertCell(); c.textContent = fmt(get(r), digits);
                        if (r !== base && JSON.stringify(get(r)) !== JSON.stringify(get(base))) c.className = 'changed'; });
};
metric('planner ticks', (r) => r.summary.ticks, 0);
metric('planned', (r) => r.summary.planned, 0);
metric('fallbacks', (r) => r.summary.fallbacks, 0);
metric('near-collision events', (r) => r.summary.near_collision_events, 0);
metric('minimum clearance, m', (r) => r.summary.min_clearance_m, 3);
metric('at, s', (r) => r.summary.min_clearance_s, 2);
if (base.summary.metrics) Object.keys(base.summary.metrics).forEach((k) =>
  metric(k, (r) => r.summary.metrics ? r.summary.metrics[k] : null, 3));
metric('max |dv| from baseline, m/s', (r) => r.divergence ? r.divergence.max_v_mps : null, 4);
metric('max |domega| from baseline, rad/s', (r) => r.divergence ? r.divergence.max_omega_radps : null, 4);
metric('first diverging tick, s', (r) => r.divergence ? r.divergence.first_diverging_s : null, 2);

const describe = (e) => fmt(e.start_s, 2) + ' to ' + fmt(e.end_s, 2) + ' s, worst at ' + fmt(e.worst_s, 2) +
    ' s: clearance ' + fmt(e.min_clearance_m, 3) + ' m to ' + e.obstacle.kind +
    (e.obstacle.track_id === null ? '' : ' track #' + e.obstacle.track_id) +
    (e.causes.length ? '; likely cause ' + e.causes[0].code : '');
const changes = document.getElementById('changes');
runs.slice(1).forEach((r) => {
  changes.appendChild(el('h3', r.name + ' (' + r.assignments.join(', ') + ')'));
  if (!r.events_appeared.length && !r.events_vanished.length) changes.appendChild(el('p', 'The same events as the baseline.'));
  r.events_appeared.forEach((e) => changes.appendChild(el('p', 'appears: ' + describe(e))));
  r.events_vanished.forEach((e) => changes.appendChild(el('p', 'vanishes: ' + describe(e))));
});

const colours = ['#000000', '#0000ff', '#e07000', '#00a000', '#800080', '#a00000', '#008080', '#808000'];
function plot(title, unit, key, which) {
  const holder = el('div'); document.getElementById('plots').appendChild(holder);
  const shown = which.filter((r) => r.series[key]);
  // One x axis for every run: the union of their tick times.
  const times = [...new Set([].concat(...shown.map((r) => r.series.t)))].sort((a, b) => a - b);
  const column = (r) => { const at = new Map(r.series.t.map((t, i) => [t, r.series[key][i]])); return times.map((t) => at.has(t) ? at.get(t) : null); };
  const opts = { title: title, width: Math.min(1100, window.innerWidth - 60), height: 200,
                 scales: { x: { time: false } }, axes: [{ label: 'bag time, s' }, { label: unit }],
                 series: [{}].concat(shown.map((r) => ({ label: r.name, stroke: colours[runs.indexOf(r) % colours.length], width: 1.5 }))) };
  new uPlot(opts, [times].concat(shown.map(column)), holder);
}
plot('Replayed linear speed', 'm/s', 'v_mps', runs);
plot('Replayed turn rate', 'rad/s', 'omega_radps', runs);
plot('Distance to the nearest static map point', 'm', 'static_distance_m', runs);
plot('Distance to the nearest dynamic point', 'm', 'dynamic_distance_m', runs);
plot('Divergence from the baseline: |dv|', 'm/s', 'abs_dv_mps', runs.slice(1));
plot('Divergence from the baseline: |domega|', 'rad/s', 'abs_domega_radps', runs.slice(1));

// Every run's plan at one of the baseline's ticks, over the path the robot drove (each tick's
// x_0), in the ground plane; it opens at the tick where the variants differ most.
const P0 = base.plans, planTicks = P0.t;
let widest = 0, widestDiff = -1;
runs.slice(1).forEach((r) => (r.series.abs_dv_mps || []).forEach((d, i) => {
  const w = (d || 0) + (r.series.abs_domega_radps[i] || 0);
  if (w > widestDiff) { widestDiff = w; widest = Math.max(0, planTicks.indexOf(r.series.t[i])); }
}));
const driven = [P0.x.map((p) => p[0]), P0.y.map((p) => p[0])];
const planAt = (r, t) => { const i = r.plans.t.indexOf(t); return i < 0 ? [[], []] : [r.plans.x[i], r.plans.y[i]]; };
const planOpts = { mode: 2, title: 'Predicted plans (x, y in the world frame)', width: Math.min(1100, window.innerWidth - 60),
  height: 420, scales: { x: { time: false } }, axes: [{ label: 'x, m' }, { label: 'y, m' }],
  series: [{}, { label: 'driven path', stroke: '#bbbbbb', width: 1 }].concat(
    runs.map((r, i) => ({ label: r.name, stroke: colours[i % colours.length], width: 2 }))) };
const planData = (t) => [null, driven].concat(runs.map((r) => planAt(r, t)));
const planPlot = new uPlot(planOpts, planData(planTicks[widest]), document.getElementById('plan-plot'));
const slider = document.getElementById('plan-tick');
slider.max = Math.max(0, planTicks.length - 1);
function showPlan(i) {
  slider.value = i;
  document.getElementById('plan-text').textContent = 'tick at ' + fmt(planTicks[i], 2) + ' s';
  planPlot.setData(planData(planTicks[i]));
}
slider.addEventListener('input', () => showPlan(Number(slider.value)));
showPlan(widest);
document.body.setAttribute('data-ready', 'yes');
)";

}  // namespace

std::vector<WhatIfRun> PlanWhatIfRuns(const std::vector<std::string>& sets, const std::vector<std::string>& sweeps,
                                      const std::string& out_dir) {
  PCCBF_THROW_UNLESS(!sets.empty() || !sweeps.empty(), kConfig,
                     "whatif: nothing to compare; give at least one --set key=value or --sweep key=a,b,...");
  for (const std::string& set : sets) SplitAssignment("--set", set);
  std::vector<std::vector<std::string>> axes;  // Per sweep, its assignments.
  std::set<std::string> swept;
  for (const std::string& sweep : sweeps) {
    const auto [key, values] = SplitAssignment("--sweep", sweep);
    PCCBF_THROW_UNLESS(swept.insert(key).second, kConfig, "--sweep " + sweep + ": " + key + " is swept twice");
    std::vector<std::string> axis;
    for (const std::string& value : SplitList(values, ',')) {
      PCCBF_THROW_UNLESS(!value.empty(), kConfig, "--sweep " + sweep + ": an empty value");
      axis.push_back(key + "=" + value);
    }
    axes.push_back(axis);
  }
  const auto dir = [&](const std::string& name) { return (fs::path(out_dir) / "runs" / name).string(); };
  std::vector<WhatIfRun> runs = {{"baseline", {}, dir("baseline")}};
  std::vector<std::vector<std::string>> combinations = {{}};
  for (const std::vector<std::string>& axis : axes) {
    std::vector<std::vector<std::string>> next;
    for (const std::vector<std::string>& prefix : combinations) {
      for (const std::string& assignment : axis) {
        next.push_back(prefix);
        next.back().push_back(assignment);
      }
    }
    combinations = next;
  }
  for (const std::vector<std::string>& combination : combinations) {
    const std::string name = "variant-" + std::to_string(runs.size());
    std::vector<std::string> assignments = sets;
    assignments.insert(assignments.end(), combination.begin(), combination.end());
    runs.push_back({name, assignments, dir(name)});
  }
  return runs;
}

std::vector<std::string> LayerArguments(const ParameterRequest& baseline, const std::string& timing,
                                        const std::vector<std::string>& assignments) {
  std::vector<std::string> args;
  if (!timing.empty()) args.insert(args.end(), {"--timing", timing});
  for (const std::string& p : baseline.profiles) args.insert(args.end(), {"--profile", p});
  for (const std::string& f : baseline.config_files) args.insert(args.end(), {"--config", f});
  for (const std::string& s : baseline.sets) args.insert(args.end(), {"--set", s});
  for (const std::string& s : assignments) args.insert(args.end(), {"--set", s});
  return args;
}

void CheckRunParameters(const ParameterRequest& baseline, const std::string& timing,
                        const std::vector<WhatIfRun>& runs) {
  for (const WhatIfRun& run : runs) {
    ParameterRequest request = baseline;
    if (!timing.empty()) request.sets.push_back("scheduler.timing=" + timing);
    request.sets.insert(request.sets.end(), run.assignments.begin(), run.assignments.end());
    ResolveParameters(request);
  }
}

nlohmann::ordered_json CompareWhatIfRuns(const std::string& bag_path, TimeNs bag_start_ns,
                                         const std::vector<WhatIfRun>& runs) {
  PCCBF_DEMAND(!runs.empty());
  std::vector<std::vector<TickRow>> ticks;
  std::vector<Json> reports;
  for (const WhatIfRun& run : runs) {
    ticks.push_back(ReadTicks((fs::path(run.dir) / "ticks.csv").string()));
    reports.push_back(ReadReport((fs::path(run.dir) / "report.json").string()));
  }
  const fs::path root = fs::path(runs.front().dir).parent_path().parent_path();
  Json list = Json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    Json series = Series(ticks[i], bag_start_ns);
    Json entry = {{"name", runs[i].name},
                  {"assignments", runs[i].assignments},
                  {"dir", fs::path(runs[i].dir).lexically_relative(root).generic_string()},
                  {"summary", reports[i]["summary"]},
                  {"events", reports[i]["events"]}};
    if (i == 0) {
      entry["divergence"] = nullptr;
      entry["events_appeared"] = Json::array();
      entry["events_vanished"] = Json::array();
    } else {
      entry["divergence"] = Divergence(ticks[0], ticks[i], bag_start_ns, &series);
      entry["events_appeared"] = Unmatched(reports[i]["events"], reports[0]["events"]);
      entry["events_vanished"] = Unmatched(reports[0]["events"], reports[i]["events"]);
    }
    entry["series"] = series;
    entry["plans"] = ReadPlans((fs::path(runs[i].dir) / "plans.csv").string(), bag_start_ns);
    list.push_back(entry);
  }
  return {{"schema_version", kSchemaVersion}, {"bag", fs::path(bag_path).filename().string()}, {"runs", list}};
}

void WriteWhatIfReport(const std::string& out_dir, const nlohmann::ordered_json& comparison) {
  const std::string bag = comparison["bag"].get<std::string>();
  const std::string head = internal::UplotPageHead("pccbf what-if: " + bag, kStyle, "whatif.html");
  AtomicFile json_file((fs::path(out_dir) / "whatif.json").string());
  json_file.stream() << comparison.dump(2) << "\n";
  json_file.Commit();
  AtomicFile html_file((fs::path(out_dir) / "whatif.html").string());
  html_file.stream() << head << "<h1>pccbf what-if: " << bag << "</h1>\n"
                     << "<h2>Metrics side by side</h2>\n<table class=\"metrics\" id=\"metrics\"></table>\n"
                     << "<h2>Events that appear or vanish</h2>\n<div id=\"changes\"></div>\n"
                     << "<h2>Predicted plans at one tick</h2>\n<input type=\"range\" id=\"plan-tick\" min=\"0\" "
                        "value=\"0\" step=\"1\">\n<div id=\"plan-text\"></div>\n<div id=\"plan-plot\"></div>\n"
                     << "<h2>Plots against bag time</h2>\n<div class=\"plots\" id=\"plots\"></div>\n"
                     << "<script id=\"whatif-data\" type=\"application/json\">"
                     << internal::ScriptSafe(comparison.dump()) << "</script>\n<script>" << kScript
                     << "</script>\n</body></html>\n";
  html_file.Commit();
}

}  // namespace pccbf::analysis
