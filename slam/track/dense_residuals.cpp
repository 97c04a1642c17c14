#include "slam/track/dense_residuals.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <limits>
#include <opencv2/core/utility.hpp>

namespace tessera::track {

namespace {

struct Warp {
  float r[9];
  float t[3];
  float fx, fy, cx, cy;
  int w, h;
  Warp(const core::SE3& T, const core::Intrinsics& K, int width, int height) {
    const core::Mat3& R = T.rotation();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r[3 * i + j] = static_cast<float>(R(i, j));
      t[i] = static_cast<float>(T.translation()(i));
    }
    fx = static_cast<float>(K.fx);
    fy = static_cast<float>(K.fy);
    cx = static_cast<float>(K.cx);
    cy = static_cast<float>(K.cy);
    w = width;
    h = height;
  }
};

struct PixelEval {
  bool has_I = false, has_D = false;
  float rho_I = 0, rho_D = 0;  // weighted residuals
  // Jacobians w.r.t. the left perturbation [v; w] in 0..5, the residual in 6, 0 in 7: one
  // row of 8 floats makes the normal-equation update two vector operations per row.
  alignas(32) float J_I[8] = {}, J_D[8] = {};
};

inline void jacobian(const float q[3], const float g[3], float J[6], float scale) {
  J[0] = scale * g[0];
  J[1] = scale * g[1];
  J[2] = scale * g[2];
  J[3] = scale * (q[1] * g[2] - q[2] * g[1]);
  J[4] = scale * (q[2] * g[0] - q[0] * g[2]);
  J[5] = scale * (q[0] * g[1] - q[1] * g[0]);
}

// Residuals (and Jacobians when `jac`) of pixel k at the warp.
inline void evalPixel(const LevelPixels& px, int k, const Warp& W, const PyramidLevel& prev,
                      float alpha, float merge_abs, float merge_rel, bool jac, PixelEval& e) {
  e.has_I = e.has_D = false;
  const float x = px.x[k], y = px.y[k], z = px.z[k];
  const float q[3] = {W.r[0] * x + W.r[1] * y + W.r[2] * z + W.t[0],
                      W.r[3] * x + W.r[4] * y + W.r[5] * z + W.t[1],
                      W.r[6] * x + W.r[7] * y + W.r[8] * z + W.t[2]};
  if (!(q[2] > 1e-3f)) return;
  const float iz = 1.0f / q[2];
  const float u = W.fx * q[0] * iz + W.cx, v = W.fy * q[1] * iz + W.cy;
  if (!(u >= 0.0f && v >= 0.0f && u < static_cast<float>(W.w - 1) &&
        v < static_cast<float>(W.h - 1))) {
    return;
  }
  const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
  const float a = u - static_cast<float>(u0), b = v - static_cast<float>(v0);

  const float* d0 = prev.depth.ptr<float>(v0) + u0;
  const float* d1 = prev.depth.ptr<float>(v0 + 1) + u0;
  const float s0 = d0[0], s1 = d0[1], s2 = d1[0], s3 = d1[1];
  const bool depth4 = s0 > 0.0f && s1 > 0.0f && s2 > 0.0f && s3 > 0.0f;
  // A rendered model has no intensity where it has no surface.
  if (prev.grey_needs_depth && !depth4) return;

  const float I = sampleBilinear(prev.grey, u0, v0, a, b);
  const float wI = alpha * px.w_I[k];
  e.rho_I = wI * (I - px.intensity[k]);
  e.has_I = true;
  if (jac) {
    const float gx = sampleBilinear(prev.grey_dx, u0, v0, a, b);
    const float gy = sampleBilinear(prev.grey_dy, u0, v0, a, b);
    const float g[3] = {gx * W.fx * iz, gy * W.fy * iz,
                        -(gx * W.fx * q[0] + gy * W.fy * q[1]) * iz * iz};
    jacobian(q, g, e.J_I, wI);
  }

  if (!depth4) return;
  const float lo = std::min(std::min(s0, s1), std::min(s2, s3));
  const float hi = std::max(std::max(s0, s1), std::max(s2, s3));
  if (hi - lo > merge_abs + merge_rel * lo) return;  // no interpolation across an occlusion
  const float D = (1 - b) * ((1 - a) * s0 + a * s1) + b * ((1 - a) * s2 + a * s3);
  const float wD = px.w_D[k];
  e.rho_D = wD * (D - q[2]);
  e.has_D = true;
  if (jac) {
    const float dx = sampleBilinear(prev.depth_dx, u0, v0, a, b);
    const float dy = sampleBilinear(prev.depth_dy, u0, v0, a, b);
    const float g[3] = {dx * W.fx * iz, dy * W.fy * iz,
                        -(dx * W.fx * q[0] + dy * W.fy * q[1]) * iz * iz - 1.0f};
    jacobian(q, g, e.J_D, wD);
  }
}

// Normal equations of one stripe: every residual adds a row sqrt(w) [J, r, 0] to a block of
// up to kBlock rows; a full block is reduced by a symmetric rank-k update (Eigen's blocked
// SYRK, 3-4x faster than per-residual outer products) and added to the double totals, so the
// precision does not depend on the stripe length. Column 6 of the result holds the gradient.
constexpr int kBlock = 256;
struct Accumulator {
  alignas(32) float rows[kBlock][8];
  Eigen::Matrix<double, 8, 8> H = Eigen::Matrix<double, 8, 8>::Zero();
  int in_block = 0;
  int pixels = 0;
  void add(const float* J, float w) {
    const float s = std::sqrt(w);
    float* row = rows[in_block];
    for (int j = 0; j < 8; ++j) row[j] = s * J[j];
    if (++in_block == kBlock) flush();
  }
  void flush() {
    if (in_block == 0) return;
    const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 8, Eigen::RowMajor>> A(&rows[0][0],
                                                                                       in_block, 8);
    Eigen::Matrix<float, 8, 8> M = Eigen::Matrix<float, 8, 8>::Zero();
    M.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
    H += M.cast<double>();
    in_block = 0;
  }
};

}  // namespace

