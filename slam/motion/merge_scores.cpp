#include "slam/motion/merge_scores.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace tessera::motion {

core::SE3 sharedMotion(const PlaneMotion& mi, const PlaneMotion& mj) {
  // own_T_j = exp(d) own_T_i; minimise x^T H_i x + (x - d)^T H_j (x - d). A relative ridge
  // keeps the solve defined when neither plane constrains some dof (two bare plane terms).
  const core::Vec6 d = (mj.own_T * mi.own_T.inverse()).log();
  core::Mat6 H = mi.own_information + mj.own_information;
  H.diagonal().array() += 1e-9 * (H.trace() + 1.0);
  const core::Vec6 x = H.ldlt().solve(mj.own_information * d);
  return core::SE3::exp(x) * mi.own_T;
}

core::SE3 sharedMotion(const std::vector<int>& planes, const std::vector<PlaneMotion>& m) {
  const core::SE3& ref = m[planes.front()].own_T;
  const core::SE3 ref_inv = ref.inverse();
  core::Mat6 H = core::Mat6::Zero();
  core::Vec6 g = core::Vec6::Zero();
  for (int i : planes) {
    H += m[i].own_information;
    g += m[i].own_information * (m[i].own_T * ref_inv).log();
  }
  H.diagonal().array() += 1e-9 * (H.trace() + 1.0);
  return core::SE3::exp(H.ldlt().solve(g)) * ref;
}

double groupDiscrepancy(const std::vector<int>& a, const std::vector<int>& b,
                        const std::vector<PlaneObservation>& obs, const std::vector<PlaneMotion>& m,
                        const PlaneMotionOptions& opt) {
  auto cost = [&](const std::vector<int>& planes, const core::SE3& T) {
    double e = 0.0;
    for (int i : planes) e += planeCost(obs[i], T, opt);
    return e;
  };
  std::vector<int> ab = a;
  ab.insert(ab.end(), b.begin(), b.end());
  return cost(ab, sharedMotion(ab, m)) - cost(a, sharedMotion(a, m)) - cost(b, sharedMotion(b, m));
}

MotionDiscrepancy motionDiscrepancy(const PlaneObservation& oi, const PlaneMotion& mi,
                                    const PlaneObservation& oj, const PlaneMotion& mj,
                                    const PlaneMotionOptions& opt) {
  MotionDiscrepancy d;
  d.side_i = planeCost(oi, mj.T, opt) - mi.own_cost;
  d.side_j = planeCost(oj, mi.T, opt) - mj.own_cost;
  d.used_j = !(!oi.measured() && oj.measured());
  d.used_i = !(!oj.measured() && oi.measured());
  d.cross = (d.used_i ? d.side_i : 0.0) + (d.used_j ? d.side_j : 0.0);
  d.shared_motion = sharedMotion(mi, mj);
  d.shared = planeCost(oi, d.shared_motion, opt) - mi.own_cost +
             planeCost(oj, d.shared_motion, opt) - mj.own_cost;
  d.f = std::min(d.cross, d.shared);
  return d;
}

double mergeLimit(const MultimotionOptions& opt) {
  if (!(opt.lambda_1 > 0.0)) return std::numeric_limits<double>::infinity();
  const double b = opt.merge_threshold;
  const double logit = opt.tau > 0.0 ? opt.tau * std::log(b / (1.0 - b)) : 0.0;
  return (opt.lambda_2 - logit) / opt.lambda_1;
}

double mergeScore(double f, const MultimotionOptions& opt) {
  const double a = opt.lambda_2 - opt.lambda_1 * f;
  if (opt.tau <= 0.0) return a > 0.0 ? 1.0 : (a < 0.0 ? 0.0 : 0.5);
  const double x = a / opt.tau;
  // Stable on both tails.
  if (x >= 0.0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

double edgeObjective(double b, double f, const MultimotionOptions& opt) {
  auto xlogx = [](double x) { return x > 0.0 ? x * std::log(x) : 0.0; };
  return b * (opt.lambda_1 * f - opt.lambda_2) + opt.tau * (xlogx(b) + xlogx(1.0 - b));
}

double translationDetectionPower(const PlaneMotion& mi, const PlaneMotion& mj) {
  // P = H_i (H_i + H_j)^-1 H_j: the parallel sum, defined also for singular H (a plane without
  // keypoints has rank 3); a tiny ridge keeps the solve finite when both are singular in the
  // same direction, which then correctly yields ~0 power there.
  const core::Mat6& hi = mi.own_information;
  const core::Mat6& hj = mj.own_information;
  if (!hi.allFinite() || !hj.allFinite()) return 0.0;
  core::Mat6 sum = hi + hj;
  const double ridge = 1e-9 * std::max(1.0, sum.diagonal().cwiseAbs().maxCoeff());
  sum.diagonal().array() += ridge;
  const Eigen::LDLT<core::Mat6> ldlt(sum);
  if (ldlt.info() != Eigen::Success) return 0.0;
  const core::Mat6 p = hi * ldlt.solve(hj);
  const core::Mat3 ptt = 0.5 * (p.topLeftCorner<3, 3>() + p.topLeftCorner<3, 3>().transpose());
  const Eigen::SelfAdjointEigenSolver<core::Mat3> es(ptt, Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(0));
}

double smoothnessWeight(double b_ij, const PlaneMotion& mi, const PlaneMotion& mj, double d,
                        double lambda_2) {
  if (d <= 0.0) return b_ij;
  const double power = translationDetectionPower(mi, mj);
  return b_ij * std::min(1.0, d * d * power / std::max(lambda_2, 1e-12));
}

}  // namespace tessera::motion
