#include "common/params/param_table.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>

#include "common/error.hpp"
#include "common/params/nearest_key.hpp"

namespace pccbf::params {
namespace {

// Parses the whole of `text` as a base-10 integer that fits an int.
bool ParseInt(const std::string& text, int* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long parsed = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || parsed < INT_MIN || parsed > INT_MAX) return false;
  *value = static_cast<int>(parsed);
  return true;
}

// Parses the whole of `text` as a finite number.
bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double parsed = std::strtod(text.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(parsed)) return false;
  *value = parsed;
  return true;
}

bool ParseBool(const std::string& text, bool* value) {
  if (text == "true" || text == "True" || text == "TRUE") {
    *value = true;
    return true;
  }
  if (text == "false" || text == "False" || text == "FALSE") {
    *value = false;
    return true;
  }
  return false;
}

std::string JoinChoices(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : "|") + name;
  return joined;
}

}  // namespace

const char* UnitSymbol(Unit unit) {
  switch (unit) {
    case Unit::kNone: return "";
    case Unit::kRatio: return "ratio";
    case Unit::kProbability: return "probability";
    case Unit::kCount: return "count";
    case Unit::kSteps: return "steps";
    case Unit::kMeters: return "m";
    case Unit::kSquareMeters: return "m^2";
    case Unit::kSeconds: return "s";
    case Unit::kRadians: return "rad";
    case Unit::kMps: return "m/s";
    case Unit::kRadps: return "rad/s";
    case Unit::kHz: return "Hz";
    case Unit::kPixels: return "px";
    case Unit::kPerMeter: return "1/m";
  }
  return "";
}

std::string NumberText(double value) { return fmt::format("{}", value); }

std::string RangeText(const Range& range) {
  const std::string lo = std::isinf(range.min) ? "-inf" : NumberText(range.min);
  const std::string hi = std::isinf(range.max) ? "+inf" : NumberText(range.max);
  const bool lo_open = range.min_exclusive || std::isinf(range.min);
  const bool hi_open = range.max_exclusive || std::isinf(range.max);
  return std::string(lo_open ? "(" : "[") + lo + ", " + hi + (hi_open ? ")" : "]");
}

std::string ParamEntry::ValueText() const {
  switch (type_) {
    case ParamType::kBool: return *bool_ ? "true" : "false";
    case ParamType::kInt: return std::to_string(*int_);
    case ParamType::kDouble: return NumberText(*double_);
    case ParamType::kString: return *string_;
    case ParamType::kChoice: {
      const int index = get_choice_();
      PCCBF_DEMAND(index >= 0);
      return choice_names_[static_cast<std::size_t>(index)];
    }
  }
  return "";
}

std::string ParamEntry::ExpectedText() const {
  switch (type_) {
    case ParamType::kBool: return "true or false";
    case ParamType::kInt: return "an integer";
    case ParamType::kDouble: return "a number";
    case ParamType::kString: return "a string";
    case ParamType::kChoice: return "one of " + JoinChoices(choice_names_);
  }
  return "";
}

double ParamEntry::NumericValue() const {
  switch (type_) {
    case ParamType::kBool: return *bool_ ? 1.0 : 0.0;
    case ParamType::kInt: return *int_;
    case ParamType::kDouble: return *double_;
    case ParamType::kString: return 0.0;
    case ParamType::kChoice: return get_choice_();
  }
  return 0.0;
}

bool ParamEntry::BoolValue() const {
  PCCBF_DEMAND(type_ == ParamType::kBool);
  return *bool_;
}

