#include "datasets/synth/fast_random.h"

#include <algorithm>
#include <cmath>

namespace tessera::synth {

double Ziggurat::density(double x) { return std::exp(-0.5 * x * x); }

double Ziggurat::tail(SplitMix64& rng) {
  for (;;) {
    const double a = -std::log(rng.uniformOpen()) / kR;
    const double b = -std::log(rng.uniformOpen());
    if (2.0 * b >= a * a) return kR + a;
  }
}

const Ziggurat::Tables& Ziggurat::tables() {
  static const Tables t = [] {
    Tables s;
    s.x[0] = kArea / density(kR);
    s.x[1] = kR;
    for (int i = 1; i < kLayers - 1; ++i) {
      // Layer i spans heights [f(x_i), f(x_{i+1})] with width x_i and area kArea.
      const double fi = density(s.x[static_cast<std::size_t>(i)]);
      s.x[static_cast<std::size_t>(i) + 1] =
          std::sqrt(-2.0 * std::log(std::min(1.0, fi + kArea / s.x[static_cast<std::size_t>(i)])));
    }
    s.x[kLayers] = 0.0;
    for (int i = 0; i <= kLayers; ++i)
      s.f[static_cast<std::size_t>(i)] = density(s.x[static_cast<std::size_t>(i)]);
    s.f[0] = 0.0;  // the base layer reaches down to 0 (its tail is sampled separately)
    for (int i = 0; i < kLayers; ++i)
      s.ratio[static_cast<std::size_t>(i)] =
          s.x[static_cast<std::size_t>(i) + 1] / s.x[static_cast<std::size_t>(i)];
    return s;
  }();
  return t;
}

namespace {
double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
}  // namespace

DiscreteNormalTable::DiscreteNormalTable(double sigma) {
  // At most 255 entries (start_ holds bytes): sigma up to ~15 px, far beyond any sensor.
  half_ = sigma > 0.0 ? std::min(127, static_cast<int>(std::ceil(8.0 * sigma))) : 0;
  const int n = 2 * half_ + 1;
  for (int j = 0; j < n; ++j) {
    const int k = j - half_;
    // lround rounds halves away from 0; the boundaries have probability 0.
    const double lo = j == 0 ? 0.0 : normalCdf((k - 0.5) / sigma);
    const double hi = j == n - 1 ? 1.0 : normalCdf((k + 0.5) / sigma);
    p_.push_back(sigma > 0.0 ? hi - lo : 1.0);
    cdf_.push_back(static_cast<std::uint64_t>(std::llround(hi * 4294967296.0)));
  }
  for (std::size_t b = 0; b < start_.size(); ++b) {
    std::size_t j = 0;
    while (j + 1 < cdf_.size() && (static_cast<std::uint64_t>(b) << 22) >= cdf_[j]) ++j;
    start_[b] = static_cast<std::uint8_t>(j);
  }
}

double DiscreteNormalTable::probability(int k) const {
  const int j = k + half_;
  return j >= 0 && j < static_cast<int>(p_.size()) ? p_[static_cast<std::size_t>(j)] : 0.0;
}

}  // namespace tessera::synth
