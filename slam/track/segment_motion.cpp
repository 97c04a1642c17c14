#include "slam/track/segment_motion.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "slam/core/error.h"
#include "slam/track/dense_residuals.h"

namespace tessera::track {

namespace {

// Per segment of `px`: the sum of f(v, segment) over its residuals that exist (photometric and
// geometric), and their count.
struct SegmentSums {
  std::vector<double> sum, count;
};
template <typename F>
SegmentSums segmentSums(const LevelPixels& px, const Residuals& r, int segments, F f) {
  const size_t S = static_cast<size_t>(segments);
  SegmentSums s{std::vector<double>(S, 0.0), std::vector<double>(S, 0.0)};
  for (int k = 0; k < px.size(); ++k) {
    const int sg = px.segment[static_cast<size_t>(k)];
    if (sg < 0 || sg >= segments) continue;
    for (float v : {r.photometric[static_cast<size_t>(k)], r.geometric[static_cast<size_t>(k)]}) {
      if (!std::isnan(v)) {
        s.sum[static_cast<size_t>(sg)] += f(v, sg);
        s.count[static_cast<size_t>(sg)] += 1;
      }
    }
  }
  return s;
}

// Each segment's Cauchy scale from its own residuals, as the solver's c from the frame's
// (cauchy_c_factor x the mean |rho|).
std::vector<double> cauchyScales(const LevelPixels& px, const Residuals& r, int segments,
                                 const TrackOptions& o) {
  const SegmentSums s =
      segmentSums(px, r, segments, [](float v, int) { return std::abs(static_cast<double>(v)); });
  std::vector<double> c(s.sum.size());
  for (size_t i = 0; i < c.size(); ++i) {
    c[i] = std::max(1e-3, o.cauchy_c_factor * (s.count[i] > 0 ? s.sum[i] / s.count[i] : 1.0));
  }
  return c;
}

// Per segment: the sum of log(1 + (v / c)^2) over the residuals that exist, and their count.
SegmentSums cauchyCosts(const LevelPixels& px, const Residuals& r, const std::vector<double>& c) {
  return segmentSums(px, r, static_cast<int>(c.size()), [&](float v, int sg) {
    const double x = v / c[static_cast<size_t>(sg)];
    return std::log1p(x * x);
  });
}

// T[i] := alternatives[i] where segment i's pixels agree with it better (see the header).
void chooseStarts(const LevelPixels& px, const PyramidLevel& Lp,
                  const std::vector<std::optional<core::SE3>>& alternatives, const TrackOptions& o,
                  std::vector<core::SE3>& T) {
  const int segments = static_cast<int>(T.size());
  Residuals r0, r1;
  computeSegmentResiduals(px, Lp, std::vector<std::optional<core::SE3>>(T.begin(), T.end()), o, r0);
  computeSegmentResiduals(px, Lp, alternatives, o, r1);
  const std::vector<double> c = cauchyScales(px, r0, segments, o);
  const SegmentSums e0 = cauchyCosts(px, r0, c), e1 = cauchyCosts(px, r1, c);
  for (size_t i = 0; i < T.size(); ++i) {
    const double n0 = e0.count[i], n1 = e1.count[i];
    if (alternatives[i] && n1 >= 1 && n1 >= 0.8 * n0 &&
        (n0 < 1 || e1.sum[i] / n1 < e0.sum[i] / n0)) {
      T[i] = *alternatives[i];
    }
  }
}

}  // namespace

std::vector<SegmentMotion> estimateSegmentMotions(
    const FramePyramid& prev, const FramePyramid& cur, const cv::Mat& labels, int segments,
    const std::vector<core::SE3>& initial, const TrackOptions& o, const SegmentMotionOptions& so,
    const std::vector<std::optional<core::SE3>>& alternatives) {
  if (static_cast<int>(initial.size()) != segments ||
      (!alternatives.empty() && static_cast<int>(alternatives.size()) != segments)) {
    throw core::ParameterError("estimateSegmentMotions: " + std::to_string(initial.size()) +
                               " starting motions and " + std::to_string(alternatives.size()) +
                               " alternatives for " + std::to_string(segments) + " segments");
  }
  const int levels = std::min(prev.levels(), cur.levels());
  if (so.finest_level < 0 || so.coarsest_level < so.finest_level || so.coarsest_level >= levels ||
      so.iterations < 1 || so.coarsest_iterations < 1) {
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
    const cv::Mat lab = resampleLabels(labels, cur, l);
    const LevelPixels px = collectPixels(Lp, Lc, lab, true, o);
    if (l == so.coarsest_level && !alternatives.empty()) chooseStarts(px, Lp, alternatives, o, T);
    const int iterations = l == so.coarsest_level ? so.coarsest_iterations : so.iterations;
    Residuals r;
    for (int it = 0; it < iterations; ++it) {
      std::vector<std::optional<core::SE3>> Topt(T.begin(), T.end());
      computeSegmentResiduals(px, Lp, Topt, o, r);
      const std::vector<double> c = cauchyScales(px, r, segments, o);
      const std::vector<SegmentNormalEquations> ne = segmentNormalEquations(px, Lp, T, c, o);
      bool moved = false;
      for (size_t i = 0; i < S; ++i) {
        const SegmentNormalEquations& q = ne[i];
        if (q.residuals < 6 || !(q.w > 0)) continue;
        const core::Mat6 A = q.H + (1e-9 * q.H.trace() / 6.0 + 1e-12) * core::Mat6::Identity();
        const Eigen::LDLT<core::Mat6> ldlt(A);
        if (ldlt.info() != Eigen::Success) continue;
        const core::Vec6 delta = -ldlt.solve(q.g);
        if (!delta.allFinite()) continue;
        if (l == so.finest_level) {
          // The information at the motion the latest normal equations were built at (the
          // level may end early, so every step of the finest level records it).
          SegmentMotion& m = out[i];
          const double s2 = std::max(q.wrr / q.w, 1e-12);
          m.information = q.H / s2;
          m.residuals = q.residuals;
          m.valid = q.residuals >= so.min_residuals && m.information.allFinite();
        }
        moved = moved || delta.head<3>().norm() > so.converged_translation ||
                delta.tail<3>().norm() > so.converged_rotation;
        T[i] = core::SE3::exp(delta) * T[i];
      }
      if (!moved) break;
    }
  }
  for (size_t i = 0; i < S; ++i) out[i].T = T[i];
  return out;
}

}  // namespace tessera::track
