#include "common/params/dump.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pccbf::params {
namespace {

const char* TypeName(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "integer";
    case ParamType::kDouble: return "number";
    case ParamType::kString: return "string";
    case ParamType::kChoice: return "choice";
  }
  return "";
}

nlohmann::json TypedValue(const ParamEntry& entry) {
  switch (entry.type()) {
    case ParamType::kBool: return entry.BoolValue();
    case ParamType::kInt: return static_cast<int>(entry.NumericValue());
    case ParamType::kDouble: return entry.NumericValue();
    case ParamType::kString:
    case ParamType::kChoice: return entry.ValueText();
  }
  return nullptr;
}

nlohmann::json Bound(const ParamEntry& entry, double bound) {
  if (!entry.has_range() || std::isinf(bound)) return nullptr;
  if (entry.type() == ParamType::kInt) return static_cast<long long>(bound);
  return bound;
}

// Splits "a.b.c" into {"a", "b", "c"}.
std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::istringstream in(key);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  return parts;
}

}  // namespace

std::string FormatText(const ParamTable& table) {
  std::size_t width = 0;
  for (const ParamEntry& entry : table.entries()) width = std::max(width, entry.key().size());
  std::string text;
  for (const ParamEntry& entry : table.entries()) {
    text += entry.key() + std::string(width - entry.key().size(), ' ') + " = ";
    text += entry.type() == ParamType::kString ? "\"" + entry.ValueText() + "\"" : entry.ValueText();
    const std::string unit = UnitSymbol(entry.unit());
    if (!unit.empty()) text += "  [" + unit + "]";
    text += "  (" + entry.source() + ")  \u2014 " + entry.doc() + "\n";
  }
  return text;
}

std::string FormatJson(const ParamTable& table, const std::vector<std::string>& profiles) {
  nlohmann::json root = nlohmann::json::object();
  for (const ParamEntry& entry : table.entries()) {
    nlohmann::json item;
    item["value"] = TypedValue(entry);
    item["type"] = TypeName(entry.type());
    item["unit"] = UnitSymbol(entry.unit());
    item["min"] = Bound(entry, entry.range().min);
    item["max"] = Bound(entry, entry.range().max);
    item["min_exclusive"] = entry.has_range() && entry.range().min_exclusive;
    item["max_exclusive"] = entry.has_range() && entry.range().max_exclusive;
    if (entry.type() == ParamType::kChoice) item["choices"] = entry.choices();
    item["doc"] = entry.doc();
    item["source"] = entry.source();
    root[entry.key()] = std::move(item);
  }
  root["profiles"] = profiles;
  return root.dump(2) + "\n";
}

std::string FormatYaml(const ParamTable& table) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  std::vector<std::string> open;  // The sections currently open, outermost first.
  for (const ParamEntry& entry : table.entries()) {
    std::vector<std::string> parts = SplitKey(entry.key());
    const std::string leaf = parts.back();
    parts.pop_back();
    std::size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) ++common;
    for (; open.size() > common; open.pop_back()) out << YAML::EndMap;
    for (; open.size() < parts.size(); open.push_back(parts[open.size()])) {
      out << YAML::Key << parts[open.size()] << YAML::Value << YAML::BeginMap;
    }
    out << YAML::Key << leaf << YAML::Value;
    if (entry.type() == ParamType::kString) {
      out << YAML::DoubleQuoted << entry.ValueText();
    } else {
      out << entry.ValueText();
    }
    out << YAML::Comment(entry.doc());
  }
  for (; !open.empty(); open.pop_back()) out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace pccbf::params
