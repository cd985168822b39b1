#pragma once

// How the analysis writes a number that may be unknown. PlanFigures and the tick records say
// "nothing to measure" with +infinity; the files say it with null (JSON) and the structures
// read back from them with NaN.

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace pccbf::analysis::internal {

// The value, or null when it is not finite.
inline nlohmann::ordered_json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

// The value, or NaN when it is not finite.
inline double KnownOrNan(double value) {
  return std::isfinite(value) ? value : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace pccbf::analysis::internal
