#include "slam/motion/plane_observations.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "slam/core/error.h"

namespace tessera::motion {

const char* toString(PlaneMotionStatus s) {
  switch (s) {
    case PlaneMotionStatus::kMeasured:
      return "measured";
    case PlaneMotionStatus::kPlanePrior:
      return "plane+prior";
    case PlaneMotionStatus::kUnknown:
      return "unknown";
  }
  return "?";
}

std::optional<DenseMotionTerm> makeDenseMotionTerm(const core::SE3& T,
                                                   const core::Mat6& information,
                                                   const PlaneMotionOptions& opt) {
  if (!(opt.dense_weight > 0.0) || !information.allFinite()) return std::nullopt;
  // A free direction gets 1 m / 1 rad of standard deviation, so the inverse exists.
  const core::Mat6 A = opt.dense_weight * information + core::Mat6::Identity();
  const Eigen::LDLT<core::Mat6> ldlt(A);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  core::Mat6 cov = ldlt.solve(core::Mat6::Identity());
  const double st = opt.dense_sigma_floor_translation;
  const double sr = opt.dense_sigma_floor_rotation_deg * M_PI / 180.0;
  for (int k = 0; k < 3; ++k) {
    cov(k, k) += st * st;
    cov(k + 3, k + 3) += sr * sr;
  }
  DenseMotionTerm t;
  t.T = T;
  // Symmetrised into fresh matrices: `m = 0.5 * (m + m.transpose())` in place aliases (Eigen
  // reads entries it has already overwritten).
  t.covariance = 0.5 * (cov + cov.transpose());
  const core::Mat6 inv = t.covariance.inverse();
  const core::Mat6 info = 0.5 * (inv + inv.transpose());
  const Eigen::LLT<core::Mat6> llt(info);
  if (llt.info() != Eigen::Success || !info.allFinite()) return std::nullopt;
  t.sqrt_information = llt.matrixU();
  return t;
}

core::Vec6 denseResidual(const DenseMotionTerm& term, const core::SE3& T) {
  const core::Mat3 dR = T.rotation() * term.T.rotation().transpose();
  core::Vec6 d;
  d.head<3>() = T.translation() - dR * term.T.translation();
  d.tail<3>() = core::logSO3(dR);
  return d;
}

PlaneMotionStatus classifyObservation(const PlaneObservation& o, const PlaneMotionOptions& opt) {
  if (o.dense) {
    // The translation block of the term's covariance bounds what the dense pixels determine.
    const double worst = Eigen::SelfAdjointEigenSolver<core::Mat3>(
                             o.dense->covariance.topLeftCorner<3, 3>(), Eigen::EigenvaluesOnly)
                             .eigenvalues()(2);
    if (worst <= opt.dense_measured_sigma * opt.dense_measured_sigma) {
      return PlaneMotionStatus::kMeasured;
    }
  }
  const int n = static_cast<int>(o.pairs.size());
  bool spread = false;
  if (n >= opt.min_matches && n >= 3) {
    core::Vec3 mean = core::Vec3::Zero();
    for (const KeypointPair& p : o.pairs) mean += p.cur;
    mean /= n;
    core::Mat3 C = core::Mat3::Zero();
    for (const KeypointPair& p : o.pairs) C += (p.cur - mean) * (p.cur - mean).transpose();
    C /= n;
    // Eigenvalues ascending: the middle one is the spread across the points' main direction.
    const double second =
        Eigen::SelfAdjointEigenSolver<core::Mat3>(C, Eigen::EigenvaluesOnly).eigenvalues()(1);
    spread = second >= opt.min_spread * opt.min_spread;
  }
  if (spread) return PlaneMotionStatus::kMeasured;
  return o.plane_term ? PlaneMotionStatus::kPlanePrior : PlaneMotionStatus::kUnknown;
}

KeypointPair makeKeypointPair(const core::Vec3& prev, const core::Mat3& cov_prev,
                              const core::Vec3& cur, const core::Mat3& cov_cur, const core::Mat3& R,
                              int match) {
  const core::Mat3 C = cov_prev + R * cov_cur * R.transpose();
  const Eigen::LLT<core::Mat3> llt(C);
  if (llt.info() != Eigen::Success || !C.allFinite()) {
    throw core::ComputeError("makeKeypointPair: keypoint covariance is not positive definite");
  }
  KeypointPair p;
  p.prev = prev;
  p.cur = cur;
  p.whitening = llt.matrixL().solve(core::Mat3::Identity());
  p.match = match;
  return p;
}

PlaneTerm makePlaneTerm(const core::Vec3& cur_normal, double cur_d, const core::Vec3& prev_normal,
                        double prev_d) {
  PlaneTerm t;
  t.cur_normal = cur_normal.normalized();
  t.cur_d = cur_d;
  t.prev_normal = prev_normal.normalized();
  t.prev_d = prev_d;
  // chart = [x y z] with z = -n: any completion works (q is compared in the same chart on both
  // sides); this one is deterministic and gives chart = I for n = (0, 0, -1).
  const core::Vec3 z = -t.cur_normal;
  const core::Vec3 a = std::abs(z.x()) > 0.9 ? core::Vec3::UnitY() : core::Vec3::UnitX();
  const core::Vec3 x = (a - a.dot(z) * z).normalized();
  t.chart.col(0) = x;
  t.chart.col(1) = z.cross(x);
  t.chart.col(2) = z;
  return t;
}

std::vector<PlaneObservation> buildPlaneObservations(
    const segment::FrameSegmentation& prev, const segment::FrameSegmentation& cur,
    const FrameFeatures& prev_f, const FrameFeatures& cur_f,
    const std::vector<KeypointMatch>& matches, const PlaneAssociation& association,
    const PlaneMotionOptions& opt, const core::Mat3& whitening_rotation) {
  const int P = static_cast<int>(cur.planes.size());
  if (static_cast<int>(association.prev_of_cur.size()) != P) {
    throw core::ParameterError("buildPlaneObservations: association has " +
                               std::to_string(association.prev_of_cur.size()) + " entries for " +
                               std::to_string(P) + " current planes");
  }
  if (prev_f.points.size() != prev_f.size() || cur_f.points.size() != cur_f.size() ||
      prev_f.covariances.size() != prev_f.size() || cur_f.covariances.size() != cur_f.size() ||
      prev_f.segment.size() != prev_f.size() || cur_f.segment.size() != cur_f.size()) {
    throw core::ParameterError("buildPlaneObservations: inconsistent FrameFeatures arrays");
  }
  std::vector<PlaneObservation> obs(P);
  for (int i = 0; i < P; ++i) {
    PlaneObservation& o = obs[i];
    o.plane = i;
    o.pixels = cur.planes[i].pixels;
    const int ip = association.prev_of_cur[i];
    if (ip >= static_cast<int>(prev.planes.size())) {
      throw core::ParameterError("buildPlaneObservations: associated previous plane " +
                                 std::to_string(ip) + " does not exist");
    }
    o.prev_plane = ip;
    const double jaccard =
        i < static_cast<int>(association.jaccard.size()) ? association.jaccard[i] : 1.0;
    if (ip >= 0 && jaccard >= opt.min_plane_term_jaccard) {
      o.plane_term = makePlaneTerm(cur.planes[i].normal, cur.planes[i].d, prev.planes[ip].normal,
                                   prev.planes[ip].d);
      // A segment that kept its extent (pixel counts within stable_extent_ratio) has plane
      // parameters accurate to ~2 mm on Kinect data, one that grew or shrank to centimetres.
      const double a = cur.planes[i].pixels, b = prev.planes[ip].pixels;
      if (opt.stable_extent_lambda_h > 0.0 && opt.lambda_h > 0.0 &&
          std::min(a, b) >= opt.stable_extent_ratio * std::max(a, b)) {
        o.plane_term->weight = opt.stable_extent_lambda_h / opt.lambda_h;
      }
    }
  }
  for (std::size_t m = 0; m < matches.size(); ++m) {
    const KeypointMatch& k = matches[m];
    if (k.prev < 0 || k.cur < 0 || k.prev >= static_cast<int>(prev_f.size()) ||
        k.cur >= static_cast<int>(cur_f.size())) {
      throw core::ParameterError("buildPlaneObservations: match " + std::to_string(m) +
                                 " has a keypoint index out of range");
    }
    const int i = cur_f.segment[k.cur];
    if (i < 0 || i >= P) continue;  // on a super-pixel
    PlaneObservation& o = obs[i];
    if (opt.require_associated_plane && o.prev_plane >= 0 &&
        prev_f.segment[k.prev] != o.prev_plane) {
      continue;
    }
    o.pairs.push_back(makeKeypointPair(prev_f.points[k.prev], prev_f.covariances[k.prev],
                                       cur_f.points[k.cur], cur_f.covariances[k.cur],
                                       whitening_rotation, static_cast<int>(m)));
  }
  for (PlaneObservation& o : obs) o.status = classifyObservation(o, opt);
  return obs;
}

}  // namespace tessera::motion