void ParamEntry::SetFromText(const std::string& text, const std::string& where) {
  const auto fail_type = [&]() {
    ThrowConfigError(where + ": " + key_ + " expects " + ExpectedText() + ", got '" + text + "'");
  };
  const auto check_range = [&](double value) {
    if (!range_.Contains(value)) {
      ThrowConfigError(where + ": " + key_ + " = " + text + " is out of range " +
                       RangeText(range_));
    }
  };
  switch (type_) {
    case ParamType::kBool:
      if (!ParseBool(text, bool_)) fail_type();
      return;
    case ParamType::kInt: {
      int value = 0;
      if (!ParseInt(text, &value)) fail_type();
      check_range(value);
      *int_ = value;
      return;
    }
    case ParamType::kDouble: {
      double value = 0.0;
      if (!ParseDouble(text, &value)) fail_type();
      check_range(value);
      *double_ = value;
      return;
    }
    case ParamType::kString:
      *string_ = text;
      return;
    case ParamType::kChoice:
      for (std::size_t i = 0; i < choice_names_.size(); ++i) {
        if (choice_names_[i] == text) {
          set_choice_(static_cast<int>(i));
          return;
        }
      }
      fail_type();
  }
}

ParamEntry* ParamTable::Find(const std::string& key) {
  const auto found = index_.find(key);
  return found == index_.end() ? nullptr : &entries_[found->second];
}

const ParamEntry* ParamTable::Find(const std::string& key) const {
  const auto found = index_.find(key);
  return found == index_.end() ? nullptr : &entries_[found->second];
}

bool ParamTable::IsSection(const std::string& key) const {
  const std::string prefix = key + ".";
  const auto after = index_.lower_bound(prefix);
  return after != index_.end() && after->first.compare(0, prefix.size(), prefix) == 0;
}

ParamEntry& ParamTable::FindOrThrow(const std::string& key, const std::string& where) {
  ParamEntry* entry = Find(key);
  if (entry == nullptr) {
    ThrowConfigError(where + ": unknown key '" + key + "'; did you mean '" +
                     NearestKey(key, Keys()) + "'?");
  }
  return *entry;
}

void ParamTable::CheckRanges() const {
  for (const ParamEntry& entry : entries_) {
    if (entry.has_range() && !entry.range().Contains(entry.NumericValue())) {
      ThrowConfigError("invalid parameter: " + entry.key() + " = " + entry.ValueText() +
                       " is out of range " + RangeText(entry.range()));
    }
  }
}

std::vector<std::string> ParamTable::Keys() const {
  std::vector<std::string> keys;
  keys.reserve(entries_.size());
  for (const ParamEntry& entry : entries_) keys.push_back(entry.key());
  return keys;
}

ParamEntry TableBuilder::Start(const char* key, ParamType type, const char* doc) const {
  ParamEntry entry;
  entry.key_ = prefix_ + key;
  entry.type_ = type;
  entry.doc_ = doc;
  return entry;
}

void TableBuilder::Add(ParamEntry entry) {
  // Two fields with one key would make one of them unreachable: a bug in a Serialize.
  PCCBF_DEMAND(table_->index_.count(entry.key_) == 0);
  table_->index_.emplace(entry.key_, table_->entries_.size());
  table_->entries_.push_back(std::move(entry));
}

void TableBuilder::AddNumber(const char* key, double* real, int* integer, Unit unit, Range range,
                             const char* doc) {
  ParamEntry entry = Start(key, real != nullptr ? ParamType::kDouble : ParamType::kInt, doc);
  entry.double_ = real;
  entry.int_ = integer;
  entry.unit_ = unit;
  entry.range_ = range;
  Add(std::move(entry));
}

void TableBuilder::Visit(const char* key, double* value, Unit unit, Range range, const char* doc) {
  AddNumber(key, value, nullptr, unit, range, doc);
}

void TableBuilder::Visit(const char* key, int* value, Unit unit, Range range, const char* doc) {
  AddNumber(key, nullptr, value, unit, range, doc);
}

void TableBuilder::Visit(const char* key, bool* value, const char* doc) {
  ParamEntry entry = Start(key, ParamType::kBool, doc);
  entry.bool_ = value;
  Add(std::move(entry));
}

void TableBuilder::Visit(const char* key, std::string* value, const char* doc) {
  ParamEntry entry = Start(key, ParamType::kString, doc);
  entry.string_ = value;
  Add(std::move(entry));
}

}  // namespace pccbf::params
