#include "datasets/synth/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "datasets/synth/fast_random.h"

namespace tessera::synth {

namespace {
// Stream stages: each effect draws from its own per-row streams, so switching one effect off
// leaves the noise of the others unchanged.
constexpr std::uint64_t kLateralStage = 1, kDepthStage = 2, kColourStage = 3, kExposureStage = 4;
}  // namespace

void SensorModel::applyDepth(cv::Mat& depth, const cv::Mat& normals_cam, const core::Intrinsics& K,
                             std::uint64_t seed) const {
  CV_Assert(depth.type() == CV_32F);
  const int W = depth.cols, H = depth.rows;
  const cv::Mat ideal = depth.clone();
  const double f = 0.5 * (K.fx + K.fy);
  const double fb = K.fx * opt_.baseline_m;

  // 1. Lateral jitter: resample from a neighbour (ragged edges); interior of smooth surfaces is
  //    barely changed because neighbours have nearly the same depth. Both rounded shifts of a
  //    pixel come from one 64-bit draw (32 bits each, inverse CDF of the rounded normal).
  if (opt_.lateral_noise && opt_.lateral_sigma_px > 0.0) {
    const DiscreteNormalTable shift(opt_.lateral_sigma_px * (W / 640.0));
    for (int v = 0; v < H; ++v) {
      SplitMix64 rng = SplitMix64::stream(seed, kLateralStage, static_cast<std::uint64_t>(v));
      float* out = depth.ptr<float>(v);
      for (int u = 0; u < W; ++u) {
        const std::uint64_t bits = rng.next();
        const int du = shift.sample(static_cast<std::uint32_t>(bits));
        const int dv = shift.sample(static_cast<std::uint32_t>(bits >> 32));
        const int uu = std::clamp(u + du, 0, W - 1), vv = std::clamp(v + dv, 0, H - 1);
        out[u] = ideal.ptr<float>(vv)[uu];
      }
    }
  }

  cv::Mat drop(H, W, CV_8U, cv::Scalar(0));
  // 2. Projector shadow and mixed pixels at discontinuities (computed on the ideal depth).
  if (opt_.shadows) {
    const float jump = static_cast<float>(opt_.edge_jump_rel);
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
        if (a > 0.f && b > 0.f && std::abs(a - b) > jump * std::min(a, b)) d[u] = d[u - 1] = 1;
      }
      if (v == 0) continue;
      const float* za = ideal.ptr<float>(v - 1);
      uint8_t* da = drop.ptr<uint8_t>(v - 1);
      for (int u = 0; u < W; ++u) {
        if (za[u] > 0.f && z[u] > 0.f && std::abs(za[u] - z[u]) > jump * std::min(za[u], z[u])) {
          d[u] = da[u] = 1;
        }
      }
    }
  }
  // 3. Grazing angles, axial noise, quantisation, range. Draws only for pixels that keep their
  //    depth so far: a row's stream is its own, so skipping draws changes no other pixel.
  const bool grazing = opt_.grazing_dropout && !normals_cam.empty();
  const Ziggurat normal;
  const double c_start = std::cos(opt_.grazing_start_deg * M_PI / 180.0);
  const double c_full = std::cos(opt_.grazing_full_deg * M_PI / 180.0);
  for (int v = 0; v < H; ++v) {
    SplitMix64 rng = SplitMix64::stream(seed, kDepthStage, static_cast<std::uint64_t>(v));
    float* z = depth.ptr<float>(v);
    const uint8_t* d = drop.ptr<uint8_t>(v);
    const cv::Vec3f* nrm = grazing ? normals_cam.ptr<cv::Vec3f>(v) : nullptr;
    const double ry = (v - K.cy) / K.fy;
    for (int u = 0; u < W; ++u) {
      if (z[u] <= 0.f || d[u]) {
        z[u] = 0.f;
        continue;
      }
      double zz = z[u];
      if (grazing) {
        const double rx = (u - K.cx) / K.fx;
        const cv::Vec3f& n = nrm[u];
        const double c =
            std::abs(rx * n[0] + ry * n[1] + n[2]) / std::sqrt(rx * rx + ry * ry + 1.0);
        if (c < c_start && (c <= c_full || rng.uniform() < (c_start - c) / (c_start - c_full))) {
          z[u] = 0.f;
          continue;
        }
      }
      if (opt_.axial_noise) zz += axialSigma(zz) * normal(rng);
      if (opt_.quantisation) zz = quantise(zz, f);
      if (opt_.range_limits && (zz < opt_.min_depth || zz > opt_.max_depth)) zz = 0.0;
      z[u] = static_cast<float>(zz);
    }
  }
}

void SensorModel::applyColour(cv::Mat& bgr, std::uint64_t seed, double gain) const {
  CV_Assert(bgr.type() == CV_8UC3);
  const double sigma = opt_.colour_noise ? opt_.colour_sigma : 0.0;
  if (sigma <= 0.0 && gain == 1.0) return;
  const int n = bgr.cols * 3;
  const Ziggurat normal;
  for (int v = 0; v < bgr.rows; ++v) {
    SplitMix64 rng = SplitMix64::stream(seed, kColourStage, static_cast<std::uint64_t>(v));
    uint8_t* p = bgr.ptr<uint8_t>(v);
    if (sigma > 0.0) {
      int i = 0;
      for (; i + 1 < n; i += 2) {
        double a, b;
        normal.pair(rng, a, b);
        p[i] = cv::saturate_cast<uint8_t>(p[i] * gain + sigma * a);
        p[i + 1] = cv::saturate_cast<uint8_t>(p[i + 1] * gain + sigma * b);
      }
      if (i < n) p[i] = cv::saturate_cast<uint8_t>(p[i] * gain + sigma * normal(rng));
    } else {
      for (int i = 0; i < n; ++i) p[i] = cv::saturate_cast<uint8_t>(p[i] * gain);
    }
  }
}

double SensorModel::stepExposure(double gain, double z) const {
  return std::clamp(gain + opt_.exposure_step * z, 1.0 - opt_.exposure_range,
                    1.0 + opt_.exposure_range);
}

void SensorModel::applyColour(cv::Mat& bgr, std::mt19937_64& rng) {
  if (opt_.exposure_drift) gain_ = stepExposure(gain_, std::normal_distribution<double>()(rng));
  applyColour(bgr, rng(), gain_);
}

std::vector<double> SensorModel::exposureWalk(std::uint64_t seed, int n) const {
  std::vector<double> gains(static_cast<std::size_t>(std::max(0, n)), 1.0);
  if (!opt_.exposure_drift) return gains;
  SplitMix64 rng = SplitMix64::stream(seed, kExposureStage, 0);
  const Ziggurat normal;
  double g = 1.0;
  for (double& x : gains) x = g = stepExposure(g, normal(rng));
  return gains;
}

}  // namespace tessera::synth
