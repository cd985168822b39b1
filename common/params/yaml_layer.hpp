#pragma once

/// @file
/// Layers of parameter values applied onto a ParamTable, later layers winning: YAML text (a
/// built-in profile or a user's `--config FILE`) and `--set key=value` assignments. Each value
/// set records its layer as the entry's source. Every key must exist: an unknown key is an
/// error that suggests the nearest known key, never ignored.

#include <string>

#include "common/params/param_table.hpp"

namespace pccbf::params {

/// Where a YAML layer comes from.
struct LayerOrigin {
  /// Names the text in error messages, which read "<name>:<line>: <problem>": a file's path,
  /// or "profile upstream".
  std::string name;
  /// The source recorded for each value it sets: "file:PATH" or "profile:upstream".
  std::string source;
  /// True: append ":<line>" to `source` (files); false: record `source` as is (profiles).
  bool source_has_line = false;
};

/// Applies a YAML mapping of sections (`mpc: {horizon: 20}`) onto `table`. Dotted keys are
/// accepted at any level (`mpc.horizon: 20`). An empty document sets nothing.
/// @throws pccbf::Error (kConfig), one line naming origin.name and the line, for malformed
///   YAML ("<name>:<line>: malformed YAML: <parser message>"), a top level that is not a
///   mapping, an unknown key, a value where a section is expected or a section where a value
///   is expected, and every error of ParamEntry::SetFromText.
void ApplyYamlText(const std::string& text, const LayerOrigin& origin, ParamTable* table);

/// Reads `path` and applies it with ApplyYamlText (name = path, source = "file:PATH:LINE").
/// @throws pccbf::Error (kInput) "<path>: no such config file; check the path" or "<path>:
///   cannot read the config file" when it cannot be opened, and the errors of ApplyYamlText.
void ApplyYamlFile(const std::string& path, ParamTable* table);

/// Applies one `key=value` assignment (the text after `--set`); the value is taken verbatim
/// (no YAML parsing, no quotes needed) and recorded with source "--set".
/// @throws pccbf::Error (kConfig) "--set <assignment>: expected key=value" when there is no
///   '=' or no key, "--set mpc=3: mpc is a section; set one of its keys, e.g. mpc.horizon=..."
///   for a section, and the unknown-key and value errors, prefixed by "--set <assignment>".
void ApplySetAssignment(const std::string& assignment, ParamTable* table);

}  // namespace pccbf::params
