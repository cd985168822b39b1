#pragma once

/// @file
/// Helpers for a config's one validity check (`Validate()`), which runs once after all layers
/// are applied and covers the rules a single range cannot: cross-field orderings and
/// conditional requirements. Each message names the key(s), the value(s) and the rule, e.g.
/// "invalid parameters: cbf.delta_d_m = 0.2 must be >= cbf.delta_s_m = 0.3 (delta_d >= delta_s, eq. 12)".

#include <string>

namespace pccbf::params {

/// The full key of `field` in `section`: Key("cbf", "gamma") is "cbf.gamma".
std::string Key(const char* section, const char* field);

/// How two values must be ordered.
enum class Order { kLess, kLessOrEqual };

/// Checks `lo_value` < (or <=) `hi_value`.
/// @throws pccbf::Error (kConfig) "invalid parameters: <hi_key> = <hi> must be > (>=)
///   <lo_key> = <lo> (<why>)" otherwise.
void CheckOrder(const std::string& lo_key, double lo_value, Order order, const std::string& hi_key,
                double hi_value, const std::string& why);

/// Checks a rule that one sentence states.
/// @throws pccbf::Error (kConfig) "invalid parameter: <key> = <value_text>: <rule>" unless `ok`.
void CheckRule(bool ok, const std::string& key, const std::string& value_text, const std::string& rule);

/// True if `text` is a colour "#rrggbb" (six hex digits, either case).
bool IsHexColor(const std::string& text);

}  // namespace pccbf::params
