#pragma once

/// @file
/// Configuration of the depth projection that feeds the occupancy map (paper §III-A,
/// upstream-algorithms.md §2.2): which pixels are sampled and what happens to pixels without a
/// usable return. The detector has its own sampling keys (detector_config.hpp), as upstream.

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// What the projection does with a pixel whose depth is outside [min_depth_m, max_depth_m]
/// or has no return (NaN or 0).
enum class DepthPixelRule {
  kSkip,     ///< Drop the pixel: no point, no ray.
  kFreeRay,  ///< Cast a ray of map.raycast_max_m that clears space but marks no hit.
  kClamp,    ///< Clamp the depth to the nearest valid bound and count a hit there.
};

/// Section `depth`.
struct DepthProjectionConfig {
  static constexpr const char* kSection = "depth";

  int margin_px = 2;   ///< Image border skipped on every side, px, [0, 1000] (upstream 2).
  int skip_px = 2;     ///< Sample every skip_px-th row and column, [1, 100] (upstream 2).
  /// Pixels without a return (NaN or 0): upstream casts a free ray (d = 5.1 m).
  DepthPixelRule no_return = DepthPixelRule::kFreeRay;
  /// Pixels nearer than camera.min_depth_m: skipped (the original onboard mapper; paper);
  /// upstream clamps them to 0.3 m and counts a hit.
  DepthPixelRule too_near = DepthPixelRule::kSkip;
  /// Pixels beyond camera.max_depth_m: a free ray (upstream map, d = 5.1 m).
  DepthPixelRule too_far = DepthPixelRule::kFreeRay;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    const params::Choices<DepthPixelRule> rules = {{"skip", DepthPixelRule::kSkip},
                                                   {"free_ray", DepthPixelRule::kFreeRay},
                                                   {"clamp", DepthPixelRule::kClamp}};
    a->Visit("margin_px", &margin_px, Unit::kPixels, Range(0, 1000), "Image border skipped on every side");
    a->Visit("skip_px", &skip_px, Unit::kPixels, Range(1, 100), "Sample every n-th row and column");
    a->Visit("no_return", &no_return, rules, "Pixels with no return (NaN or 0): skip|free_ray|clamp");
    a->Visit("too_near", &too_near, rules, "Pixels nearer than camera.min_depth_m (upstream: clamp = hit at 0.3 m)");
    a->Visit("too_far", &too_far, rules, "Pixels beyond camera.max_depth_m (upstream: free_ray)");
  }

  /// Rule: no_return cannot be `clamp` (a pixel without a return has no depth to clamp).
  /// @throws pccbf::Error (kConfig).
  void Validate() const;
};

}  // namespace pccbf::pipeline