LevelPixels collectPixels(const PyramidLevel& prev, const PyramidLevel& cur, const cv::Mat& labels,
                          bool require_segment, const TrackOptions& o) {
  const int w = cur.depth.cols, h = cur.depth.rows;
  auto label = [&](int v) { return labels.empty() ? nullptr : labels.ptr<int>(v); };
  auto kept = [&](float z, const int* lab, int u) {
    return z > 0.0f && !(require_segment && (lab ? lab[u] : -1) < 0);
  };
  // Two passes over fixed row stripes: count, then fill each stripe's slice, so the pixel order
  // is the row-major order whatever the thread count.
  std::vector<size_t> first(static_cast<size_t>(kStripes) + 1, 0);
  forEachStripe(
      h,
      [&](int s, int v0, int v1) {
        size_t n = 0;
        for (int v = v0; v < v1; ++v) {
          const float* z = cur.depth.ptr<float>(v);
          const int* lab = label(v);
          for (int u = 0; u < w; ++u) n += kept(z[u], lab, u) ? 1 : 0;
        }
        first[static_cast<size_t>(s) + 1] = n;
      },
      w);
  for (size_t s = 1; s < first.size(); ++s) first[s] += first[s - 1];
  const size_t total = first.back();
  LevelPixels px;
  for (std::vector<float>* v :
       {&px.x, &px.y, &px.z, &px.intensity, &px.w_I, &px.w_D, &px.evidence_I, &px.evidence_D}) {
    v->resize(total);
  }
  px.segment.resize(total);
  const core::Intrinsics& K = cur.K;
  const double sI = o.intensity_sigma * cur.noise_scale;
  const double s2I = sI * sI;
  const float gain = prev.grey_needs_depth ? 1.0f : cur.exposure_gain;
  const core::DepthNoiseModel noise = o.depthNoise();
  forEachStripe(
      h,
      [&](int s, int v0, int v1) {
        size_t k = first[static_cast<size_t>(s)];
        for (int v = v0; v < v1; ++v) {
          const float* z = cur.depth.ptr<float>(v);
          const float* I = cur.grey.ptr<float>(v);
          const float* gx = cur.grey_dx.ptr<float>(v);
          const float* gy = cur.grey_dy.ptr<float>(v);
          const float* zx = cur.depth_dx.ptr<float>(v);
          const float* zy = cur.depth_dy.ptr<float>(v);
          const float* Ip = prev.grey.ptr<float>(v);
          const float* zp = prev.depth.ptr<float>(v);
          const int* lab = label(v);
          for (int u = 0; u < w; ++u) {
            if (!kept(z[u], lab, u)) continue;
            const double d = z[u];
            const double sz = cur.noise_scale * noise.axialSigma(d);
            const double dI = static_cast<double>(gain * I[u]) - Ip[u];
            const double noiseI = s2I + o.intensity_grad_weight * (gx[u] * gx[u] + gy[u] * gy[u]);
            const double varI = noiseI + o.intensity_temporal_weight * dI * dI;
            const double noiseD = sz * sz + o.depth_grad_weight * (zx[u] * zx[u] + zy[u] * zy[u]);
            double varD = noiseD;
            if (zp[u] > 0.0f) {
              const double dD = d - zp[u];
              varD += o.depth_temporal_weight * dD * dD;
            }
            px.evidence_I[k] = static_cast<float>(std::sqrt(varI / noiseI));
            px.evidence_D[k] = static_cast<float>(std::sqrt(varD / noiseD));
            px.x[k] = static_cast<float>((u - K.cx) * d / K.fx);
            px.y[k] = static_cast<float>((v - K.cy) * d / K.fy);
            px.z[k] = static_cast<float>(d);
            px.intensity[k] = gain * I[u];
            px.w_I[k] = static_cast<float>(1.0 / std::sqrt(varI));
            px.w_D[k] = static_cast<float>(1.0 / std::sqrt(varD));
            px.segment[k] = lab ? lab[u] : -1;
            ++k;
          }
        }
      },
      w);
  return px;
}

