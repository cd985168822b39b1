#pragma once

/// @file
/// Configuration of the robot: its name, the input bounds U of the NMPC (8c) and its size.
/// Defaults are the paper's simulation robot, the Clearpath Jackal (§IV-B: 1.2 m/s, 1.2 rad/s;
/// outer size 0.508 x 0.430 x 0.250 m).

#include <cmath>
#include <string>

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// Section `robot`.
struct RobotConfig {
  static constexpr const char* kSection = "robot";

  std::string name = "jackal";      ///< Which robot the values describe (informational).
  double min_linear_mps = 0.0;      ///< Lower bound of v, m/s (0: no reversing, upstream).
  double max_linear_mps = 1.2;      ///< Upper bound of v, m/s (paper: Jackal 1.2, TurtleBot4 0.3).
  double max_angular_radps = 1.2;   ///< Bound of |omega|, rad/s (paper: 1.2 for both robots).
  double length_m = 0.508;          ///< Footprint length (x), m.
  double width_m = 0.43;            ///< Footprint width (y), m.
  double height_m = 0.25;           ///< Overall height, m (profiles set risk.band_max_z_m to this + 0.1).

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("name", &name, "Robot the values describe (informational)");
    a->Visit("min_linear_mps", &min_linear_mps, Unit::kMps, Range(-10, 10), "Lower bound of the linear speed (0: no reversing)");
    a->Visit("max_linear_mps", &max_linear_mps, Unit::kMps, Range::AboveTo(0, 10), "Upper bound of the linear speed");
    a->Visit("max_angular_radps", &max_angular_radps, Unit::kRadps, Range::AboveTo(0, 20), "Bound of the angular speed magnitude");
    a->Visit("length_m", &length_m, Unit::kMeters, Range::AboveTo(0, 10), "Footprint length");
    a->Visit("width_m", &width_m, Unit::kMeters, Range::AboveTo(0, 10), "Footprint width");
    a->Visit("height_m", &height_m, Unit::kMeters, Range::AboveTo(0, 10), "Overall height");
  }

  /// Radius of the circle around the footprint (half its diagonal), m.
  double circumscribed_radius_m() const { return 0.5 * std::hypot(length_m, width_m); }

  /// Rule: min_linear_mps < max_linear_mps.
  /// @throws pccbf::Error (kConfig).
  void Validate() const;
};

}  // namespace pccbf::pipeline
