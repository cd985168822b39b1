#pragma once

/// @file
/// Heading arithmetic of the planner: angles wrapped to (-pi, pi].

#include <cmath>

namespace pccbf::pipeline {

/// `angle_rad` wrapped to (-pi, pi]; pi maps to pi and -pi to pi.
inline double WrapAngle(double angle_rad) {
  constexpr double kPi = 3.14159265358979323846;
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped <= 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

}  // namespace pccbf::pipeline