namespace {

// The weighted residuals of every pixel k for which warpOf(k) gives a warp (NaN elsewhere).
template <typename WarpOf>
void residualPass(const LevelPixels& px, const PyramidLevel& prev, const TrackOptions& o,
                  Residuals& out, const WarpOf& warpOf) {
  const int n = px.size();
  out.photometric.assign(static_cast<size_t>(n), std::numeric_limits<float>::quiet_NaN());
  out.geometric.assign(static_cast<size_t>(n), std::numeric_limits<float>::quiet_NaN());
  const float alpha = static_cast<float>(o.photometric_weight);
  const float ma = static_cast<float>(o.depth_merge_abs),
              mr = static_cast<float>(o.depth_merge_rel);
  forEachStripe(n, [&](int, int begin, int end) {
    PixelEval e;
    for (int k = begin; k < end; ++k) {
      const Warp* W = warpOf(k);
      if (W == nullptr) continue;
      evalPixel(px, k, *W, prev, alpha, ma, mr, false, e);
      if (e.has_I) out.photometric[static_cast<size_t>(k)] = e.rho_I;
      if (e.has_D) out.geometric[static_cast<size_t>(k)] = e.rho_D;
    }
  });
}

std::vector<std::optional<Warp>> segmentWarps(
    const std::vector<std::optional<core::SE3>>& T_of_segment, const PyramidLevel& prev) {
  std::vector<std::optional<Warp>> warps(T_of_segment.size());
  for (size_t i = 0; i < T_of_segment.size(); ++i) {
    if (T_of_segment[i]) {
      warps[i].emplace(*T_of_segment[i], prev.K, prev.depth.cols, prev.depth.rows);
    }
  }
  return warps;
}

}  // namespace

