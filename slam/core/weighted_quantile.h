#pragma once
// The weighted quantile of (value, weight) samples: per-segment statistics judged by pixels, not
// by segment count (the tracker's median reference of kb, the ratio gate's margin).
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

namespace tessera::core {

/// The smallest value whose cumulative weight, samples in ascending value order, reaches
/// q x the total weight (q in [0, 1]). Samples with a NaN value or a weight <= 0 are left out;
/// nullopt when none is left. Equal values are ordered by weight (the pairs are sorted), so the
/// result does not depend on the input order.
inline std::optional<double> weightedQuantile(std::vector<std::pair<double, double>> samples,
                                              double q) {
  samples.erase(
      std::remove_if(samples.begin(), samples.end(),
                     [](const auto& s) { return std::isnan(s.first) || !(s.second > 0); }),
      samples.end());
  if (samples.empty()) return std::nullopt;
  std::sort(samples.begin(), samples.end());
  double total = 0.0;
  for (const auto& s : samples) total += s.second;
  double acc = 0.0;
  for (const auto& [value, weight] : samples) {
    acc += weight;
    if (acc >= q * total) return value;
  }
  return samples.back().first;  // q x total above the sum by rounding
}

}  // namespace tessera::core
