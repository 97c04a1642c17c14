#pragma once
// Summary statistics of an error vector, computed as numpy does in the TUM scripts
// (population std, median = mean of the two middle values for an even count).
#include <cstddef>
#include <vector>

namespace tessera::eval {

struct ErrorStatistics {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;  ///< population standard deviation (ddof = 0)
  double min = 0.0;
  double max = 0.0;
};

/// Statistics of `errors` (summed in index order, so the result is reproducible bit for bit).
/// An empty input gives count 0 and zeros.
ErrorStatistics computeStatistics(const std::vector<double>& errors);

}  // namespace tessera::eval
