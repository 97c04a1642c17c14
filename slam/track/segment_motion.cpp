#include "slam/track/segment_motion.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "slam/core/error.h"
#include "slam/track/dense_residuals.h"

namespace tessera::track {

std::vector<SegmentMotion> estimateSegmentMotions(const FramePyramid& prev, const FramePyramid& cur,
                                                  const cv::Mat& labels, int segments,
                                                  const std::vector<core::SE3>& initial,
                                                  const TrackOptions& o,
                                                  const SegmentMotionOptions& so) {
  if (static_cast<int>(initial.size()) != segments) {
    throw core::ParameterError("estimateSegmentMotions: " + std::to_string(initial.size()) +
                               " starting motions for " + std::to_string(segments) + " segments");
  }
  const int levels = std::min(prev.levels(), cur.levels());
  if (so.finest_level < 0 || so.coarsest_level < so.finest_level || so.coarsest_level >= levels ||
      so.iterations < 1) {
    throw core::ParameterError("estimateSegmentMotions: levels " +
                               std::to_string(so.coarsest_level) + ".." +
                               std::to_string(so.finest_level) + " outside the pyramids' " +
                               std::to_string(levels) + " levels, or no iterations");
  }
  std::vector<SegmentMotion> out(static_cast<size_t>(segments));
  if (segments == 0) return out;
  std::vector<core::SE3> T = initial;
  const size_t S = static_cast<size_t>(segments);
  for (int l = so.coarsest_level; l >= so.finest_level; --l) {
    const PyramidLevel& Lp = prev.level(l);
    const PyramidLevel& Lc = cur.level(l);
    const cv::Mat lab = resampleLabels(labels, Lc.depth.cols, Lc.depth.rows);
    const LevelPixels px = collectPixels(Lp, Lc, lab, true, o);
    Residuals r;
    for (int it = 0; it < so.iterations; ++it) {
      // Each segment's Cauchy scale from its own residuals at its current motion, as the
      // solver's c from the frame's (cauchy_c_factor x the mean |rho|).
      std::vector<std::optional<core::SE3>> Topt(T.begin(), T.end());
      computeSegmentResiduals(px, Lp, Topt, o, r);
      std::vector<double> sum(S, 0.0), cnt(S, 0.0);
      for (int k = 0; k < px.size(); ++k) {
        const int sg = px.segment[static_cast<size_t>(k)];
        if (sg < 0 || sg >= segments) continue;
        for (float v :
             {r.photometric[static_cast<size_t>(k)], r.geometric[static_cast<size_t>(k)]}) {
          if (!std::isnan(v)) {
            sum[static_cast<size_t>(sg)] += std::abs(v);
            cnt[static_cast<size_t>(sg)] += 1;
          }
        }
      }
      std::vector<double> c(S);
      for (size_t i = 0; i < S; ++i) {
        c[i] = std::max(1e-3, o.cauchy_c_factor * (cnt[i] > 0 ? sum[i] / cnt[i] : 1.0));
      }
      const std::vector<SegmentNormalEquations> ne = segmentNormalEquations(px, Lp, T, c, o);
      const bool last = l == so.finest_level && it + 1 == so.iterations;
      for (size_t i = 0; i < S; ++i) {
        const SegmentNormalEquations& q = ne[i];
        if (q.residuals < 6 || !(q.w > 0)) continue;
        const core::Mat6 A = q.H + (1e-9 * q.H.trace() / 6.0 + 1e-12) * core::Mat6::Identity();
        const Eigen::LDLT<core::Mat6> ldlt(A);
        if (ldlt.info() != Eigen::Success) continue;
        const core::Vec6 delta = -ldlt.solve(q.g);
        if (!delta.allFinite()) continue;
        if (last) {
          // The information at the motion the last normal equations were built at.
          SegmentMotion& m = out[i];
          const double s2 = std::max(q.wrr / q.w, 1e-12);
          m.information = q.H / s2;
          m.residuals = q.residuals;
          m.valid = q.residuals >= so.min_residuals && m.information.allFinite();
        }
        T[i] = core::SE3::exp(delta) * T[i];
      }
    }
  }
  for (size_t i = 0; i < S; ++i) out[i].T = T[i];
  return out;
}

}  // namespace tessera::track
