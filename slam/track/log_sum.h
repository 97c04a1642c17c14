#pragma once
// Sums of logarithms taken as logarithms of products: the solver's pixel loops sum Cauchy costs
// c^2/2 log(1 + q^2) over every pixel of a segment several times per alternation, and one
// logarithm per pixel was their largest single cost (glibc's log: 5.5 % of a kitchen run's
// samples, session 27). A product needs one multiplication per pixel and one logarithm per
// segment.
#include <cmath>

namespace tessera::track {

/// sum_i log(x_i) over factors x_i >= 1 (Cauchy factors 1 + q^2), as a running product folded
/// into a sum of logarithms before it can overflow. The product's rounding (one ulp per factor)
/// errs by ~n 1e-16 in the result, as a sum of n logarithms does.
class LogSum {
 public:
  /// Multiplies in x >= 1 (a factor below 1 is allowed but never folded on its own).
  void add(double x) {
    product_ *= x;
    // A pixel's factor stays far below 1e100 (weighted residuals of at most ~1e4 sigmas over a
    // Cauchy scale of at least 1e-3: q^2 < 1e14), and so does a stripe's unfolded product, so
    // the product stays finite: it is folded as soon as it passes 1e100.
    if (product_ > 1e100) fold();
  }
  /// Adds another sum (the stripes' sums, combined in stripe order).
  void add(const LogSum& o) {
    logs_ += o.logs_;
    add(o.product_);
  }
  /// The sum of the logarithms; no logarithm at all when nothing was added.
  double value() const { return product_ == 1.0 ? logs_ : logs_ + std::log(product_); }
  void reset() { logs_ = 0.0, product_ = 1.0; }

 private:
  void fold() {
    logs_ += std::log(product_);
    product_ = 1.0;
  }
  double logs_ = 0.0;     // folded part
  double product_ = 1.0;  // factors since the last fold
};

}  // namespace tessera::track
