#pragma once
// Fast, splittable random numbers for the sensor model. std::normal_distribution on
// std::mt19937_64 cost ~25 ns per variate, and the sensor model needs several per pixel (about
// 2 M per VGA frame), which made noise the most expensive stage of the generator. Here:
//   - SplitMix64 (Steele, Lea, Flood 2014): a counter-based generator (state += golden gamma,
//     output = a bijective mix of the state), so a stream is cheap to create and streams seeded
//     per (frame, stage, row) are independent of the order in which rows or frames run;
//   - a 128-layer ziggurat (Marsaglia and Tsang 2000) for N(0, 1), written from the published
//     construction: one 64-bit draw per variate in ~99 % of the calls, exact tail sampling;
//   - DiscreteNormalTable: lround(sigma N(0, 1)) by inverse-CDF lookup on 32 bits, so two
//     rounded pixel shifts come from one 64-bit draw.
#include <array>
#include <cstdint>
#include <vector>

#include "datasets/synth/seeds.h"

namespace tessera::synth {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  /// The stream of (seed, stage, row): rows of an image draw from separate streams, so which
  /// pixels of a row draw (only the valid ones) never shifts another row's noise.
  static SplitMix64 stream(std::uint64_t seed, std::uint64_t stage, std::uint64_t row) {
    return SplitMix64(mixSeed(mixSeed(seed + stage) ^ (row * 0xD1B54A32D192ED03ull)));
  }
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in (0, 1): safe for log().
  double uniformOpen() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

/// Standard normal variates by the ziggurat method (128 layers of equal area). Construct once
/// per image (it holds a reference to the shared tables) and call per variate.
class Ziggurat {
 public:
  Ziggurat() : t_(tables()) {}
  double operator()(SplitMix64& rng) const {
    for (;;) {
      const std::uint64_t bits = rng.next();
      double z;
      if (inLayer(static_cast<unsigned>(bits & 127u), (bits >> 7) & 1u,
                  static_cast<double>(bits >> 11) * 0x1.0p-53, rng, z)) {
        return z;
      }
    }
  }

  /// Two variates from one 64-bit draw in ~98 % of the calls: each 32-bit half gives the layer,
  /// the sign and a 24-bit position in the layer (2^-24 of its width: ample for colour noise
  /// that is rounded to 8 bits); a half that lands outside its layer's inner rectangle falls
  /// back to the 64-bit sampler.
  void pair(SplitMix64& rng, double& a, double& b) const {
    const std::uint64_t bits = rng.next();
    a = fromBits32(static_cast<std::uint32_t>(bits), rng);
    b = fromBits32(static_cast<std::uint32_t>(bits >> 32), rng);
  }

  static constexpr int kLayers = 128;
  /// Start of the tail (x_1) for 128 layers, and the common area of every layer.
  static constexpr double kR = 3.442619855899;
  static constexpr double kArea = 9.91256303526217e-3;

 private:
  struct Tables {
    // x[0] = kArea / f(kR) (the base layer including the tail as a rectangle), x[1] = kR,
    // decreasing to x[kLayers] = 0; f[i] = exp(-x[i]^2 / 2); ratio[i] = x[i + 1] / x[i].
    std::array<double, kLayers + 1> x{}, f{};
    std::array<double, kLayers> ratio{};
  };
  double fromBits32(std::uint32_t bits, SplitMix64& rng) const {
    double z;
    if (inLayer(bits & 127u, (bits >> 7) & 1u, static_cast<double>(bits >> 8) * 0x1.0p-24, rng,
                z)) {
      return z;
    }
    return (*this)(rng);  // rejected in the wedge: a fresh variate
  }
  /// One ziggurat step: layer i, sign, position u in [0, 1) of the layer's width. True with the
  /// variate in z, false when rejected in the wedge (the caller draws again).
  bool inLayer(unsigned i, bool negative, double u, SplitMix64& rng, double& z) const {
    const double x = u * t_.x[i];
    // Inside the rectangle that lies entirely under the density: accept at once.
    if (u < t_.ratio[i]) {
      z = negative ? -x : x;
      return true;
    }
    if (!outside(i, x, rng, z)) return false;
    if (negative) z = -z;
    return true;
  }
  /// A point of layer i at |x| beyond the inner rectangle: the tail (layer 0, always accepted)
  /// or the wedge (accepted with a second draw). Without this the tails would be too light.
  bool outside(unsigned i, double x, SplitMix64& rng, double& z) const {
    if (i == 0) {
      z = tail(rng);
      return true;
    }
    const double y = t_.f[i] + rng.uniform() * (t_.f[i + 1] - t_.f[i]);
    z = x;
    return y < density(x);
  }
  static double density(double x);
  /// Marsaglia's exact sampler of the normal tail beyond kR.
  static double tail(SplitMix64& rng);
  static const Tables& tables();
  const Tables& t_;
};

/// lround(sigma z), z ~ N(0, 1), sampled from 32 uniform bits by inverse CDF (exact to 2^-32
/// in probability; shifts beyond 8 sigma are cut).
class DiscreteNormalTable {
 public:
  explicit DiscreteNormalTable(double sigma);
  int sample(std::uint32_t bits) const {
    // Start at the first entry that the top 10 bits allow, then step (rarely more than once).
    std::size_t j = start_[bits >> 22];
    while (j + 1 < cdf_.size() && bits >= cdf_[j]) ++j;
    return static_cast<int>(j) - half_;
  }
  /// Probability of shift k.
  double probability(int k) const;

 private:
  int half_ = 0;
  // cdf_[j]: 2^32 P(shift <= j - half_), saturated, the last entry catches everything above.
  std::vector<std::uint64_t> cdf_;
  // start_[b]: the first j with cdf_[j] > b 2^22 (the smallest shift bits >= b 2^22 can give).
  std::array<std::uint8_t, 1024> start_{};
  std::vector<double> p_;
};

}  // namespace tessera::synth
