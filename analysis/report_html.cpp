#include "analysis/report_html.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/internal/html_page.hpp"
#include "analysis/internal/unknown_numbers.hpp"
#include "analysis/report_json.hpp"
#include "common/atomic_file.hpp"

namespace pccbf::analysis {
namespace {

using Json = nlohmann::ordered_json;
using internal::NumberOrNull;

Json Series(const ReplaySummary& summary, const std::vector<TickRecord>& records) {
  Json t = Json::array(), tick = Json::array(), static_m = Json::array(), dynamic_m = Json::array(), v = Json::array(),
       omega = Json::array(), margin = Json::array(), solve = Json::array(), field = Json::array(),
       status = Json::array(), fallback = Json::array(), truth_static_m = Json::array(),
       truth_pedestrian_m = Json::array();
  for (const TickRecord& r : records) {
    t.push_back(1e-9 * static_cast<double>(r.time_ns - summary.bag_begin_ns));
    tick.push_back(r.tick);
    static_m.push_back(NumberOrNull(r.static_clearance_m));
    dynamic_m.push_back(NumberOrNull(r.dynamic_clearance_m));
    v.push_back(r.v_mps);
    omega.push_back(r.omega_radps);
    margin.push_back(NumberOrNull(r.min_cbf_margin));
    solve.push_back(r.planned ? Json(r.solve_ms) : Json(nullptr));
    field.push_back(NumberOrNull(r.field_diff));
    status.push_back(r.status);
    fallback.push_back(r.fell_back());
    truth_static_m.push_back(NumberOrNull(r.truth_static_clearance_m));
    truth_pedestrian_m.push_back(NumberOrNull(r.truth_pedestrian_clearance_m));
  }
  return {{"t", t},
          {"tick", tick},
          {"static_clearance_m", static_m},
          {"dynamic_clearance_m", dynamic_m},
          {"v_mps", v},
          {"omega_radps", omega},
          {"min_cbf_margin", margin},
          {"solve_ms", solve},
          {"field_diff", field},
          {"status", status},
          {"fallback", fallback},
          {"truth_static_clearance_m", truth_static_m},
          {"truth_pedestrian_clearance_m", truth_pedestrian_m}};
}

constexpr const char* kStyle = R"(
body { font-family: DejaVu Sans, sans-serif; margin: 16px 24px; color: #222; }
h1 { font-size: 20px; } h2 { font-size: 16px; margin-top: 24px; }
table.summary td { padding: 2px 12px 2px 0; }
.event { border: 1px solid #ccc; padding: 8px; margin: 8px 0; }
.event img, #frame { max-width: 640px; display: block; margin-top: 6px; }
.cause { margin-left: 16px; } .code { font-family: monospace; color: #800080; }
#scrubber { width: 100%; } #tick-text { font-family: monospace; margin: 6px 0; }
.plots > div { margin: 8px 0; } .near { background: #fff3e0; }
)";

constexpr const char* kScript = R"(
const D = JSON.parse(document.getElementById('report-data').textContent);
const R = D.report, S = D.series, N = S.t.length;
const fmt = (x, d) => (x === null || x === undefined) ? '-' : Number(x).toFixed(d);
const pad = (k) => String(k).padStart(6, '0');
const el = (tag, text, cls) => { const e = document.createElement(tag); if (text !== undefined) e.textContent = text; if (cls) e.className = cls; return e; };

const summary = document.getElementById('summary');
const fd = R.summary.field_divergence, M = R.summary.metrics;
const truth = R.summary.clearance_source === 'ground_truth';
const source = truth ? 'ground truth' : 'map';
[['bag', R.bag], ['planner ticks', R.summary.ticks], ['planned', R.summary.planned],
 ['fallbacks', R.summary.fallbacks], ['near-collision events', R.summary.near_collision_events],
 ['minimum clearance (' + source + ')', fmt(R.summary.min_clearance_m, 3) + ' m at ' + fmt(R.summary.min_clearance_s, 2) + ' s'],
 ['field divergence (max |cmd diff|)', fd === null ? 'no field record' : String(fd.max_cmd_diff)],
 ['metrics (Table I)', ''],
 ['minimum distance to obstacles', M.ground_truth ? fmt(M.min_obstacle_distance_m, 3) + ' m' : 'no ground truth'],
 ['path length', fmt(M.path_length_m, 2) + ' m'],
 ['smoothness', fmt(M.smoothness_per_m2, 3) + ' 1/m\u00b2'],
 ['time to goal', M.time_to_goal_s === null ? 'goal not reached' : fmt(M.time_to_goal_s, 2) + ' s'],
 ['success', M.success === null ? 'no ground truth' : (M.success ? 'yes' : 'no') + ' (goal ' +
  (M.goal_reached ? 'reached' : 'not reached') + ', ' + M.contacts + ' contact(s))']].forEach(([k, v]) => {
  const row = summary.insertRow(); row.insertCell().textContent = k; row.insertCell().textContent = v;
});

const events = document.getElementById('events');
if (R.events.length === 0) events.appendChild(el('p', 'No near-collision event.'));
R.events.forEach((e, i) => {
  const box = el('div', undefined, 'event');
  const obstacle = e.obstacle.kind + (e.obstacle.name === null ? '' : ' ' + e.obstacle.name) +
                   (e.obstacle.track_id === null ? '' : ' track #' + e.obstacle.track_id);
  box.appendChild(el('b', 'Event ' + (i + 1) + ': ' + fmt(e.start_s, 2) + ' to ' + fmt(e.end_s, 2) + ' s, worst at ' +
                          fmt(e.worst_s, 2) + ' s (tick ' + e.worst_tick + '): clearance ' + fmt(e.min_clearance_m, 3) +
                          ' m (' + e.clearance_source.replace('_', ' ') + ') to ' + obstacle));
  e.causes.forEach((c) => { const p = el('div', undefined, 'cause'); p.appendChild(el('span', c.code, 'code'));
                            p.appendChild(document.createTextNode(': ' + c.evidence)); box.appendChild(p); });
  if (e.frame) { const img = el('img'); img.src = e.frame; img.alt = 'tick ' + e.worst_tick; box.appendChild(img); }
  const go = el('button', 'show tick ' + e.worst_tick); go.onclick = () => show(S.tick.indexOf(e.worst_tick));
  box.appendChild(go);
  events.appendChild(box);
});

const plots = [];
// y_max, when given, caps the y axis: what lies above it is off the plot.
function plot(title, series, unit, y_max) {
  const holder = el('div'); document.getElementById('plots').appendChild(holder);
  const colours = ['#0000ff', '#800080', '#00a000', '#e07000'];
  const y = y_max === undefined ? {} : { range: (u, lo, hi) => [Math.min(0, lo), Math.min(hi, y_max)] };
  const opts = { title: title, width: Math.min(1100, window.innerWidth - 60), height: 180,
                 scales: { x: { time: false }, y: y }, axes: [{ label: 'bag time, s' }, { label: unit }],
                 series: [{}].concat(series.map((s, i) => ({ label: s[0], stroke: colours[i], width: 1.5 }))),
                 cursor: { drag: { x: false, y: false } } };
  const u = new uPlot(opts, [S.t].concat(series.map((s) => s[1])), holder);
  u.over.addEventListener('click', () => { if (u.cursor.idx !== null) show(u.cursor.idx); });
  plots.push(u);
}
// Near-collisions happen within a metre or two: clearances beyond 3 m are off the plot.
plot('Clearance of the footprint to the nearest obstacle (up to 3 m)',
     [['map static', S.static_clearance_m], ['map dynamic', S.dynamic_clearance_m]]
     .concat(truth ? [['true static', S.truth_static_clearance_m], ['true pedestrian', S.truth_pedestrian_clearance_m]] : []), 'm', 3);
plot('Replayed command', [['v (m/s)', S.v_mps], ['omega (rad/s)', S.omega_radps]], 'm/s, rad/s');
plot('Smallest CBF margin h(x_k+1) - (1 - gamma) h(x_k)', [['margin', S.min_cbf_margin]], '');
plot('Solve time (wall)', [['solve', S.solve_ms]], 'ms');
plot('Difference from the field command', [['|replayed - field|', S.field_diff]], 'm/s or rad/s');

const scrubber = document.getElementById('scrubber');
scrubber.max = Math.max(0, N - 1);
function show(i) {
  if (!(i >= 0 && i < N)) return;
  scrubber.value = i;
  const t = S.t[i];
  document.getElementById('tick-text').textContent =
      'tick ' + S.tick[i] + ' at ' + fmt(t, 3) + ' s: ' + S.status[i] + (S.fallback[i] ? ' (fallback)' : '') +
      ', v ' + fmt(S.v_mps[i], 3) + ' m/s, omega ' + fmt(S.omega_radps[i], 3) + ' rad/s, clearance static ' +
      fmt(S.static_clearance_m[i], 3) + ' m, dynamic ' + fmt(S.dynamic_clearance_m[i], 3) + ' m' +
      (truth ? ', true static ' + fmt(S.truth_static_clearance_m[i], 3) + ' m, pedestrian ' +
               fmt(S.truth_pedestrian_clearance_m[i], 3) + ' m' : '') + ', CBF margin ' + fmt(S.min_cbf_margin[i], 4);
  const near = R.events.filter((e) => t >= e.start_s - 1 && t <= e.end_s + 1);
  document.getElementById('tick-events').textContent = near.length === 0 ? 'no event near this tick' :
      near.map((e) => 'event at ' + fmt(e.worst_s, 2) + ' s: ' + e.causes.map((c) => c.code).join(', ')).join('; ');
  const frame = document.getElementById('frame');
  if (D.frames) { frame.src = 'frames/' + pad(S.tick[i]) + '.png'; frame.alt = 'tick ' + S.tick[i]; }
  plots.forEach((u) => u.setCursor({ left: u.valToPos(t, 'x'), top: 10 }));
}
scrubber.addEventListener('input', () => show(Number(scrubber.value)));
const m = /tick=(\d+)/.exec(location.hash);
const first = m ? Math.max(0, S.tick.indexOf(Number(m[1]))) : 0;
show(first);
// Once uPlot has laid its plots out, their cursors can be placed too.
setTimeout(() => { show(first); document.body.setAttribute('data-ready', 'yes'); }, 0);
)";

}  // namespace

void WriteReportHtml(const std::string& path, const std::string& bag_path, const ReplaySummary& summary,
                     const std::vector<TickRecord>& records, const std::vector<NearCollisionEvent>& events) {
  const std::string bag = std::filesystem::path(bag_path).filename().string();
  const std::string head = internal::UplotPageHead("pccbf report: " + bag, kStyle, "report.html");
  const Json data = {{"report", ReportJson(bag_path, summary, records, events)},
                     {"series", Series(summary, records)},
                     {"frames", !summary.pictures.frames_dir.empty()}};
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << head
      << "<h1>pccbf replay report: " << bag << "</h1>\n<table class=\"summary\" id=\"summary\"></table>\n"
      << "<h2>Near-collision events</h2>\n<div id=\"events\"></div>\n"
      << "<h2>Tick</h2>\n<input type=\"range\" id=\"scrubber\" min=\"0\" value=\"0\" step=\"1\">\n"
      << "<div id=\"tick-text\"></div>\n<div id=\"tick-events\"></div>\n<img id=\"frame\" alt=\"\">\n"
      << "<h2>Plots against bag time</h2>\n<div class=\"plots\" id=\"plots\"></div>\n"
      << "<script id=\"report-data\" type=\"application/json\">" << internal::ScriptSafe(data.dump()) << "</script>\n"
      << "<script>" << kScript << "</script>\n</body></html>\n";
  file.Commit();
}

}  // namespace pccbf::analysis
