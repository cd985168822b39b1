#include "samples/scenario_variation.hpp"

#include <random>

#include "pipeline/planning/heading.hpp"
#include "samples/field_run.hpp"

namespace pccbf::samples {
namespace {

// The purpose of the variation's stream (DeriveSeed's second argument); the field run's own
// purposes are small integers.
constexpr std::uint64_t kVariationPurpose = 0x7661726961;  // "varia"

// U[0, 1) from one draw, the same on every standard library.
double Unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double Symmetric(std::mt19937_64& rng, double half_width) { return (2.0 * Unit(rng) - 1.0) * half_width; }

}  // namespace

Scenario VaryScenario(const Scenario& base, const ScenarioVariation& variation, std::uint64_t seed,
                      std::uint64_t index) {
  std::mt19937_64 rng(DeriveSeed(seed, kVariationPurpose, index));
  Scenario out = base;
  out.robot.start.x_m += Symmetric(rng, variation.start_offset_m);
  out.robot.start.y_m += Symmetric(rng, variation.start_offset_m);
  out.robot.start.yaw_rad = pipeline::WrapAngle(out.robot.start.yaw_rad + Symmetric(rng, variation.start_yaw_rad));
  for (Pedestrian& pedestrian : out.pedestrians) pedestrian.start_time_s += Unit(rng) * variation.pedestrian_delay_s;
  return out;
}

}  // namespace pccbf::samples
