#include "slam/motion/relative_motion_history.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <opencv2/core/utility.hpp>

#include "slam/core/error.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_motion_cost.h"

namespace tessera::motion {

namespace {

// Covariance of a plane's own motion: the inverse of its information. A direction the plane does
// not observe gets a variance of 1e4 (m^2 or rad^2): it then carries no weight in the statistic
// instead of making the inverse blow up.
core::Mat6 covarianceOf(const core::Mat6& information) {
  core::Mat6 H = 0.5 * (information + information.transpose());
  H.diagonal().array() += 1e-4;
  const Eigen::LDLT<core::Mat6> ldlt(H);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return 1e4 * core::Mat6::Identity();
  return ldlt.solve(core::Mat6::Identity());
}

// Rotates a twist [v; w] (and its covariance) from the previous camera frame's coordinates into
// the current one's: x_cur = R^T x_prev for both blocks.
core::Mat6 blockRotation(const core::Mat3& R) {
  core::Mat6 A = core::Mat6::Zero();
  A.topLeftCorner<3, 3>() = R.transpose();
  A.bottomRightCorner<3, 3>() = R.transpose();
  return A;
}

}  // namespace

PlaneEvidence keypointEvidence(const PlaneObservation& o, const PlaneMotion& m,
                               const PlaneMotionOptions& opt) {
  PlaneEvidence e{m.own_T, m.own_information};
  if (!o.dense) return e;
  if (static_cast<int>(o.pairs.size()) < opt.min_matches) {
    e.information = core::Mat6::Zero();  // the dense term was all there was
    return e;
  }
  PlaneObservation kp = o;
  kp.dense.reset();
  const MotionSolve s = solveMotion({{&kp, 1.0}}, m.own_T, nullptr, opt);
  e.T = s.T;
  e.information = motionHessian({{&kp, 1.0}}, s.T, opt);
  return e;
}

double twistStatistic(const core::Vec6& x, const core::Mat6& C) {
  core::Mat6 S = 0.5 * (C + C.transpose());
  S.diagonal().array() += 1e-12 * (S.trace() + 1.0);
  const Eigen::LDLT<core::Mat6> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return 0.0;
  const double d2 = x.dot(ldlt.solve(x));
  return std::isfinite(d2) && d2 > 0.0 ? d2 : 0.0;
}

int RelativeMotionHistory::index(int i, int j) const {
  // Row i of the strict upper triangle starts after rows 0..i-1 (planes_ - 1 - r entries each).
  return i * (2 * planes_ - i - 1) / 2 + (j - i - 1);
}

const PairMotionSum* RelativeMotionHistory::pair(int i, int j) const {
  if (i == j || i < 0 || j < 0 || i >= planes_ || j >= planes_) return nullptr;
  if (j < i) std::swap(i, j);
  const int k = index(i, j);
  const PairMotionSum& p = pairs_[static_cast<std::size_t>(k)];
  return p.frames > 0 ? &p : nullptr;
}

double RelativeMotionHistory::statistic(int i, int j) const {
  const PairMotionSum* p = pair(i, j);
  return p ? twistStatistic(p->sum, p->covariance) : 0.0;
}

RelativeMotionHistory RelativeMotionHistory::update(const RelativeMotionHistory* previous,
                                                    const std::vector<PlaneObservation>& obs,
                                                    const std::vector<PlaneMotion>& motions,
                                                    double decay, const core::Mat3& step_rotation,
                                                    const PlaneMotionOptions& options,
                                                    bool parallel) {
  if (obs.size() != motions.size()) {
    throw core::ParameterError("RelativeMotionHistory::update: observations and motions differ");
  }
  if (!(decay >= 0.0 && decay < 1.0)) {
    throw core::ParameterError("RelativeMotionHistory::update: decay must be in [0, 1)");
  }
  RelativeMotionHistory h;
  h.planes_ = static_cast<int>(obs.size());
  h.step_rotation_ = step_rotation;
  const std::size_t pairs = static_cast<std::size_t>(h.planes_) *
                            static_cast<std::size_t>(std::max(h.planes_ - 1, 0)) / 2;
  h.pairs_.assign(pairs, PairMotionSum{});  // frames 0: no pair

  std::vector<core::Mat6> cov(obs.size());
  std::vector<core::SE3> T(obs.size());
  // One small Ceres solve per plane with a dense term: spread over OpenCV's threads, each plane
  // writing only its own slot (single-threaded solves), so the result is the same for any
  // thread count.
  const auto evidence = [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      if (!obs[i].measured()) continue;
      const PlaneEvidence e = keypointEvidence(obs[i], motions[i], options);
      T[i] = e.T;
      cov[i] = covarianceOf(e.information);
    }
  };
  const cv::Range all(0, static_cast<int>(obs.size()));
  if (parallel) {
    cv::parallel_for_(all, evidence);
  } else {
    evidence(all);
  }
  // The previous sums are in the previous step's camera coordinates; this step's twists in the
  // current previous-frame coordinates, one camera step later.
  const core::Mat6 A = previous ? blockRotation(previous->step_rotation_) : core::Mat6::Identity();
  for (int i = 0; i < h.planes_; ++i) {
    if (!obs[static_cast<std::size_t>(i)].measured()) continue;
    for (int j = i + 1; j < h.planes_; ++j) {
      if (!obs[static_cast<std::size_t>(j)].measured()) continue;
      const std::size_t k = static_cast<std::size_t>(h.index(i, j));
      PairMotionSum& s = h.pairs_[k];
      const core::SE3& Ti = T[static_cast<std::size_t>(i)];
      const core::SE3& Tj = T[static_cast<std::size_t>(j)];
      s.sum = (Tj * Ti.inverse()).log();
      s.covariance = cov[static_cast<std::size_t>(i)] + cov[static_cast<std::size_t>(j)];
      s.frames = 1;
      if (previous && decay > 0.0) {
        const int pi = obs[static_cast<std::size_t>(i)].prev_plane;
        const int pj = obs[static_cast<std::size_t>(j)].prev_plane;
        const PairMotionSum* old = previous->pair(pi, pj);
        if (old && pi != pj) {
          // The old sum is "pj relative to pi" for pi < pj; the other order flips its sign.
          const core::Vec6 old_sum = pi < pj ? old->sum : core::Vec6(-old->sum);
          s.sum += decay * (A * old_sum);
          s.covariance += decay * decay * (A * old->covariance * A.transpose());
          s.frames += old->frames;
        }
      }
    }
  }
  return h;
}

}  // namespace tessera::motion
