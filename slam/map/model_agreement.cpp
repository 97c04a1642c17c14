#include "slam/map/model_agreement.h"

#include <algorithm>
#include <cmath>

#include "slam/core/weighted_quantile.h"
#include "slam/track/dense_residuals.h"

namespace tessera::map {

std::vector<SegmentAgreement> segmentAgreement(const track::PyramidLevel& model,
                                               const track::PyramidLevel& cur,
                                               const cv::Mat& labels, int segments,
                                               const core::SE3& T_prev_cur, double gate_sigmas,
                                               const track::TrackOptions& o) {
  std::vector<SegmentAgreement> out(static_cast<size_t>(std::max(segments, 0)));
  const track::LevelPixels px = track::collectPixels(model, cur, labels, true, o);
  track::Residuals r;
  track::computeResiduals(px, model, T_prev_cur, o, r);
  std::vector<int> covered(out.size(), 0), inlier(out.size(), 0);
  std::vector<double> abs_sum(out.size(), 0.0), photo_sum(out.size(), 0.0);
  std::vector<int> photo_n(out.size(), 0);
  // The photometric residual carries alpha_I (TrackOptions::photometric_weight); in sigmas
  // without it.
  const double alpha = o.photometric_weight > 0 ? o.photometric_weight : 1.0;
  for (int k = 0; k < px.size(); ++k) {
    const int s = px.segment[static_cast<size_t>(k)];
    if (s < 0 || s >= segments) continue;
    const size_t i = static_cast<size_t>(s);
    ++out[i].pixels;
    const float g = r.geometric[static_cast<size_t>(k)];
    if (std::isnan(g)) continue;
    ++covered[i];
    // In units of the depth noise: the residual's weight without its temporal part.
    const double a = std::abs(g * px.evidence_D[static_cast<size_t>(k)]);
    if (a < gate_sigmas) ++inlier[i];
    abs_sum[i] += a;
    const float p = r.photometric[static_cast<size_t>(k)];
    if (!std::isnan(p)) {
      const double e = std::abs(static_cast<double>(p) * px.evidence_I[static_cast<size_t>(k)]);
      photo_sum[i] += std::min(kPhotometricCapSigmas, e / alpha);
      ++photo_n[i];
    }
  }
  for (size_t i = 0; i < out.size(); ++i) {
    if (out[i].pixels > 0) out[i].coverage = static_cast<double>(covered[i]) / out[i].pixels;
    if (covered[i] > 0) {
      out[i].inliers = static_cast<double>(inlier[i]) / covered[i];
      out[i].mean_sigmas = abs_sum[i] / covered[i];
    }
    if (photo_n[i] > 0) out[i].mean_photometric_sigmas = photo_sum[i] / photo_n[i];
  }
  return out;
}

bool applyStaticVeto(const std::vector<SegmentAgreement>& agree, const MapOptions& o, double thr,
                     std::vector<double>& gamma) {
  if (!o.static_veto) return false;
  bool changed = false;
  for (std::size_t i = 0; i < gamma.size() && i < agree.size(); ++i) {
    if (gamma[i] < thr && agree[i].coverage >= o.veto_min_coverage &&
        agree[i].inliers >= o.veto_min_inliers) {
      gamma[i] = thr;
      changed = true;
    }
  }
  return changed;
}

bool applyDynamicVeto(const std::vector<SegmentAgreement>& agree, const MapOptions& o, double thr,
                      std::vector<double>& gamma) {
  if (!(o.dynamic_kb > 0.0)) return false;
  double sum = 0, n = 0;
  for (const SegmentAgreement& a : agree) {
    const double covered = a.coverage * a.pixels;
    sum += a.mean_sigmas * covered;
    n += covered;
  }
  if (n <= 0) return false;
  const double limit = std::max(o.dynamic_kb * sum / n, o.dynamic_min_sigmas);
  bool changed = false;
  for (std::size_t i = 0; i < gamma.size() && i < agree.size(); ++i) {
    if (gamma[i] >= thr && agree[i].coverage >= o.veto_min_coverage &&
        agree[i].mean_sigmas > limit) {
      gamma[i] = 0.0;
      changed = true;
    }
  }
  return changed;
}

std::vector<int> applyKeyframeVeto(const std::vector<SegmentAgreement>& agree, const MapOptions& o,
                                   double thr, std::vector<double>& gamma) {
  std::vector<int> changed;
  if (!(o.keyframe_veto_ratio > 0.0)) return changed;
  const std::size_t n = std::min(gamma.size(), agree.size());
  auto judged = [&](std::size_t i) { return agree[i].coverage >= o.veto_min_coverage; };
  // The static background's own agreement: a keyframe several frames back, at a refined pose,
  // disagrees with real static surfaces by the sensor's model error (Kinect v1: ~1 sigma), far
  // more than with rendered ones, so the level is measured in the frame, not fixed.
  std::vector<std::pair<double, double>> depth_ref, photo_ref;
  for (std::size_t i = 0; i < n; ++i) {
    if (gamma[i] < thr || !judged(i)) continue;
    const double w = agree[i].coverage * agree[i].pixels;
    depth_ref.push_back({agree[i].mean_sigmas, w});
    photo_ref.push_back({agree[i].mean_photometric_sigmas, w});
  }
  const double d_ref = core::weightedQuantile(depth_ref, 0.5).value_or(0.0);
  const double p_ref = core::weightedQuantile(photo_ref, 0.5).value_or(0.0);
  if (!(d_ref > 0.0) && !(p_ref > 0.0)) return changed;
  for (std::size_t i = 0; i < n; ++i) {
    if (gamma[i] >= thr || !judged(i)) continue;
    if (d_ref > 0.0 && agree[i].mean_sigmas >= o.keyframe_veto_ratio * d_ref) continue;
    if (p_ref > 0.0 && agree[i].mean_photometric_sigmas >= o.keyframe_veto_ratio * p_ref) continue;
    gamma[i] = thr;
    changed.push_back(static_cast<int>(i));
  }
  return changed;
}

}  // namespace tessera::map
