#pragma once

// Where a ray enters a scene part: the simulated person detector's occlusion test.

#include <Eigen/Core>

#include "samples/scene.hpp"

namespace pccbf::samples::internal {

// The smallest t >= 0 at which origin_W + t * direction_W lies in the closed solid `part` (0
// when the origin is inside it), or +infinity when the ray misses it. direction_W need not be
// unit length: t is in its units.
double RayEntry(const SolidPart& part, const Eigen::Vector3d& origin_W,
                const Eigen::Vector3d& direction_W);

}  // namespace pccbf::samples::internal
