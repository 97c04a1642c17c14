#include "slam/track/exposure_gain.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tessera::track {

ExposureGain estimateExposureGain(const FramePyramid& prev, const FramePyramid& cur,
                                  const core::SE3& T_prev_cur, const TrackOptions& o) {
  ExposureGain out;
  if (prev.empty() || cur.empty()) return out;
  const int l = std::clamp(o.exposure_gain_level, 0, std::min(prev.levels(), cur.levels()) - 1);
  const PyramidLevel& P = prev.level(l);
  const PyramidLevel& C = cur.level(l);
  const core::Intrinsics& K = C.K;
  const core::Mat3 R = T_prev_cur.rotation();
  const core::Vec3 t = T_prev_cur.translation();
  // Flat intensity only: there a warm start a tenth of a level pixel off changes a sample by at
  // most a tenth of the gradient bound (0.02 = ~5 grey levels per pixel), and such errors of
  // either sign leave the median in place, while a 0.4 % gain moves every mid-grey sample.
  const float max_grad = static_cast<float>(o.exposure_gain_max_gradient);
  const core::DepthNoiseModel noise = o.depthNoise();
  std::vector<double> logs;
  logs.reserve(static_cast<size_t>(C.valid));
  for (int v = 0; v < C.depth.rows; ++v) {
    const float* z = C.depth.ptr<float>(v);
    const float* I = C.grey.ptr<float>(v);
    for (int u = 0; u < C.depth.cols; ++u) {
      if (!(z[u] > 0.0f) || !(I[u] > 0.02f && I[u] < 0.98f)) continue;  // no clipped pixels
      const core::Vec3 p = K.backProject(u, v, z[u]);
      const core::Vec3 q = R * p + t;
      if (!(q.z() > 1e-3)) continue;
      const double x = P.K.fx * q.x() / q.z() + P.K.cx, y = P.K.fy * q.y() / q.z() + P.K.cy;
      if (!(x >= 0.0 && y >= 0.0 && x < P.depth.cols - 1 && y < P.depth.rows - 1)) continue;
      const int u0 = static_cast<int>(x), v0 = static_cast<int>(y);
      const float a = static_cast<float>(x - u0), b = static_cast<float>(y - v0);
      auto at = [&](const cv::Mat& m) { return sampleBilinear(m, u0, v0, a, b); };
      const float* d0 = P.depth.ptr<float>(v0) + u0;
      const float* d1 = P.depth.ptr<float>(v0 + 1) + u0;
      if (!(d0[0] > 0.0f && d0[1] > 0.0f && d1[0] > 0.0f && d1[1] > 0.0f)) continue;
      // The same surface in both frames (not an occlusion, not a mover the warm start misses):
      // a generous gate on the sensor's sigma (not the level's noise_scale) plus 2 cm.
      const double zq = q.z();
      if (std::abs(at(P.depth) - zq) > 2.0 * noise.axialSigma(zq) + o.depth_merge_abs) continue;
      const float gx = at(P.grey_dx), gy = at(P.grey_dy);
      if (gx * gx + gy * gy > max_grad * max_grad) continue;
      const float Ip = at(P.grey);
      if (!(Ip > 0.02f && Ip < 0.98f)) continue;
      logs.push_back(std::log(static_cast<double>(Ip) / I[u]));
    }
  }
  if (logs.size() < 50) return out;
  const size_t mid = logs.size() / 2;
  std::nth_element(logs.begin(), logs.begin() + static_cast<long>(mid), logs.end());
  out.gain = std::clamp(std::exp(logs[mid]), 0.5, 2.0);
  out.samples = static_cast<int>(logs.size());
  return out;
}

double compensateExposure(const FramePyramid* prev, FramePyramid& cur, const core::SE3& T_prev_cur,
                          const TrackOptions& o) {
  if (!o.estimate_exposure_gain || !prev) return 1.0;
  const double g = estimateExposureGain(*prev, cur, T_prev_cur, o).gain;
  cur.setExposureGain(g);
  return g;
}

}  // namespace tessera::track
