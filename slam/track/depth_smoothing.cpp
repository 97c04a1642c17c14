#include "slam/track/depth_smoothing.h"

#include <cmath>
#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

#include "slam/core/error.h"
#include "slam/track/dense_residuals.h"

namespace tessera::track {

cv::Mat smoothDepthPairs(const cv::Mat& depth, int radius, double tolerance_abs,
                         double tolerance_rel) {
  if (depth.type() != CV_32FC1) {
    throw core::ParameterError("smoothDepthPairs: depth must be CV_32FC1");
  }
  if (radius < 0) throw core::ParameterError("smoothDepthPairs: radius must be >= 0");
  cv::Mat out = depth.clone();
  if (radius == 0 || depth.empty()) return out;
  const int w = depth.cols, h = depth.rows, r = radius;
  const float ta = static_cast<float>(tolerance_abs), tr = static_cast<float>(tolerance_rel);
  // A border of r invalid (0) pixels: a pair reaching outside the image is then left out by
  // the validity test like any pair with a hole, and the loop needs no bounds checks.
  cv::Mat padded;
  cv::copyMakeBorder(depth, padded, r, r, r, r, cv::BORDER_CONSTANT, cv::Scalar(0.0f));
  // The pairs of a window in one fixed order, as flat offsets into `padded`: the rows below
  // (every column) and the right half of the centre row; offset d stands for (p + d, p - d).
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(padded.step1());
  std::vector<std::ptrdiff_t> offsets;
  for (int dv = 0; dv <= r; ++dv) {
    for (int du = dv == 0 ? 1 : -r; du <= r; ++du) offsets.push_back(dv * step + du);
  }
  // Offset by offset over a whole row (the pixel's pairs are still added in the fixed order,
  // so the sums are the same bits as pixel by pixel): the inner loop has no branch and no
  // indirection and vectorises (bench_track's BM_DepthSmoothingQvga: 2.4 -> 0.9 ms on one thread).
  forEachStripe(
      h,
      [&](int, int v0, int v1) {
        std::vector<float> sum(static_cast<size_t>(w)), cnt(static_cast<size_t>(w)),
            tol(static_cast<size_t>(w)), twice(static_cast<size_t>(w));
        for (int v = v0; v < v1; ++v) {
          const float* row = padded.ptr<float>(v + r) + r;
          for (int u = 0; u < w; ++u) {
            const float c = row[u];
            sum[static_cast<size_t>(u)] = c;
            cnt[static_cast<size_t>(u)] = 1.0f;
            tol[static_cast<size_t>(u)] = ta + tr * c;
            twice[static_cast<size_t>(u)] = 2.0f * c;
          }
          for (const std::ptrdiff_t d : offsets) {
            const float* pa = row + d;
            const float* pb = row - d;
            float* s = sum.data();
            float* n = cnt.data();
            const float* t = tol.data();
            const float* t2 = twice.data();
            for (int u = 0; u < w; ++u) {
              const float a = pa[u], b = pb[u], ab = a + b;
              const bool use = (a > 0.0f) & (b > 0.0f) & (std::abs(ab - t2[u]) <= t[u]);
              s[u] += use ? ab : 0.0f;
              n[u] += use ? 2.0f : 0.0f;
            }
          }
          float* o = out.ptr<float>(v);
          for (int u = 0; u < w; ++u) {
            if (row[u] > 0.0f) o[u] = sum[static_cast<size_t>(u)] / cnt[static_cast<size_t>(u)];
          }
        }
      },
      w);
  return out;
}

}  // namespace tessera::track