double cauchyScaleOf(const Residuals& r, const TrackOptions& o) {
  double abs_sum = 0, n = 0;
  for (size_t k = 0; k < r.photometric.size(); ++k) {
    if (!std::isnan(r.photometric[k])) abs_sum += std::abs(r.photometric[k]), n += 1;
    if (!std::isnan(r.geometric[k])) abs_sum += std::abs(r.geometric[k]), n += 1;
  }
  return std::max(kMinCauchyScale, o.cauchy_c_factor * (n > 0 ? abs_sum / n : 0));
}

void computeResiduals(const LevelPixels& px, const PyramidLevel& prev, const core::SE3& T,
                      const TrackOptions& o, Residuals& out) {
  const Warp W(T, prev.K, prev.depth.cols, prev.depth.rows);
  residualPass(px, prev, o, out, [&](int) { return &W; });
}

void computeSegmentResiduals(const LevelPixels& px, const PyramidLevel& prev,
                             const std::vector<std::optional<core::SE3>>& T_of_segment,
                             const TrackOptions& o, Residuals& out) {
  const std::vector<std::optional<Warp>> warps = segmentWarps(T_of_segment, prev);
  residualPass(px, prev, o, out, [&](int k) -> const Warp* {
    const int seg = px.segment[static_cast<size_t>(k)];
    if (seg < 0 || seg >= static_cast<int>(warps.size()) || !warps[static_cast<size_t>(seg)]) {
      return nullptr;
    }
    return &*warps[static_cast<size_t>(seg)];
  });
}

NormalEquations normalEquations(const LevelPixels& px, const PyramidLevel& prev, const core::SE3& T,
                                double c, const std::vector<double>& gamma, const TrackOptions& o,
                                Residuals* residuals) {
  const int n = px.size();
  if (residuals) {
    residuals->photometric.assign(static_cast<size_t>(n), std::numeric_limits<float>::quiet_NaN());
    residuals->geometric.assign(static_cast<size_t>(n), std::numeric_limits<float>::quiet_NaN());
  }
  std::vector<Accumulator> acc(kStripes);
  const Warp W(T, prev.K, prev.depth.cols, prev.depth.rows);
  const float alpha = static_cast<float>(o.photometric_weight);
  const float ma = static_cast<float>(o.depth_merge_abs),
              mr = static_cast<float>(o.depth_merge_rel);
  const double ic2 = 1.0 / (c * c);
  forEachStripe(n, [&](int s, int begin, int end) {
    Accumulator& a = acc[static_cast<size_t>(s)];
    PixelEval e;
    for (int k = begin; k < end; ++k) {
      const int seg = px.segment[static_cast<size_t>(k)];
      const double gk = seg >= 0 && !gamma.empty() ? gamma[static_cast<size_t>(seg)] : 1.0;
      if (gk <= 0.0 && !residuals) continue;
      evalPixel(px, k, W, prev, alpha, ma, mr, true, e);
      if (residuals) {
        if (e.has_I) residuals->photometric[static_cast<size_t>(k)] = e.rho_I;
        if (e.has_D) residuals->geometric[static_cast<size_t>(k)] = e.rho_D;
      }
      if ((!e.has_I && !e.has_D) || gk <= 0.0) continue;
      ++a.pixels;
      if (e.has_I) {
        const float r = e.rho_I;
        e.J_I[6] = r;
        e.J_I[7] = 0.0f;
        a.add(e.J_I, static_cast<float>(gk / (1.0 + r * r * ic2)));
      }
      if (e.has_D) {
        const float r = e.rho_D;
        e.J_D[6] = r;
        e.J_D[7] = 0.0f;
        a.add(e.J_D, static_cast<float>(gk / (1.0 + r * r * ic2)));
      }
    }
    a.flush();
  });
  NormalEquations ne;
  Eigen::Matrix<double, 8, 8> H = Eigen::Matrix<double, 8, 8>::Zero();
  int pixels = 0;
  for (const Accumulator& a : acc) {
    H += a.H;  // lower triangle valid
    pixels += a.pixels;
  }
  const double inv = n > 0 ? 1.0 / n : 0.0;
  for (int i = 0; i < 6; ++i) {
    ne.g(i) = H(6, i) * inv;
    for (int j = i; j < 6; ++j) ne.H(i, j) = ne.H(j, i) = H(j, i) * inv;
  }
  ne.residual_pixels = pixels;
  return ne;
}

