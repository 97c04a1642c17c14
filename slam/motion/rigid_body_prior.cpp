#include "slam/motion/rigid_body_prior.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "slam/motion/rigid_fit.h"

namespace tessera::motion {

namespace {

// SplitMix64 (Steele, Lea, Flood 2014): tiny, fully specified, so the samples are the same on
// every platform and standard library (std::uniform_int_distribution is not).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, n), n < 2^31 (multiply-shift on the top 32 bits; the bias of n / 2^32 is
  /// irrelevant for sampling).
  int below(int n) {
    return static_cast<int>(((next() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }

 private:
  std::uint64_t state_;
};

struct Candidate {
  const KeypointPair* pair;
  int plane;  // index into the body's plane list
};

double whitenedSquared(const KeypointPair& p, const core::SE3& T) {
  return (p.whitening * (p.prev - T * p.cur)).squaredNorm();
}

// Three current points far enough apart and from collinear for a stable fit.
bool wellSpread(const core::Vec3& a, const core::Vec3& b, const core::Vec3& c, double spread) {
  const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
  if (std::min({ab, bc, ca}) < spread) return false;
  const double twice_area = (b - a).cross(c - a).norm();
  return twice_area / std::max({ab, bc, ca}) >= spread;  // smallest triangle height
}

int adaptiveIterations(int inliers, int n, const RigidBodyPriorOptions& opt) {
  const double w = static_cast<double>(inliers) / n;
  const double w3 = w * w * w;
  if (w3 >= 1.0 - 1e-12) return opt.min_iterations;
  if (w3 <= 1e-12) return opt.max_iterations;
  const double k = std::ceil(std::log(1.0 - opt.confidence) / std::log(1.0 - w3));
  return static_cast<int>(std::clamp(k, static_cast<double>(opt.min_iterations),
                                     static_cast<double>(opt.max_iterations)));
}

core::Mat6 invertInformation(const core::Mat6& H) {
  const Eigen::SelfAdjointEigenSolver<core::Mat6> es(0.5 * (H + H.transpose()));
  const Eigen::Matrix<double, 6, 1> inv = es.eigenvalues().cwiseMax(1e-6).cwiseInverse();
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

core::Mat6 priorInformation(const MotionPrior& p) {
  core::Mat6 I = core::Mat6::Zero();
  I.diagonal() << core::Vec3::Constant(1.0 / (p.sigma_translation * p.sigma_translation)),
      core::Vec3::Constant(1.0 / (p.sigma_rotation * p.sigma_rotation));
  return I;
}

}  // namespace

std::uint64_t bodySeed(std::uint64_t seed, int index) {
  SplitMix64 g(seed ^ (0x632be59bd9b4e019ULL * (static_cast<std::uint64_t>(index) + 1)));
  return g.next();
}

RigidBodyPrior estimateRigidBodyPrior(const std::vector<const PlaneObservation*>& planes,
                                      const core::SE3& initial, const MotionPrior& weak_prior,
                                      std::uint64_t seed, const RigidBodyPriorOptions& opt,
                                      const PlaneMotionOptions& popt) {
  RigidBodyPrior out;
  std::vector<Candidate> all;
  for (std::size_t p = 0; p < planes.size(); ++p) {
    for (const KeypointPair& k : planes[p]->pairs) all.push_back({&k, static_cast<int>(p)});
  }
  const int n = static_cast<int>(all.size());
  out.keypoints = n;

  // RANSAC: 3-point Kabsch, inliers by the whitened chi-square test, MSAC cost breaks ties.
  core::SE3 best_T = initial;
  int best_inliers = 0;
  double best_cost = 0.0;
  if (n >= 3) {
    SplitMix64 rng(seed);
    int needed = opt.max_iterations;
    for (int it = 0; it < needed && it < opt.max_iterations; ++it) {
      ++out.iterations;
      const int a = rng.below(n);
      int b = rng.below(n - 1);
      b += b >= a;
      int c = rng.below(n - 2);
      c += c >= std::min(a, b);
      c += c >= std::max(a, b);
      const core::Vec3 cur[3] = {all[a].pair->cur, all[b].pair->cur, all[c].pair->cur};
      const core::Vec3 prev[3] = {all[a].pair->prev, all[b].pair->prev, all[c].pair->prev};
      if (!wellSpread(cur[0], cur[1], cur[2], opt.min_sample_spread)) continue;
      const std::optional<core::SE3> T = fitRigidTransform(cur, prev, 3);
      if (!T) continue;
      int inliers = 0;
      double cost = 0.0;
      for (const Candidate& k : all) {
        const double s = whitenedSquared(*k.pair, *T);
        inliers += s < opt.inlier_chi2;
        cost += std::min(s, opt.inlier_chi2);
      }
      if (inliers > best_inliers || (inliers == best_inliers && inliers > 0 && cost < best_cost)) {
        best_inliers = inliers;
        best_cost = cost;
        best_T = *T;
        needed = adaptiveIterations(inliers, n, opt);
      }
    }
  }

  if (best_inliers >= 3) {
    // Refine on the inliers with the body's plane terms; re-select the inliers; repeat.
    core::SE3 T = best_T;
    std::vector<PlaneObservation> subsets(planes.size());
    std::vector<WeightedObservation> terms;
    for (int round = 0; round <= opt.refine_rounds; ++round) {
      for (std::size_t p = 0; p < planes.size(); ++p) {
        subsets[p].plane = planes[p]->plane;
        subsets[p].plane_term = planes[p]->plane_term;
        subsets[p].pairs.clear();
      }
      int inliers = 0;
      for (const Candidate& k : all) {
        if (whitenedSquared(*k.pair, T) < opt.inlier_chi2) {
          subsets[k.plane].pairs.push_back(*k.pair);
          ++inliers;
        }
      }
      out.inliers = inliers;
      terms.clear();
      for (const PlaneObservation& s : subsets) terms.push_back({&s, 1.0});
      if (round == opt.refine_rounds || inliers < 3) break;
      T = solveMotion(terms, T, nullptr, popt).T;
    }
    out.T = T;
    out.reliable = out.inliers >= opt.min_inliers;
    core::Mat6 H = motionHessian(terms, T, popt);
    if (!out.reliable) H += priorInformation(weak_prior);
    out.covariance = invertInformation(H);
    if (out.reliable && opt.dense_refinement) {
      bool any = false;
      for (std::size_t p = 0; p < planes.size(); ++p) {
        subsets[p].dense = planes[p]->dense;
        any = any || subsets[p].dense.has_value();
      }
      if (any) out.dense_T = solveMotion(terms, T, nullptr, popt).T;
    }
  }
  if (best_inliers < 3 || !out.reliable) {
    // Fallback: all the body's data (Huber-robust) with the weak prior.
    std::vector<WeightedObservation> terms;
    for (const PlaneObservation* p : planes) terms.push_back({p, 1.0});
    out.T = solveMotion(terms, initial, &weak_prior, popt).T;
    out.inliers = 0;
    for (const Candidate& k : all) out.inliers += whitenedSquared(*k.pair, out.T) < opt.inlier_chi2;
    out.reliable = false;
    out.covariance =
        invertInformation(motionHessian(terms, out.T, popt) + priorInformation(weak_prior));
  }
  out.inlier_ratio = n > 0 ? static_cast<double>(out.inliers) / n : 0.0;
  return out;
}

}  // namespace tessera::motion
