#include "analysis/sweep_merge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "analysis/internal/unknown_numbers.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/markup.hpp"
#include "common/text_file.hpp"

namespace pccbf::analysis {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using internal::NumberOrNull;

constexpr int kSchemaVersion = 1;

// The solve times (ms) of a finished item's solve_times.csv.
std::vector<double> SolveTimes(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const std::size_t comma = line.rfind(',');
    if (comma != std::string::npos) out.push_back(std::atof(line.c_str() + comma + 1));
  }
  return out;
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<std::size_t>(q * static_cast<double>(values.size())))];
}

double Clearance(const Json& summary) {
  return summary["min_clearance_m"].is_null() ? INFINITY : summary["min_clearance_m"].get<double>();
}

// One bag's finished items, in the manifest's variant order.
struct BagItems {
  std::string name;
  std::string bag;
  TimeNs start_ns = 0;
  std::vector<const SweepItem*> items;
  std::vector<SweepItemResult> results;
};

std::string HtmlPage(const Json& merged, const Json& timing) {
  std::string html =
      "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>pccbf sweep</title>\n<style>\n"
      "body { font-family: DejaVu Sans, sans-serif; margin: 16px 24px; color: #222; }\n"
      "h1 { font-size: 20px; } h2 { font-size: 16px; margin-top: 24px; }\n"
      "table { border-collapse: collapse; } td, th { border: 1px solid #ccc; padding: 3px 10px; }\n"
      "th { background: #f4f4f4; } .regression { background: #ffe0e0; } .code { font-family: monospace; }\n"
      "</style>\n</head><body>\n<h1>pccbf sweep</h1>\n";
  html += fmt::format("<p>{} of {} items finished.</p>\n", merged["finished"].get<int>(), merged["items"].get<int>());
  if (!merged["missing"].empty()) {
    html += "<h2>Missing or failed items</h2>\n<ul>\n";
    for (const Json& m : merged["missing"]) {
      html += fmt::format(
          "<li>item {}: {} / {}: {}</li>\n", m["index"].get<int>(), MarkupEscaped(m["bag_name"].get<std::string>()),
          MarkupEscaped(m["variant"].get<std::string>()), MarkupEscaped(m["log_tail"].get<std::string>()));
    }
    html += "</ul>\n";
  }
  const auto cell = [](const Json& v) {
    if (v.is_null()) return std::string("-");
    if (v.is_number_float()) return fmt::format("{:.4g}", v.get<double>());
    return MarkupEscaped(v.is_string() ? v.get<std::string>() : v.dump());
  };
  html += "<h2>Fleet figures per variant</h2>\n<table>\n<tr><th></th>";
  for (const Json& v : merged["variants"]) {
    std::string what;
    for (const Json& a : v["assignments"]) what += (what.empty() ? "" : ", ") + a.get<std::string>();
    html += fmt::format("<th>{}<div class=\"code\">{}</div></th>", MarkupEscaped(v["name"].get<std::string>()),
                        MarkupEscaped(what.empty() ? "baseline" : what));
  }
  html += "</tr>\n";
  for (const char* key : {"bags", "events", "events_appeared", "events_vanished", "fallbacks", "min_clearance_m",
                          "bags_diverging", "max_dv_mps", "max_domega_radps", "golden_mismatches"}) {
    html += std::string("<tr><td>") + key + "</td>";
    for (const Json& v : merged["variants"]) html += "<td>" + cell(v[key]) + "</td>";
    html += "</tr>\n";
  }
  for (const char* key : {"solve_ms_median", "solve_ms_p95", "solve_ms_max"}) {
    html += std::string("<tr><td>") + key + " (wall)</td>";
    for (const Json& v : timing["variants"]) html += "<td>" + cell(v[key]) + "</td>";
    html += "</tr>\n";
  }
  html +=
      "</table>\n<h2>Per bag, regressions first</h2>\n<table>\n<tr><th>bag</th><th>variant</th><th>events</th>"
      "<th>appear</th><th>vanish</th><th>fallbacks</th><th>min clearance, m</th><th>max |dv|, m/s</th>"
      "<th>golden</th></tr>\n";
  for (const Json& b : merged["bags"]) {
    for (const Json& v : b["variants"]) {
      const Json& d = v["divergence"];
      html += fmt::format(
          "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
          "<td>{}</td><td>{}</td></tr>\n",
          b["regression"].get<bool>() ? " class=\"regression\"" : "", MarkupEscaped(b["name"].get<std::string>()),
          MarkupEscaped(v["name"].get<std::string>()), cell(v["events"]), cell(v["events_appeared"]),
          cell(v["events_vanished"]), cell(v["fallbacks"]), cell(v["min_clearance_m"]),
          d.is_null() ? "-" : cell(d["max_v_mps"]), cell(v["golden"]));
    }
  }
  return html + "</table>\n</body></html>\n";
}