std::vector<SegmentNormalEquations> segmentNormalEquations(
    const LevelPixels& px, const PyramidLevel& prev, const std::vector<core::SE3>& T_of_segment,
    const std::vector<double>& c, const TrackOptions& o) {
  const int n = px.size();
  const size_t S = T_of_segment.size();
  std::vector<std::vector<SegmentNormalEquations>> acc(kStripes,
                                                       std::vector<SegmentNormalEquations>(S));
  std::vector<Warp> warps;
  warps.reserve(S);
  for (const core::SE3& T : T_of_segment) {
    warps.emplace_back(T, prev.K, prev.depth.cols, prev.depth.rows);
  }
  std::vector<double> ic2(S);
  for (size_t i = 0; i < S; ++i) ic2[i] = 1.0 / (c[i] * c[i]);
  const float alpha = static_cast<float>(o.photometric_weight);
  const float ma = static_cast<float>(o.depth_merge_abs),
              mr = static_cast<float>(o.depth_merge_rel);
  forEachStripe(n, [&](int s, int begin, int end) {
    std::vector<SegmentNormalEquations>& a = acc[static_cast<size_t>(s)];
    PixelEval e;
    auto add = [](SegmentNormalEquations& q, const float* J, float r, double inv_c2) {
      const double w = 1.0 / (1.0 + r * r * inv_c2);
      const core::Vec6 j = Eigen::Map<const Eigen::Matrix<float, 6, 1>>(J).cast<double>();
      q.H.selfadjointView<Eigen::Lower>().rankUpdate(j, w);
      q.g += (w * r) * j;
      q.wrr += w * r * r;
      q.w += w;
      ++q.residuals;
    };
    for (int k = begin; k < end; ++k) {
      const int seg = px.segment[static_cast<size_t>(k)];
      if (seg < 0 || static_cast<size_t>(seg) >= S) continue;
      evalPixel(px, k, warps[static_cast<size_t>(seg)], prev, alpha, ma, mr, true, e);
      SegmentNormalEquations& q = a[static_cast<size_t>(seg)];
      if (e.has_I) add(q, e.J_I, e.rho_I, ic2[static_cast<size_t>(seg)]);
      if (e.has_D) add(q, e.J_D, e.rho_D, ic2[static_cast<size_t>(seg)]);
    }
  });
  std::vector<SegmentNormalEquations> out(S);
  for (const auto& stripe : acc) {
    for (size_t i = 0; i < S; ++i) {
      out[i].H += stripe[i].H;
      out[i].g += stripe[i].g;
      out[i].wrr += stripe[i].wrr;
      out[i].w += stripe[i].w;
      out[i].residuals += stripe[i].residuals;
    }
  }
  for (SegmentNormalEquations& q : out) q.H = q.H.selfadjointView<Eigen::Lower>();
  return out;
}

cv::Mat resampleLabels(const cv::Mat& labels, const FramePyramid& pyramid, int l) {
  const cv::Mat& d = pyramid.level(l).depth;
  const int w = d.cols, h = d.rows, s = pyramid.inputScale(l);
  if (labels.cols == w && labels.rows == h) return labels;
  cv::Mat out(h, w, CV_32SC1);
  // Level pixel u covers input pixels [u s, (u + 1) s): its centre is input (2u + 1) s / 2.
  std::vector<int> cols(static_cast<size_t>(w));
  for (int u = 0; u < w; ++u) {
    cols[static_cast<size_t>(u)] = std::min(labels.cols - 1, (2 * u + 1) * s / 2);
  }
  for (int v = 0; v < h; ++v) {
    const int* src = labels.ptr<int>(std::min(labels.rows - 1, (2 * v + 1) * s / 2));
    int* dst = out.ptr<int>(v);
    for (int u = 0; u < w; ++u) dst[u] = src[cols[static_cast<size_t>(u)]];
  }
  return out;
}

}  // namespace tessera::track
