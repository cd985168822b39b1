#include "samples/internal/yaml_field.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "common/error.hpp"

namespace pccbf::samples::internal {
namespace {

const char* RangeText(Range range) {
  switch (range) {
    case Range::kAny:
      return "a number";
    case Range::kNonNegative:
      return "a number >= 0";
    case Range::kPositive:
      return "a number > 0";
  }
  return "a number";
}

bool InRange(double value, Range range) {
  if (!std::isfinite(value)) return false;
  switch (range) {
    case Range::kAny:
      return true;
    case Range::kNonNegative:
      return value >= 0.0;
    case Range::kPositive:
      return value > 0.0;
  }
  return false;
}

std::string NumbersText(std::size_t count, Range range) {
  std::string text = std::to_string(count) + " numbers";
  if (range == Range::kNonNegative) text += " >= 0";
  if (range == Range::kPositive) text += " > 0";
  return text;
}

}  // namespace

YamlField::YamlField(const std::string* file, YAML::Node node, std::string path)
    : file_(file), node_(std::move(node)), path_(std::move(path)) {}

int YamlField::line() const { return node_.Mark().line + 1; }

void YamlField::Fail(const std::string& expected) const {
  ThrowInputError(*file_ + ":" + std::to_string(line()) + ": field '" + path_ +
                  "': expected " + expected);
}

void YamlField::RequireMap() const {
  if (!node_.IsMap()) Fail("a mapping of fields");
}

void YamlField::RejectUnknown(std::initializer_list<const char*> known) const {
  RequireMap();
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    bool listed = false;
    std::string names;
    for (const char* name : known) {
      listed = listed || key == name;
      names += names.empty() ? name : std::string(", ") + name;
    }
    if (!listed) {
      const std::string child_path = path_.empty() ? key : path_ + "." + key;
      ThrowInputError(*file_ + ":" + std::to_string(entry.first.Mark().line + 1) + ": field '" +
                      child_path + "': unknown field (expected one of: " + names + ")");
    }
  }
}

bool YamlField::Has(const char* key) const {
  RequireMap();
  return static_cast<bool>(node_[key]);
}

YamlField YamlField::Child(const char* key, const std::string& expected) const {
  RequireMap();
  const std::string child_path = path_.empty() ? key : path_ + "." + key;
  const YAML::Node child = node_[key];
  if (!child) {
    ThrowInputError(*file_ + ":" + std::to_string(line()) + ": field '" + child_path +
                    "': missing (expected " + expected + ")");
  }
  return YamlField(file_, child, child_path);
}

std::vector<YamlField> YamlField::Elements() const {
  if (!node_.IsSequence()) Fail("a list");
  std::vector<YamlField> elements;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    elements.emplace_back(file_, node_[i], path_ + "[" + std::to_string(i) + "]");
  }
  return elements;
}

double YamlField::Number(Range range) const {
  double value = 0.0;
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, value)) {
    Fail(RangeText(range));
  }
  if (!InRange(value, range)) {
    std::ostringstream text;
    text << RangeText(range) << ", got " << node_.Scalar();
    Fail(text.str());
  }
  return value;
}

std::string YamlField::Text() const {
  if (!node_.IsScalar()) Fail("a text");
  return node_.Scalar();
}

bool YamlField::Flag() const {
  bool value = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) {
    Fail("true or false");
  }
  return value;
}

std::vector<double> YamlField::Numbers(std::size_t count, Range range) const {
  if (!node_.IsSequence() || node_.size() != count) Fail(NumbersText(count, range));
  std::vector<double> values;
  for (std::size_t i = 0; i < count; ++i) {
    double value = 0.0;
    if (!node_[i].IsScalar() || !YAML::convert<double>::decode(node_[i], value) ||
        !InRange(value, range)) {
      Fail(NumbersText(count, range));
    }
    values.push_back(value);
  }
  return values;
}

Eigen::Vector2d YamlField::Vector2(Range range) const {
  const std::vector<double> v = Numbers(2, range);
  return {v[0], v[1]};
}

Eigen::Vector3d YamlField::Vector3(Range range) const {
  const std::vector<double> v = Numbers(3, range);
  return {v[0], v[1], v[2]};
}

double YamlField::Number(const char* key, double fallback, Range range) const {
  return Has(key) ? Child(key, "").Number(range) : fallback;
}

std::string YamlField::Text(const char* key, const std::string& fallback) const {
  return Has(key) ? Child(key, "").Text() : fallback;
}

bool YamlField::Flag(const char* key, bool fallback) const {
  return Has(key) ? Child(key, "").Flag() : fallback;
}

Eigen::Vector2d YamlField::Vector2(const char* key, const Eigen::Vector2d& fallback,
                                   Range range) const {
  return Has(key) ? Child(key, "").Vector2(range) : fallback;
}

Eigen::Vector3d YamlField::Vector3(const char* key, const Eigen::Vector3d& fallback,
                                   Range range) const {
  return Has(key) ? Child(key, "").Vector3(range) : fallback;
}

}  // namespace pccbf::samples::internal
