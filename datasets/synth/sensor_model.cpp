#include "datasets/synth/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tessera::synth {

double SensorModel::quantise(double z, double f) const {
  if (z <= 0.0) return z;
  const double fb = f * opt_.baseline_m;
  const double disparity = fb / z;
  const double q = std::round(disparity * opt_.subpixel_steps) / opt_.subpixel_steps;
  return q > 0.0 ? fb / q : 0.0;
}

void SensorModel::applyDepth(cv::Mat& depth, const cv::Mat& normals_cam, const core::Intrinsics& K,
                             std::mt19937_64& rng) const {
  CV_Assert(depth.type() == CV_32F);
  const int W = depth.cols, H = depth.rows;
  const cv::Mat ideal = depth.clone();
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double f = 0.5 * (K.fx + K.fy);
  const double fb = K.fx * opt_.baseline_m;

  // 1. Lateral jitter: resample from a neighbour (ragged edges); interior of smooth surfaces is
  //    barely changed because neighbours have nearly the same depth.
  if (opt_.lateral_noise && opt_.lateral_sigma_px > 0.0) {
    const double s = opt_.lateral_sigma_px * (W / 640.0);
    for (int v = 0; v < H; ++v) {
      float* out = depth.ptr<float>(v);
      for (int u = 0; u < W; ++u) {
        const int du = static_cast<int>(std::lround(s * normal(rng)));
        const int dv = static_cast<int>(std::lround(s * normal(rng)));
        const int uu = std::clamp(u + du, 0, W - 1), vv = std::clamp(v + dv, 0, H - 1);
        out[u] = ideal.at<float>(vv, uu);
      }
    }
  }

  cv::Mat drop(H, W, CV_8U, cv::Scalar(0));
  // 2. Projector shadow and mixed pixels at discontinuities (computed on the ideal depth).
  if (opt_.shadows) {
    for (int v = 0; v < H; ++v) {
      const float* z = ideal.ptr<float>(v);
      uint8_t* d = drop.ptr<uint8_t>(v);
      // The projector sits at +x. A background pixel u at depth z_b is lit iff no pixel to its
      // right occludes the projector ray, i.e. iff its projector coordinate s(u) = u - f b / z(u)
      // is smaller than s of every valid pixel u' > u (derivation in docs/synth.md). One
      // right-to-left scan with a running minimum; half a pixel of tolerance keeps slanted
      // surfaces that the projector sees at a glancing angle lit.
      double running_min = std::numeric_limits<double>::infinity();
      for (int u = W - 1; u >= 0; --u) {
        if (z[u] <= 0.f) continue;
        const double s_u = u - fb / z[u];
        if (running_min < s_u - 0.5) d[u] = 1;
        running_min = std::min(running_min, s_u);
      }
      for (int u = 1; u < W; ++u) {
        const float a = z[u - 1], b = z[u];
        if (a > 0.f && b > 0.f && std::abs(a - b) > opt_.edge_jump_rel * std::min(a, b)) {
          d[u] = d[u - 1] = 1;
        }
      }
    }
    for (int v = 1; v < H; ++v) {
      const float* za = ideal.ptr<float>(v - 1);
      const float* zb = ideal.ptr<float>(v);
      for (int u = 0; u < W; ++u) {
        if (za[u] > 0.f && zb[u] > 0.f && std::abs(za[u] - zb[u]) > opt_.edge_jump_rel * std::min(za[u], zb[u])) {
          drop.at<uint8_t>(v, u) = drop.at<uint8_t>(v - 1, u) = 1;
        }
      }
    }
  }
  // 3. Grazing angles.
  const bool grazing = opt_.grazing_dropout && !normals_cam.empty();
  const double c_start = std::cos(opt_.grazing_start_deg * M_PI / 180.0);
  const double c_full = std::cos(opt_.grazing_full_deg * M_PI / 180.0);

  for (int v = 0; v < H; ++v) {
    float* z = depth.ptr<float>(v);
    const uint8_t* d = drop.ptr<uint8_t>(v);
    for (int u = 0; u < W; ++u) {
      // Draw the same number of variates for every pixel so the stream (and thus every later
      // pixel) does not depend on which pixels are valid.
      const double n_axial = normal(rng);
      const double r_graze = uniform(rng);
      if (z[u] <= 0.f || d[u]) {
        z[u] = 0.f;
        continue;
      }
      double zz = z[u];
      if (grazing) {
        const cv::Vec3f n = normals_cam.at<cv::Vec3f>(v, u);
        const core::Vec3 ray = K.backProject(u, v, 1.0).normalized();
        const double c = std::abs(ray.x() * n[0] + ray.y() * n[1] + ray.z() * n[2]);
        if (c < c_start) {
          const double p = c <= c_full ? 1.0 : (c_start - c) / (c_start - c_full);
          if (r_graze < p) {
            z[u] = 0.f;
            continue;
          }
        }
      }
      if (opt_.axial_noise) zz += axialSigma(zz) * n_axial;
      if (opt_.quantisation) zz = quantise(zz, f);
      if (opt_.range_limits && (zz < opt_.min_depth || zz > opt_.max_depth)) zz = 0.0;
      z[u] = static_cast<float>(zz);
    }
  }
}

void SensorModel::applyColour(cv::Mat& bgr, std::mt19937_64& rng) {
  CV_Assert(bgr.type() == CV_8UC3);
  std::normal_distribution<double> normal(0.0, 1.0);
  if (opt_.exposure_drift) {
    gain_ = std::clamp(gain_ + opt_.exposure_step * normal(rng), 1.0 - opt_.exposure_range,
                       1.0 + opt_.exposure_range);
  }
  const double sigma = opt_.colour_noise ? opt_.colour_sigma : 0.0;
  for (int v = 0; v < bgr.rows; ++v) {
    auto* p = bgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < bgr.cols; ++u) {
      for (int c = 0; c < 3; ++c) {
        const double x = p[u][c] * gain_ + (sigma > 0.0 ? sigma * normal(rng) : 0.0);
        p[u][c] = cv::saturate_cast<uint8_t>(x);
      }
    }
  }
}

}  // namespace tessera::synth
