#include "slam/track/depth_smoothing.h"

#include <cmath>
#include <cstddef>
#include <utility>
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
  // The pairs of a window in one fixed order: the rows below (every column) and the right
  // half of the centre row; offset d stands for the pair (p + d, p - d).
  std::vector<std::pair<int, int>> offsets;  // (du, dv)
  for (int dv = 0; dv <= r; ++dv) {
    for (int du = dv == 0 ? 1 : -r; du <= r; ++du) offsets.emplace_back(du, dv);
  }
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(depth.step1());
  forEachStripe(h, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      const float* row = depth.ptr<float>(v);
      float* o = out.ptr<float>(v);
      const bool inner_row = v >= r && v + r < h;
      for (int u = 0; u < w; ++u) {
        const float c = row[u];
        if (c <= 0.0f) continue;
        const float tol = ta + tr * c, twice = 2.0f * c;
        float sum = c;
        int n = 1;
        auto add = [&](float a, float b) {
          if (a > 0.0f && b > 0.0f && std::abs(a + b - twice) <= tol) {
            sum += a + b;
            n += 2;
          }
        };
        if (inner_row && u >= r && u + r < w) {
          // Inside the image: no bounds to check (the same pairs in the same order).
          const float* p = row + u;
          for (const auto& [du, dv] : offsets) {
            const std::ptrdiff_t d = dv * step + du;
            add(p[d], p[-d]);
          }
        } else {
          for (const auto& [du, dv] : offsets) {
            if (v + dv >= h || v - dv < 0 || u + du < 0 || u + du >= w || u - du < 0 ||
                u - du >= w) {
              continue;
            }
            add(depth.ptr<float>(v + dv)[u + du], depth.ptr<float>(v - dv)[u - du]);
          }
        }
        o[u] = sum / static_cast<float>(n);
      }
    }
  });
  return out;
}

}  // namespace tessera::track
