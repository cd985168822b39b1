#include "analysis/sweep_manifest.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace pccbf::analysis {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr int kSchemaVersion = 1;
constexpr const char* kManifestName = "manifest.json";

std::string ManifestPath(const std::string& sweep_dir) { return (fs::path(sweep_dir) / kManifestName).string(); }

}  // namespace

SweepManifest PlanSweep(const std::vector<std::string>& bags, const std::vector<TimeNs>& bag_start_ns,
                        const ParameterRequest& baseline, const std::string& timing,
                        const std::vector<std::string>& sets, const std::vector<std::string>& sweeps,
                        const std::string& golden_dir, int mem_mb, const std::string& pccbf_version) {
  PCCBF_THROW_UNLESS(!bags.empty(), kConfig, "sweep plan: no bag; give bags or --bags-from LIST");
  PCCBF_DEMAND(bag_start_ns.size() == bags.size());
  SweepManifest manifest;
  manifest.pccbf_version = pccbf_version;
  manifest.baseline = baseline;
  manifest.timing = timing;
  manifest.mem_mb = mem_mb;
  manifest.variants = PlanWhatIfRuns(sets, sweeps, "");
  std::map<std::string, int> stems;
  for (std::size_t b = 0; b < bags.size(); ++b) {
    const std::string& bag = bags[b];
    std::string name = fs::path(bag).stem().string();
    const int seen = ++stems[name];
    if (seen > 1) name += "-" + std::to_string(seen);
    for (const WhatIfRun& variant : manifest.variants) {
      SweepItem item;
      item.index = static_cast<int>(manifest.items.size());
      item.bag = fs::absolute(bag).lexically_normal().string();
      item.bag_name = name;
      item.bag_start_ns = bag_start_ns[b];
      item.variant = variant.name;
      item.assignments = variant.assignments;
      item.out = (fs::path("items") / name / variant.name).generic_string();
      if (!golden_dir.empty()) {
        item.golden =
            fs::absolute(fs::path(golden_dir) / (fs::path(bag).stem().string() + ".json")).lexically_normal().string();
      }
      manifest.items.push_back(item);
    }
  }
  return manifest;
}

std::vector<std::string> LayerArgumentsOf(const SweepManifest& manifest, const SweepItem& item) {
  return LayerArguments(manifest.baseline, manifest.timing, item.assignments);
}

void WriteSweepManifest(const std::string& sweep_dir, const SweepManifest& manifest) {
  Json variants = Json::array();
  for (const WhatIfRun& v : manifest.variants) variants.push_back({{"name", v.name}, {"assignments", v.assignments}});
  Json items = Json::array();
  for (const SweepItem& i : manifest.items) {
    items.push_back({{"index", i.index},
                     {"bag", i.bag},
                     {"bag_name", i.bag_name},
                     {"bag_start_ns", i.bag_start_ns},
                     {"variant", i.variant},
                     {"assignments", i.assignments},
                     {"out", i.out},
                     {"golden", i.golden.empty() ? Json(nullptr) : Json(i.golden)}});
  }
  const Json json = {{"schema_version", kSchemaVersion},
                     {"pccbf_version", manifest.pccbf_version},
                     {"baseline",
                      {{"profiles", manifest.baseline.profiles},
                       {"config_files", manifest.baseline.config_files},
                       {"sets", manifest.baseline.sets},
                       {"timing", manifest.timing}}},
                     {"variants", variants},
                     {"mem_mb", manifest.mem_mb},
                     {"items", items}};
  AtomicFile file(ManifestPath(sweep_dir));
  file.stream() << json.dump(2) << "\n";
  file.Commit();
}

SweepManifest ReadSweepManifest(const std::string& sweep_dir) {
  const std::string path = ManifestPath(sweep_dir);
  std::ifstream in(path);
  PCCBF_THROW_UNLESS(in.good(), kInput,
                     path + ": missing; make it with `pccbf sweep plan ... --out " + sweep_dir + "`");
  const Json json = Json::parse(in, nullptr, false);
  PCCBF_THROW_UNLESS(!json.is_discarded() && json.value("schema_version", 0) == kSchemaVersion, kInput,
                     path + ": not a pccbf sweep manifest of schema_version " + std::to_string(kSchemaVersion));
  SweepManifest manifest;
  try {
    manifest.pccbf_version = json.at("pccbf_version").get<std::string>();
    const Json& b = json.at("baseline");
    manifest.baseline.profiles = b.at("profiles").get<std::vector<std::string>>();
    manifest.baseline.config_files = b.at("config_files").get<std::vector<std::string>>();
    manifest.baseline.sets = b.at("sets").get<std::vector<std::string>>();
    manifest.timing = b.at("timing").get<std::string>();
    for (const Json& v : json.at("variants")) {
      manifest.variants.push_back(
          {v.at("name").get<std::string>(), v.at("assignments").get<std::vector<std::string>>(), ""});
    }
    manifest.mem_mb = json.at("mem_mb").get<int>();
    for (const Json& i : json.at("items")) {
      SweepItem item;
      item.index = i.at("index").get<int>();
      item.bag = i.at("bag").get<std::string>();
      item.bag_name = i.at("bag_name").get<std::string>();
      item.bag_start_ns = i.at("bag_start_ns").get<TimeNs>();
      item.variant = i.at("variant").get<std::string>();
      item.assignments = i.at("assignments").get<std::vector<std::string>>();
      item.out = i.at("out").get<std::string>();
      item.golden = i.at("golden").is_null() ? "" : i.at("golden").get<std::string>();
      PCCBF_THROW_UNLESS(
          item.index == static_cast<int>(manifest.items.size()), kInput,
          path + ": item " + std::to_string(manifest.items.size()) + " has index " + std::to_string(item.index));
      manifest.items.push_back(item);
    }
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(path + ": malformed manifest: " + e.what());
  }
  return manifest;
}

namespace {

std::string ResultPath(const std::string& sweep_dir, const SweepItem& item) {
  return (fs::path(sweep_dir) / item.out / "item.json").string();
}

}  // namespace

void WriteSweepItemResult(const std::string& sweep_dir, const SweepItem& item, const SweepItemResult& result) {
  const Json json = {
      {"index", item.index},
      {"regress_exit_code", result.regress_exit_code < 0 ? Json(nullptr) : Json(result.regress_exit_code)}};
  AtomicFile file(ResultPath(sweep_dir, item));
  file.stream() << json.dump(2) << "\n";
  file.Commit();
}

bool ReadSweepItemResult(const std::string& sweep_dir, const SweepItem& item, SweepItemResult* result) {
  std::ifstream in(ResultPath(sweep_dir, item));
  if (!in.good()) return false;
  const Json json = Json::parse(in, nullptr, false);
  if (json.is_discarded() || json.value("index", -1) != item.index || !json.contains("regress_exit_code")) return false;
  result->regress_exit_code = json["regress_exit_code"].is_null() ? -1 : json["regress_exit_code"].get<int>();
  return true;
}

}  // namespace pccbf::analysis
