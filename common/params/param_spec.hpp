#pragma once

/// @file
/// The vocabulary a config struct uses to describe its fields: units, valid ranges and named
/// choices. This header is deliberately tiny (no includes beyond the standard library) so that
/// every stage's config header, in any folder, can include it without pulling in a dependency.
///
/// A config lists each field once in a `Serialize` visitor:
/// @code
///   struct MpcConfig {
///     int horizon = 30;                       // N, eq. (8), steps in [1, 200].
///     BarrierForm barrier = BarrierForm::kSquared;
///     template <typename Archive>
///     void Serialize(Archive* a) {
///       a->Visit("horizon", &horizon, Unit::kSteps, Range(1, 200), "Prediction horizon N, eq. (8)");
///       a->Visit("barrier", &barrier, {{"squared", BarrierForm::kSquared},
///                                      {"linear", BarrierForm::kLinear}}, "Barrier form");
///     }
///   };
/// @endcode
/// The visitor calls an archive understands (see common/params/param_table.hpp):
/// - `Visit(key, double* or int*, Unit, Range, doc)`: a number with its unit and valid range;
/// - `Visit(key, bool*, doc)` and `Visit(key, std::string*, doc)`;
/// - `Visit(key, Enum*, Choices<Enum>, doc)`: an enum written as one of the named choices;
/// - `Section(key, Config*)`: a nested struct with its own Serialize, under `key.`.
/// `key` and `doc` must be string literals (they are kept as pointers while a table lives).

#include <initializer_list>
#include <limits>

namespace pccbf::params {

/// The unit of a numeric parameter. Keys with a unit carry its suffix (`_m`, `_s`, ...).
enum class Unit {
  kNone,         ///< Dimensionless factor or weight.
  kRatio,        ///< A fraction, usually in [0, 1].
  kProbability,  ///< A probability in (0, 1).
  kCount,        ///< A number of things (points, frames, entries).
  kSteps,        ///< A number of time steps.
  kMeters,       ///< m
  kSquareMeters, ///< m^2
  kSeconds,      ///< s
  kRadians,      ///< rad
  kMps,          ///< m/s
  kRadps,        ///< rad/s
  kHz,           ///< 1/s
  kPixels,       ///< px
  kPerMeter,     ///< 1/m (a depth quantisation scale: counts per metre)
};

/// A valid range for a number: min <= value <= max, or strict where the flag says so.
/// Infinite bounds mean "unbounded on that side".
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;  ///< True: value > min instead of value >= min.
  bool max_exclusive = false;  ///< True: value < max instead of value <= max.

  /// Closed range [lo, hi].
  constexpr Range(double lo, double hi) : min(lo), max(hi) {}
  constexpr Range(double lo, double hi, bool lo_exclusive, bool hi_exclusive)
      : min(lo), max(hi), min_exclusive(lo_exclusive), max_exclusive(hi_exclusive) {}

  /// (lo, hi]: for values that must be strictly positive, e.g. Range::AboveTo(0, 10).
  static constexpr Range AboveTo(double lo, double hi) { return Range(lo, hi, true, false); }
  /// (lo, hi): both ends strict, e.g. probabilities.
  static constexpr Range Open(double lo, double hi) { return Range(lo, hi, true, true); }
  /// [lo, +inf).
  static constexpr Range AtLeast(double lo) {
    return Range(lo, std::numeric_limits<double>::infinity());
  }
  /// True if `value` lies in the range (NaN never does).
  constexpr bool Contains(double value) const {
    const bool above = min_exclusive ? value > min : value >= min;
    const bool below = max_exclusive ? value < max : value <= max;
    return above && below;
  }
};

/// One named value of an enum parameter, as written in YAML and on the command line.
template <typename Enum>
struct Choice {
  const char* name;
  Enum value;
};

/// The named values an enum parameter may take, in the order the docs list them.
template <typename Enum>
using Choices = std::initializer_list<Choice<Enum>>;

}  // namespace pccbf::params
