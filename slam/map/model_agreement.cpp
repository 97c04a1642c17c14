#include "slam/map/model_agreement.h"

#include <cmath>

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
  for (int k = 0; k < px.size(); ++k) {
    const int s = px.segment[static_cast<size_t>(k)];
    if (s < 0 || s >= segments) continue;
    const size_t i = static_cast<size_t>(s);
    ++out[i].pixels;
    const float g = r.geometric[static_cast<size_t>(k)];
    if (std::isnan(g)) continue;
    ++covered[i];
    // In units of the depth noise: the residual's weight without its temporal part.
    if (std::abs(g * px.evidence_D[static_cast<size_t>(k)]) < gate_sigmas) ++inlier[i];
  }
  for (size_t i = 0; i < out.size(); ++i) {
    if (out[i].pixels > 0) out[i].coverage = static_cast<double>(covered[i]) / out[i].pixels;
    if (covered[i] > 0) out[i].inliers = static_cast<double>(inlier[i]) / covered[i];
  }
  return out;
}

}  // namespace tessera::map
