#pragma once
// Matching two lists of stamps, with the rules of the TUM tools and of evo
// (see docs/EVALUATION.md). It lives in slam/core because both the metrics (eval/) and the
// sequence readers (datasets/, pairing rgb with depth) need it, and datasets must not depend on
// eval.
#include <cstddef>
#include <utility>
#include <vector>

namespace tessera::core {

using IndexPairs = std::vector<std::pair<std::size_t, std::size_t>>;

/// TUM associate.py: candidates with |a - (b + offset)| < max_difference (strict), accepted
/// greedily by increasing |dt| (ties by a, then b), one-to-one, returned sorted by a.
/// `first` and `second` must be sorted ascending. O((N + M + K) log K) for K candidates.
IndexPairs associateTum(const std::vector<double>& first, const std::vector<double>& second,
                        double offset = 0.0, double max_difference = 0.02);

/// evo's associate_trajectories: for every stamp of the SHORTER list (the second list when both
/// have equal length), the nearest stamp of the other (first on ties) if |dt| <= max_difference;
/// not one-to-one. `offset` is added to the second list's stamps. Pairs are (first, second)
/// indices in the order of the shorter list. Inputs sorted ascending.
IndexPairs associateEvo(const std::vector<double>& first, const std::vector<double>& second,
                        double offset = 0.0, double max_difference = 0.01);

}  // namespace tessera::core
