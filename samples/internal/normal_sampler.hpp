#pragma once

// A fast standard-normal sampler for the simulated camera's per-pixel depth noise: the
// ziggurat method of Marsaglia and Tsang (2000) with 128 layers, drawing its bits from a
// caller-owned std::mt19937_64. About one random word per sample, against two plus a log and
// a square root for std::normal_distribution, which made the noise the simulator's bottleneck.

#include <array>
#include <cstdint>
#include <random>

namespace pccbf::samples::internal {

class NormalSampler {
 public:
  NormalSampler();

  // One N(0, 1) sample. The common case (about 99 % of calls) is inline; the rest, the wedges
  // and the tail, is in Rejected.
  double operator()(std::mt19937_64& rng) const {
    const std::uint64_t bits = rng();
    const int layer = static_cast<int>(bits & (kLayers - 1));
    const double x = static_cast<double>(bits >> 11) * 0x1.0p-53 * x_[layer];
    // Inside the part of the layer that lies wholly under the curve: accept at once.
    if (x < x_[layer + 1]) return (bits & kLayers) != 0 ? -x : x;
    return Rejected(rng, layer, (bits & kLayers) != 0 ? -1.0 : 1.0, x);
  }

  // A uniform sample in [0, 1) from 53 random bits.
  static double Uniform(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
  }

 private:
  // The slow path for a draw x outside the inner rectangle of `layer`: the tail (layer 0) or
  // the wedge test, then fresh draws until one is accepted.
  double Rejected(std::mt19937_64& rng, int layer, double sign, double x) const;

  static constexpr int kLayers = 128;
  // Layer i spans [0, x_[i]] in x and [f_[i], f_[i + 1]] in height (f(x) = exp(-x^2 / 2));
  // x_[1] is the tail start R, x_[0] the width of the base layer that carries the tail, and
  // x_[kLayers] = 0.
  std::array<double, kLayers + 1> x_;
  std::array<double, kLayers + 1> f_;
};

}  // namespace pccbf::samples::internal
