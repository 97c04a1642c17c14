#include "slam/track/depth_smoothing.h"

#include <cmath>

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
  forEachStripe(h, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      const float* row = depth.ptr<float>(v);
      float* o = out.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        const float c = row[u];
        if (c <= 0.0f) continue;
        const float tol = ta + tr * c, twice = 2.0f * c;
        float sum = c;
        int n = 1;
        // Half of the window: the rows below (every column) and the right half of the centre
        // row; each offset d stands for the pair (p + d, p - d).
        for (int dv = 0; dv <= r; ++dv) {
          if (v + dv >= h || v - dv < 0) break;
          const float* a_row = depth.ptr<float>(v + dv);
          const float* b_row = depth.ptr<float>(v - dv);
          for (int du = dv == 0 ? 1 : -r; du <= r; ++du) {
            if (u + du < 0 || u + du >= w || u - du < 0 || u - du >= w) continue;
            const float a = a_row[u + du], b = b_row[u - du];
            if (a > 0.0f && b > 0.0f && std::abs(a + b - twice) <= tol) {
              sum += a + b;
              n += 2;
            }
          }
        }
        o[u] = sum / static_cast<float>(n);
      }
    }
  });
  return out;
}

}  // namespace tessera::track
