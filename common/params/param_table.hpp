#pragma once

/// @file
/// A flat view of a parameter tree: one ParamEntry per leaf field, keyed by its full dotted
/// key (`mpc.horizon`), with its type, unit, valid range, doc line and the layer its current
/// value came from. A table is built by running a root struct's `Serialize` visitor
/// (param_spec.hpp) over a TableBuilder; every other operation (YAML load and dump, `--set`,
/// text and JSON output) works on the table, so a config lists its fields exactly once.
///
/// Ownership: a table holds pointers into the root struct it was built from. It stays valid
/// while that struct lives at the same address; build a new table after copying or moving it.
///
/// @code
///   Parameters parameters;                      // any struct with a Serialize visitor
///   ParamTable table = ParamTable::Of(&parameters);
///   table.FindOrThrow("mpc.horizon", "--set").SetFromText("20", "--set mpc.horizon=20");
/// @endcode

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/params/param_spec.hpp"

namespace pccbf::params {

/// The value type of one parameter.
enum class ParamType { kBool, kInt, kDouble, kString, kChoice };

/// The source label of a value nobody has set: the built-in default.
inline constexpr const char* kDefaultSource = "default";

/// One leaf parameter: a typed pointer to the field plus its description.
class ParamEntry {
 public:
  const std::string& key() const { return key_; }
  ParamType type() const { return type_; }
  /// Unit of a number; Unit::kNone for bools, strings and choices.
  Unit unit() const { return unit_; }
  /// Valid range of a number (meaningless for other types; see has_range()).
  const Range& range() const { return range_; }
  bool has_range() const { return type_ == ParamType::kInt || type_ == ParamType::kDouble; }
  const std::string& doc() const { return doc_; }
  /// The allowed names of a choice parameter, in declaration order; empty otherwise.
  const std::vector<std::string>& choices() const { return choice_names_; }
  /// Where the current value came from: "default", "profile:NAME", "file:PATH:LINE", "--set".
  const std::string& source() const { return source_; }
  void set_source(std::string source) { source_ = std::move(source); }

  /// The value as text: `20`, `0.7` (shortest round-trip form), `true`, `squared`, or the string.
  std::string ValueText() const;
  /// What the value must look like, for messages: "an integer", "a number", "true or false",
  /// "a string", "one of squared|linear".
  std::string ExpectedText() const;
  /// Current numeric value (ints and doubles; bools as 0/1; choices as their index).
  double NumericValue() const;
  bool BoolValue() const;

  /// Parses `text` as this parameter's type, checks its range and stores it.
  /// @param where prefix of the error message: the file and line, or the `--set` argument.
  /// @throws pccbf::Error (kConfig) "<where>: <key> expects an integer, got '2.5'" for a wrong
  ///   type, "<where>: <key> = -3 is out of range [1, 200]" for a value outside the range, or
  ///   "<where>: <key> expects one of squared|linear, got 'quad'" for an unknown choice.
  void SetFromText(const std::string& text, const std::string& where);

 private:
  friend class TableBuilder;
  std::string key_;
  ParamType type_ = ParamType::kDouble;
  Unit unit_ = Unit::kNone;
  Range range_{0.0, 0.0};
  std::string doc_;
  std::string source_ = kDefaultSource;
  bool* bool_ = nullptr;
  int* int_ = nullptr;
  double* double_ = nullptr;
  std::string* string_ = nullptr;
  std::vector<std::string> choice_names_;
  std::function<int()> get_choice_;            // Index of the current value in choice_names_.
  std::function<void(int)> set_choice_;
};

/// The table of all leaf parameters of a tree, in Serialize order.
class ParamTable {
 public:
  /// Builds the table of `root` (not owned; see the ownership note above).
  template <typename Root>
  static ParamTable Of(Root* root);

  const std::vector<ParamEntry>& entries() const { return entries_; }
  /// The entry for a full dotted key, or nullptr.
  ParamEntry* Find(const std::string& key);
  const ParamEntry* Find(const std::string& key) const;
  /// True if `key` names a section (a prefix of other keys), like `mpc` or `camera.extrinsic`.
  bool IsSection(const std::string& key) const;
  /// The entry for `key`.
  /// @throws pccbf::Error (kConfig) "<where>: unknown key 'mpc.horizn'; did you mean
  ///   'mpc.horizon'?" when there is none.
  ParamEntry& FindOrThrow(const std::string& key, const std::string& where);
  /// Checks every number against its range (values set in code bypass SetFromText).
  /// @throws pccbf::Error (kConfig) "invalid parameter: <key> = <value> is out of range <range>".
  void CheckRanges() const;
  /// All full keys, in Serialize order.
  std::vector<std::string> Keys() const;

 private:
  friend class TableBuilder;
  std::vector<ParamEntry> entries_;
  std::map<std::string, std::size_t> index_;
};

/// The archive that a Serialize visitor runs on to fill a ParamTable; see param_spec.hpp for
/// the calls. Keys and docs must outlive nothing: they are copied.
class TableBuilder {
 public:
  explicit TableBuilder(ParamTable* table) : table_(table) {}

  void Visit(const char* key, double* value, Unit unit, Range range, const char* doc);
  void Visit(const char* key, int* value, Unit unit, Range range, const char* doc);
  void Visit(const char* key, bool* value, const char* doc);
  void Visit(const char* key, std::string* value, const char* doc);

  template <typename Enum>
  void Visit(const char* key, Enum* value, Choices<Enum> choices, const char* doc) {
    ParamEntry entry = Start(key, ParamType::kChoice, doc);
    std::vector<Enum> values;
    for (const Choice<Enum>& choice : choices) {
      entry.choice_names_.emplace_back(choice.name);
      values.push_back(choice.value);
    }
    entry.get_choice_ = [value, values]() {
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (values[i] == *value) return static_cast<int>(i);
      }
      return -1;
    };
    entry.set_choice_ = [value, values](int index) { *value = values[static_cast<std::size_t>(index)]; };
    Add(std::move(entry));
  }

  /// A nested struct with its own Serialize, whose keys go under `key.`.
  template <typename Config>
  void Section(const char* key, Config* config) {
    const std::size_t restore = prefix_.size();
    prefix_ += key;
    prefix_ += '.';
    config->Serialize(this);
    prefix_.resize(restore);
  }

 private:
  ParamEntry Start(const char* key, ParamType type, const char* doc) const;
  void Add(ParamEntry entry);
  // A number: exactly one of `real` and `integer` is set.
  void AddNumber(const char* key, double* real, int* integer, Unit unit, Range range, const char* doc);

  ParamTable* table_;
  std::string prefix_;
};

template <typename Root>
ParamTable ParamTable::Of(Root* root) {
  ParamTable table;
  TableBuilder builder(&table);
  root->Serialize(&builder);
  return table;
}

/// The unit's symbol as printed in docs and dumps: "m", "s", "m/s", "" for kNone.
const char* UnitSymbol(Unit unit);
/// A range as text: "[1, 200]", "(0, 1]", "[0, +inf)".
std::string RangeText(const Range& range);
/// A number in its shortest round-trip form: 0.7, 30, 1e-08.
std::string NumberText(double value);

}  // namespace pccbf::params
