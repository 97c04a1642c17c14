#include "slam/motion/statistic_calibration.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "slam/core/error.h"
#include "slam/motion/merge_scores.h"

namespace tessera::motion {

namespace {

void requireEvenDof(int dof, const char* who) {
  if (dof <= 0 || dof % 2 != 0) {
    throw core::ParameterError(fmt::format("{}: dof must be even and positive, got {}", who, dof));
  }
}

// The q-quantile of `values`: the order statistic floor(q (n - 1)) (nth_element, so the pool's
// order does not matter).
double quantileOf(std::vector<double> values, double q) {
  const std::size_t k = static_cast<std::size_t>(std::floor(q * (values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

constexpr int kDof = 6;            // every statistic of stage 4 is a 6-dof relative motion
constexpr double kMaxScale = 1e3;  // the bisection's upper end (never reached on real data)

// The truncated model's share of the pool below Q at variance factor k (see the header).
double shareBelow(double Q, double k, const std::vector<double>& limits) {
  double sum = 0.0;
  for (double T : limits) {
    const double all = chiSquareCdfEvenDof(kDof, T / k);
    sum += all > 0.0 ? chiSquareCdfEvenDof(kDof, std::min(Q, T) / k) / all : 1.0;
  }
  return sum / static_cast<double>(limits.size());
}

}  // namespace

double chiSquareCdfEvenDof(int dof, double x) {
  requireEvenDof(dof, "chiSquareCdfEvenDof");
  if (!(x > 0.0)) return 0.0;
  if (std::isinf(x)) return 1.0;
  // P(X <= x) for X ~ chi2(2m): 1 - exp(-x/2) sum_{k<m} (x/2)^k / k!.
  const double h = 0.5 * x;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < dof / 2; ++k) {
    term *= h / k;
    sum += term;
  }
  return 1.0 - std::exp(-h) * sum;
}

double chiSquareQuantileEvenDof(int dof, double q) {
  requireEvenDof(dof, "chiSquareQuantileEvenDof");
  if (!(q > 0.0 && q < 1.0)) {
    throw core::ParameterError(
        fmt::format("chiSquareQuantileEvenDof: q must be in (0, 1), got {}", q));
  }
  double lo = 0.0, hi = 1.0;
  while (chiSquareCdfEvenDof(dof, hi) < q) hi *= 2.0;
  while (hi - lo > 1e-12 * hi) {
    const double mid = 0.5 * (lo + hi);
    (chiSquareCdfEvenDof(dof, mid) < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

StatisticCalibration::StatisticCalibration(int frames, double quantile, int min_samples,
                                           double merge_limit)
    : frames_(frames), quantile_(quantile), min_samples_(min_samples), merge_limit_(merge_limit) {
  if (frames < 0) {
    throw core::ParameterError(
        fmt::format("StatisticCalibration: frames must be >= 0 (0 = off), got {}", frames));
  }
  if (!(quantile > 0.0 && quantile <= 0.5)) {
    throw core::ParameterError(
        fmt::format("StatisticCalibration: quantile must be in (0, 0.5], got {}", quantile));
  }
  if (min_samples < 1) {
    throw core::ParameterError(
        fmt::format("StatisticCalibration: min_samples must be >= 1, got {}", min_samples));
  }
  if (!(merge_limit > 0.0)) {
    throw core::ParameterError(
        fmt::format("StatisticCalibration: merge_limit must be positive, got {}", merge_limit));
  }
}

StatisticCalibration::StatisticCalibration(const MultimotionOptions& o)
    : StatisticCalibration(o.calibration_frames, o.calibration_quantile, o.calibration_min_samples,
                           mergeLimit(o)) {}

void StatisticCalibration::push(StatisticSamples samples) {
  if (frames_ == 0) return;
  const StatisticScales limits{merge_limit_ * scales_.frame, merge_limit_ * scales_.history,
                               merge_limit_ * scales_.baseline};
  window_.push_back({std::move(samples), limits});
  while (static_cast<int>(window_.size()) > frames_) window_.pop_front();
  auto scaleOf = [&](std::vector<double> StatisticSamples::*field, double StatisticScales::*lim) {
    std::vector<double> pool, limit;
    for (const Frame& f : window_) {
      for (double v : f.samples.*field) {
        if (std::isfinite(v) && v > 0.0) {
          pool.push_back(v);
          limit.push_back(f.limits.*lim);
        }
      }
    }
    if (static_cast<int>(pool.size()) < min_samples_) return 1.0;
    const double Q = quantileOf(std::move(pool), quantile_);
    // shareBelow falls with k; s = 1 where the model without scaling puts no more than q
    // below Q (right or too cautious).
    if (shareBelow(Q, 1.0, limit) <= quantile_) return 1.0;
    if (shareBelow(Q, kMaxScale, limit) >= quantile_) return kMaxScale;
    double lo = 0.0, hi = std::log(kMaxScale);  // log k
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (shareBelow(Q, std::exp(mid), limit) > quantile_ ? lo : hi) = mid;
    }
    return std::exp(0.5 * (lo + hi));
  };
  scales_.frame = scaleOf(&StatisticSamples::frame, &StatisticScales::frame);
  scales_.history = scaleOf(&StatisticSamples::history, &StatisticScales::history);
  scales_.baseline = scaleOf(&StatisticSamples::baseline, &StatisticScales::baseline);
}

}  // namespace tessera::motion