std::string JunitXml(const SweepManifest& manifest, const std::vector<std::string>& failures) {
  int failed = 0;
  for (const std::string& f : failures) failed += !f.empty();
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format("<testsuites name=\"pccbf sweep\" tests=\"{}\" failures=\"{}\">\n", manifest.items.size(), failed);
  out += fmt::format("  <testsuite name=\"pccbf sweep\" tests=\"{}\" failures=\"{}\" errors=\"0\">\n",
                     manifest.items.size(), failed);
  for (const SweepItem& item : manifest.items) {
    out += fmt::format("    <testcase classname=\"pccbf.sweep.{}\" name=\"{}\"", MarkupEscaped(item.bag_name),
                       MarkupEscaped(item.variant));
    const std::string& failure = failures[item.index];
    if (failure.empty()) {
      out += "/>\n";
      continue;
    }
    out += fmt::format(">\n      <failure message=\"{}\">{}</failure>\n    </testcase>\n", MarkupEscaped(failure),
                       MarkupEscaped(failure));
  }
  return out + "  </testsuite>\n</testsuites>\n";
}

void Write(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.stream() << text;
  file.Commit();
}

}  // namespace

SweepMergeSummary MergeSweep(const std::string& sweep_dir, const SweepManifest& manifest,
                             const std::string& junit_path) {
  SweepMergeSummary summary;
  summary.items = static_cast<int>(manifest.items.size());
  std::vector<std::string> failures(manifest.items.size());
  Json missing = Json::array();
  std::vector<BagItems> bags;
  for (const SweepItem& item : manifest.items) {
    if (bags.empty() || bags.back().bag != item.bag)
      bags.push_back({item.bag_name, item.bag, item.bag_start_ns, {}, {}});
    SweepItemResult result;
    if (!ReadSweepItemResult(sweep_dir, item, &result)) {
      const std::string tail = LastLineOf((fs::path(sweep_dir) / item.out / "replay.log").string());
      missing.push_back({{"index", item.index},
                         {"bag_name", item.bag_name},
                         {"variant", item.variant},
                         {"log_tail", tail.empty() ? "not run" : tail}});
      failures[item.index] = "missing or failed: " + (tail.empty() ? std::string("not run") : tail);
      continue;
    }
    ++summary.finished;
    if (result.regress_exit_code == 1) failures[item.index] = "differs from its golden " + item.golden;
    bags.back().items.push_back(&item);
    bags.back().results.push_back(result);
  }

  // Per variant: the fleet figures; per variant and bag: what changed.
  std::map<std::string, Json> fleet;
  std::map<std::string, std::vector<double>> solve_ms;
  for (const WhatIfRun& v : manifest.variants) {
    fleet[v.name] = {{"name", v.name},    {"assignments", v.assignments}, {"bags", 0},
                     {"events", 0},       {"events_appeared", 0},         {"events_vanished", 0},
                     {"fallbacks", 0},    {"min_clearance_m", nullptr},   {"bags_diverging", 0},
                     {"max_dv_mps", 0.0}, {"max_domega_radps", 0.0},      {"golden_mismatches", 0}};
  }
  Json regressions = Json::array(), others = Json::array();
  for (const BagItems& bag : bags) {
    const bool has_baseline = !bag.items.empty() && bag.items.front()->variant == manifest.variants.front().name;
    std::vector<WhatIfRun> runs;
    for (const SweepItem* item : bag.items) {
      runs.push_back({item->variant, item->assignments, (fs::path(sweep_dir) / item->out).string()});
    }
    Json compared = Json::array();
    if (!runs.empty()) {
      // Without its baseline, a bag's variants are compared with the first that finished.
      compared = CompareWhatIfRuns(bag.bag, bag.start_ns, runs)["runs"];
    }
    bool regression = false;
    Json rows = Json::array();
    for (std::size_t i = 0; i < bag.items.size(); ++i) {
      const Json& run = compared[i];
      const SweepItem& item = *bag.items[i];
      const Json& s = run["summary"];
      const int regress = bag.results[i].regress_exit_code;
      const Json divergence = has_baseline ? run["divergence"] : Json(nullptr);
      const Json appeared = has_baseline ? run["events_appeared"] : Json::array();
      const Json vanished = has_baseline ? run["events_vanished"] : Json::array();
      regression = regression || regress == 1 || !appeared.empty();
      rows.push_back({{"name", item.variant},
                      {"events", s["near_collision_events"]},
                      {"events_appeared", appeared.size()},
                      {"events_vanished", vanished.size()},
                      {"fallbacks", s["fallbacks"]},
                      {"min_clearance_m", s["min_clearance_m"]},
                      {"divergence", divergence},
                      {"golden", regress < 0 ? Json(nullptr) : Json(regress == 0 ? "match" : "differs")}});
      Json& f = fleet[item.variant];
      f["bags"] = f["bags"].get<int>() + 1;
      f["events"] = f["events"].get<int>() + s["near_collision_events"].get<int>();
      f["events_appeared"] = f["events_appeared"].get<int>() + static_cast<int>(appeared.size());
      f["events_vanished"] = f["events_vanished"].get<int>() + static_cast<int>(vanished.size());
      f["fallbacks"] = f["fallbacks"].get<int>() + s["fallbacks"].get<int>();
      const double clearance =
          std::min(Clearance(s), f["min_clearance_m"].is_null() ? INFINITY : f["min_clearance_m"].get<double>());
      f["min_clearance_m"] = NumberOrNull(clearance);
      if (!divergence.is_null()) {
        const double dv = divergence["max_v_mps"].get<double>(), domega = divergence["max_omega_radps"].get<double>();
        f["bags_diverging"] = f["bags_diverging"].get<int>() + (dv > 0.0 || domega > 0.0);
        f["max_dv_mps"] = std::max(f["max_dv_mps"].get<double>(), dv);
        f["max_domega_radps"] = std::max(f["max_domega_radps"].get<double>(), domega);
      }
      f["golden_mismatches"] = f["golden_mismatches"].get<int>() + (regress == 1);
      const std::vector<double> times = SolveTimes((fs::path(sweep_dir) / item.out / "solve_times.csv").string());
      solve_ms[item.variant].insert(solve_ms[item.variant].end(), times.begin(), times.end());
    }
    Json entry = {{"name", bag.name}, {"bag", bag.bag}, {"regression", regression}, {"variants", rows}};
    (regression ? regressions : others).push_back(entry);
    summary.regressions += regression;
  }
  Json variants = Json::array(), timing_variants = Json::array();
  for (const WhatIfRun& v : manifest.variants) {
    variants.push_back(fleet[v.name]);
    const std::vector<double>& t = solve_ms[v.name];
    timing_variants.push_back({{"name", v.name},
                               {"solves", t.size()},
                               {"solve_ms_median", NumberOrNull(Percentile(t, 0.5))},
                               {"solve_ms_p95", NumberOrNull(Percentile(t, 0.95))},
                               {"solve_ms_max", NumberOrNull(Percentile(t, 1.0))}});
  }
  Json all_bags = regressions;
  all_bags.insert(all_bags.end(), others.begin(), others.end());
  const Json merged = {{"schema_version", kSchemaVersion},
                       {"pccbf_version", manifest.pccbf_version},
                       {"items", summary.items},
                       {"finished", summary.finished},
                       {"missing", missing},
                       {"variants", variants},
                       {"bags", all_bags}};
  const Json timing = {{"schema_version", kSchemaVersion}, {"variants", timing_variants}};
  Write((fs::path(sweep_dir) / "sweep.json").string(), merged.dump(2) + "\n");
  Write((fs::path(sweep_dir) / "sweep_timing.json").string(), timing.dump(2) + "\n");
  Write((fs::path(sweep_dir) / "sweep.html").string(), HtmlPage(merged, timing));
  Write(junit_path, JunitXml(manifest, failures));
  return summary;
}

}  // namespace pccbf::analysis
