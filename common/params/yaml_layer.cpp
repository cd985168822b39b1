#include "common/params/yaml_layer.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/error.hpp"

namespace pccbf::params {
namespace {

// 1-based line of a node, falling back to `fallback` when yaml-cpp has no mark for it.
int LineOf(const YAML::Node& node, int fallback) {
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : fallback;
}

const char* KindName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Null: return "no value";
    default: return "a value";
  }
}

// Index in table.Keys() of the first key under section `section`.
std::size_t FirstKeyIndex(const ParamTable& table, const std::string& section) {
  const std::vector<std::string> keys = table.Keys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].compare(0, section.size() + 1, section + ".") == 0) return i;
  }
  return 0;
}

class YamlWalker {
 public:
  YamlWalker(const LayerOrigin& origin, ParamTable* table) : origin_(origin), table_(table) {}

  std::string Where(int line) const { return origin_.name + ":" + std::to_string(line); }

  // Applies every key of the mapping `node`, whose keys lie under `prefix` ("" at the top).
  void Walk(const YAML::Node& node, const std::string& prefix) {
    for (const auto& item : node) {
      const int key_line = LineOf(item.first, 0);
      if (!item.first.IsScalar()) {
        ThrowConfigError(Where(key_line) + ": a key must be a plain name, got " +
                         KindName(item.first));
      }
      const std::string key = prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar();
      const YAML::Node& value = item.second;
      // A missing value has its mark where parsing resumed; the key names the line people see.
      const int value_line = value.IsNull() ? key_line : LineOf(value, key_line);
      if (ParamEntry* entry = table_->Find(key)) {
        if (!value.IsScalar()) {
          ThrowConfigError(Where(value_line) + ": " + key + " expects " + entry->ExpectedText() +
                           ", got " + KindName(value));
        }
        entry->SetFromText(value.Scalar(), Where(value_line));
        entry->set_source(origin_.source_has_line
                              ? origin_.source + ":" + std::to_string(value_line)
                              : origin_.source);
      } else if (value.IsMap()) {
        Walk(value, key);
      } else if (table_->IsSection(key)) {
        if (!value.IsNull()) {
          ThrowConfigError(Where(value_line) + ": " + key +
                           " is a section; expected a mapping of its keys, got " + KindName(value));
        }
      } else {
        table_->FindOrThrow(key, Where(key_line));
      }
    }
  }

 private:
  const LayerOrigin& origin_;
  ParamTable* table_;
};

}  // namespace

void ApplyYamlText(const std::string& text, const LayerOrigin& origin, ParamTable* table) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // Translate the parser's exception into our one-line configuration error.
    ThrowConfigError(origin.name + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " +
                     e.msg);
  }
  if (root.IsNull()) return;
  YamlWalker walker(origin, table);
  if (!root.IsMap()) {
    ThrowConfigError(walker.Where(LineOf(root, 1)) +
                     ": expected a mapping of parameter sections at the top level, got " +
                     KindName(root));
  }
  walker.Walk(root, "");
}

void ApplyYamlFile(const std::string& path, ParamTable* table) {
  std::ifstream in(path, std::ios::binary);
  std::error_code error;
  // A missing or unreadable file is unusable input (exit 1, as for a bag); what it says is config.
  if (!std::filesystem::exists(path, error)) ThrowInputError(path + ": no such config file; check the path");
  if (!std::filesystem::is_regular_file(path, error) || !in) ThrowInputError(path + ": cannot read the config file");
  std::ostringstream text;
  text << in.rdbuf();
  ApplyYamlText(text.str(), LayerOrigin{path, "file:" + path, true}, table);
}

void ApplySetAssignment(const std::string& assignment, ParamTable* table) {
  const std::string where = "--set " + assignment;
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    ThrowConfigError(where + ": expected key=value, e.g. --set mpc.horizon=20");
  }
  const std::string key = assignment.substr(0, equals);
  if (table->IsSection(key)) {
    ThrowConfigError(where + ": " + key + " is a section; set one of its keys, e.g. " +
                     table->Keys()[FirstKeyIndex(*table, key)] + "=...");
  }
  ParamEntry& entry = table->FindOrThrow(key, where);
  entry.SetFromText(assignment.substr(equals + 1), where);
  entry.set_source("--set");
}

}  // namespace pccbf::params
