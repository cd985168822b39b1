#include "analysis/golden.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "analysis/internal/unknown_numbers.hpp"
#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace pccbf::analysis {
namespace {

using Json = nlohmann::ordered_json;
using internal::KnownOrNan;
using internal::NumberOrNull;

constexpr int kSchemaVersion = 1;

// A number of the file, NaN for null.
double NumberOf(const Json& tick, const char* key, const std::string& where) {
  const Json& value = tick.at(key);
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  PCCBF_THROW_UNLESS(value.is_number(), kInput, where + ": '" + key + "' must be a number or null");
  return value.get<double>();
}

std::string Text(double value) { return std::isfinite(value) ? fmt::format("{:.17g}", value) : "null"; }

}  // namespace

GoldenTick GoldenTickOf(const PlannerTick& tick) {
  GoldenTick g;
  g.time_ns = tick.time_ns;
  g.planned = tick.planned;
  g.status = pipeline::SolveStatusName(tick.plan.status);
  g.iterations = tick.plan.iterations;
  g.v_mps = KnownOrNan(tick.command.linear_mps);
  g.omega_radps = KnownOrNan(tick.command.angular_radps);
  g.static_risk_points = tick.figures.num_static_risk_points;
  g.dynamic_risk_points = tick.figures.num_dynamic_risk_points;
  g.cbf_rows = tick.figures.num_cbf_rows;
  g.min_cbf_margin = KnownOrNan(tick.figures.min_cbf_margin);
  g.static_distance_m = KnownOrNan(tick.figures.static_distance_m);
  g.dynamic_distance_m = KnownOrNan(tick.figures.dynamic_distance_m);
  return g;
}

void WriteGolden(const std::string& path, const GoldenRecord& record, bool overwrite) {
  PCCBF_THROW_UNLESS(overwrite || !std::filesystem::exists(path), kConfig,
                     path + " exists; pass --update to overwrite the golden");
  Json ticks = Json::array();
  for (const GoldenTick& t : record.ticks) {
    ticks.push_back({{"bag_time_ns", t.time_ns},
                     {"planned", t.planned},
                     {"status", t.status},
                     {"iterations", t.iterations},
                     {"v_mps", NumberOrNull(t.v_mps)},
                     {"omega_radps", NumberOrNull(t.omega_radps)},
                     {"static_risk_points", t.static_risk_points},
                     {"dynamic_risk_points", t.dynamic_risk_points},
                     {"cbf_rows", t.cbf_rows},
                     {"min_cbf_margin", NumberOrNull(t.min_cbf_margin)},
                     {"static_distance_m", NumberOrNull(t.static_distance_m)},
                     {"dynamic_distance_m", NumberOrNull(t.dynamic_distance_m)}});
  }
  const Json document = {{"schema_version", kSchemaVersion}, {"bag", record.bag}, {"ticks", ticks}};
  AtomicFile file(path);
  file.stream() << document.dump(1) << "\n";
  file.Commit();
}

GoldenRecord ReadGolden(const std::string& path) {
  std::ifstream in(path);
  PCCBF_THROW_UNLESS(in.good(), kInput, path + ": cannot read the golden file");
  Json document;
  try {
    document = Json::parse(in);
  } catch (const Json::exception& e) {
    ThrowInputError(path + ": not JSON: " + e.what());
  }
  try {
    PCCBF_THROW_UNLESS(document.at("schema_version") == kSchemaVersion, kInput,
                       path + ": schema_version " + document.at("schema_version").dump() + ", expected 1");
    GoldenRecord record;
    record.bag = document.at("bag").get<std::string>();
    std::size_t index = 0;
    for (const Json& t : document.at("ticks")) {
      const std::string where = path + ": ticks[" + std::to_string(index++) + "]";
      GoldenTick g;
      g.time_ns = t.at("bag_time_ns").get<TimeNs>();
      g.planned = t.at("planned").get<bool>();
      g.status = t.at("status").get<std::string>();
      g.iterations = t.at("iterations").get<int>();
      g.v_mps = NumberOf(t, "v_mps", where);
      g.omega_radps = NumberOf(t, "omega_radps", where);
      g.static_risk_points = t.at("static_risk_points").get<int>();
      g.dynamic_risk_points = t.at("dynamic_risk_points").get<int>();
      g.cbf_rows = t.at("cbf_rows").get<int>();
      g.min_cbf_margin = NumberOf(t, "min_cbf_margin", where);
      g.static_distance_m = NumberOf(t, "static_distance_m", where);
      g.dynamic_distance_m = NumberOf(t, "dynamic_distance_m", where);
      record.ticks.push_back(g);
    }
    return record;
  } catch (const Json::exception& e) {
    ThrowInputError(path + ": not a pccbf golden of schema 1: " + e.what());
  }
}

