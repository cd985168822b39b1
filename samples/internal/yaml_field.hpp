#pragma once

// Reading one YAML node with its place in the file, so that every complaint names the file,
// the line and the field path ("obstacles[2].size_m"). Used by the scenario loader only.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pccbf::samples::internal {

// Which numbers a field accepts.
enum class Range { kAny, kNonNegative, kPositive };

class YamlField {
 public:
  // `node` must be defined; `path` is the field's path ("" for the document root).
  YamlField(const std::string* file, YAML::Node node, std::string path);

  const std::string& path() const { return path_; }
  bool IsNull() const { return node_.IsNull(); }

  // Throws Error(kInput): "FILE:LINE: field 'PATH': expected WHAT".
  [[noreturn]] void Fail(const std::string& expected) const;

  // Map access. RequireMap throws unless this is a mapping; RejectUnknown throws for the first
  // key not listed.
  void RequireMap() const;
  void RejectUnknown(std::initializer_list<const char*> known) const;
  bool Has(const char* key) const;
  // The child under `key`; throws "missing (expected WHAT)" at this map's line when absent.
  YamlField Child(const char* key, const std::string& expected) const;

  // Sequence access: Elements throws unless this is a sequence.
  std::vector<YamlField> Elements() const;

  // Scalars.
  double Number(Range range) const;
  std::string Text() const;
  bool Flag() const;
  // Exactly `count` numbers in a sequence.
  std::vector<double> Numbers(std::size_t count, Range range) const;
  Eigen::Vector2d Vector2(Range range) const;
  Eigen::Vector3d Vector3(Range range) const;

  // Optional children of a map: the default when the key is absent.
  double Number(const char* key, double fallback, Range range) const;
  std::string Text(const char* key, const std::string& fallback) const;
  bool Flag(const char* key, bool fallback) const;
  Eigen::Vector2d Vector2(const char* key, const Eigen::Vector2d& fallback, Range range) const;
  Eigen::Vector3d Vector3(const char* key, const Eigen::Vector3d& fallback, Range range) const;

 private:
  int line() const;

  const std::string* file_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace pccbf::samples::internal
