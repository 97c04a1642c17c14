#include "slam/core/stamp_association.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace tessera::core {

IndexPairs associateTum(const std::vector<double>& first, const std::vector<double>& second,
                        double offset, double max_difference) {
  struct Candidate {
    double diff;
    std::size_t a, b;
  };
  std::vector<Candidate> candidates;
  // A window slightly wider than max_difference finds every b that could pass; the exact test
  // below uses the script's own expression so rounding decides the same way.
  const double slack = max_difference * 1e-6 + 1e-9;
  std::size_t lo = 0;
  for (std::size_t a = 0; a < first.size(); ++a) {
    const double target = first[a] - offset;
    while (lo < second.size() && second[lo] < target - max_difference - slack) ++lo;
    for (std::size_t b = lo; b < second.size() && second[b] <= target + max_difference + slack;
         ++b) {
      const double diff = std::abs(first[a] - (second[b] + offset));
      if (diff < max_difference) candidates.push_back({diff, a, b});
    }
  }
  // The script sorts tuples (diff, a, b) by value; a and b are ascending with the stamps.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(x.diff, x.a, x.b) < std::tie(y.diff, y.a, y.b);
  });
  std::vector<char> used_a(first.size(), 0), used_b(second.size(), 0);
  IndexPairs pairs;
  for (const Candidate& c : candidates) {
    if (used_a[c.a] || used_b[c.b]) continue;
    used_a[c.a] = used_b[c.b] = 1;
    pairs.emplace_back(c.a, c.b);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

namespace {
// Index of the value in sorted `v` nearest to t; the first of equals (numpy argmin).
std::size_t nearestFirst(const std::vector<double>& v, double t) {
  auto it = std::lower_bound(v.begin(), v.end(), t);
  if (it == v.begin()) return 0;
  if (it == v.end()) return v.size() - 1;
  std::size_t hi = static_cast<std::size_t>(it - v.begin());
  std::size_t lo = hi - 1;
  const double dlo = std::abs(v[lo] - t), dhi = std::abs(v[hi] - t);
  return dhi < dlo ? hi : lo;  // ties: the earlier stamp, as numpy.argmin does
}
}  // namespace

IndexPairs associateEvo(const std::vector<double>& first, const std::vector<double>& second,
                        double offset, double max_difference) {
  IndexPairs pairs;
  if (first.empty() || second.empty()) return pairs;
  std::vector<double> second_shifted(second.size());
  for (std::size_t i = 0; i < second.size(); ++i) second_shifted[i] = second[i] + offset;
  const bool second_longer = second.size() > first.size();
  if (second_longer) {
    for (std::size_t i = 0; i < first.size(); ++i) {
      const std::size_t j = nearestFirst(second_shifted, first[i]);
      if (std::abs(second_shifted[j] - first[i]) <= max_difference) pairs.emplace_back(i, j);
    }
  } else {
    for (std::size_t j = 0; j < second.size(); ++j) {
      const std::size_t i = nearestFirst(first, second_shifted[j]);
      if (std::abs(first[i] - second_shifted[j]) <= max_difference) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

}  // namespace tessera::core