std::optional<GoldenDifference> CompareWithGolden(const GoldenRecord& golden, const GoldenRecord& replayed,
                                                  const GoldenTolerances& tolerances) {
  const std::size_t common = std::min(golden.ticks.size(), replayed.ticks.size());
  for (std::size_t i = 0; i < common; ++i) {
    const GoldenTick& g = golden.ticks[i];
    const GoldenTick& r = replayed.ticks[i];
    GoldenDifference d;
    d.tick = i;
    d.time_ns = g.time_ns;
    const auto exact = [&](const char* quantity, const std::string& a, const std::string& b) {
      if (a == b) return false;
      d.quantity = quantity;
      d.golden = a;
      d.replayed = b;
      return true;
    };
    const auto close = [&](const char* quantity, double a, double b) {
      if (std::isnan(a) && std::isnan(b)) return false;  // Both unknown.
      const double difference = std::abs(b - a);
      if (std::isfinite(difference) &&
          difference <= tolerances.abs_tolerance + tolerances.rel_tolerance * std::abs(a)) {
        return false;
      }
      d.quantity = quantity;
      d.golden = Text(a);
      d.replayed = Text(b);
      d.difference = std::isfinite(difference) ? difference : std::numeric_limits<double>::infinity();
      return true;
    };
    if (exact("bag_time_ns", std::to_string(g.time_ns), std::to_string(r.time_ns)) ||
        exact("planned", g.planned ? "true" : "false", r.planned ? "true" : "false") ||
        exact("status", g.status, r.status) || close("v_mps", g.v_mps, r.v_mps) ||
        close("omega_radps", g.omega_radps, r.omega_radps) ||
        exact("iterations", std::to_string(g.iterations), std::to_string(r.iterations)) ||
        exact("static_risk_points", std::to_string(g.static_risk_points), std::to_string(r.static_risk_points)) ||
        exact("dynamic_risk_points", std::to_string(g.dynamic_risk_points), std::to_string(r.dynamic_risk_points)) ||
        exact("cbf_rows", std::to_string(g.cbf_rows), std::to_string(r.cbf_rows)) ||
        close("min_cbf_margin", g.min_cbf_margin, r.min_cbf_margin) ||
        close("static_distance_m", g.static_distance_m, r.static_distance_m) ||
        close("dynamic_distance_m", g.dynamic_distance_m, r.dynamic_distance_m)) {
      return d;
    }
  }
  if (golden.ticks.size() == replayed.ticks.size()) return std::nullopt;
  GoldenDifference d;
  d.tick = common;
  d.time_ns = common < golden.ticks.size() ? golden.ticks[common].time_ns : replayed.ticks[common].time_ns;
  d.quantity = "ticks";
  d.golden = std::to_string(golden.ticks.size());
  d.replayed = std::to_string(replayed.ticks.size());
  d.difference = std::abs(static_cast<double>(golden.ticks.size()) - static_cast<double>(replayed.ticks.size()));
  return d;
}

}  // namespace pccbf::analysis
