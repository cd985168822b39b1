#include "samples/internal/normal_sampler.hpp"

#include <cmath>

namespace pccbf::samples::internal {
namespace {

// Tail start and the common area of every layer for 128 layers (Marsaglia and Tsang).
constexpr double kTailStart = 3.442619855899;
constexpr double kLayerArea = 9.91256303526217e-3;

double Density(double x) { return std::exp(-0.5 * x * x); }

}  // namespace

NormalSampler::NormalSampler() {
  x_[0] = kLayerArea / Density(kTailStart);
  x_[1] = kTailStart;
  for (int i = 1; i + 1 < kLayers; ++i) {
    // Equal areas: x_[i] * (f(x_[i + 1]) - f(x_[i])) = kLayerArea.
    x_[i + 1] = std::sqrt(-2.0 * std::log(Density(x_[i]) + kLayerArea / x_[i]));
  }
  x_[kLayers] = 0.0;
  for (int i = 0; i <= kLayers; ++i) f_[i] = Density(x_[i]);
}

double NormalSampler::Rejected(std::mt19937_64& rng, int layer, double sign, double x) const {
  for (;;) {
    if (layer == 0) {
      // The tail beyond R, by Marsaglia's exponential rejection.
      double a = 0.0;
      double b = 0.0;
      do {
        a = -std::log(1.0 - Uniform(rng)) / kTailStart;
        b = -std::log(1.0 - Uniform(rng));
      } while (2.0 * b < a * a);
      return sign * (kTailStart + a);
    }
    // The wedge between the inner rectangle and the curve.
    const double y = f_[layer] + Uniform(rng) * (f_[layer + 1] - f_[layer]);
    if (y < Density(x)) return sign * x;
    // Rejected: draw again from the top.
    const std::uint64_t bits = rng();
    layer = static_cast<int>(bits & (kLayers - 1));
    sign = (bits & kLayers) != 0 ? -1.0 : 1.0;
    x = static_cast<double>(bits >> 11) * 0x1.0p-53 * x_[layer];
    if (x < x_[layer + 1]) return sign * x;
  }
}

}  // namespace pccbf::samples::internal
