#pragma once
// The pairwise terms of eq. 3: the motion discrepancy f(T_i, T_j) of two neighbouring planes and
// the closed-form merge score b_ij (the b-step).
//
// f(T_i, T_j) = [e_i(T_j) + e_j(T_i)] - [e_i^* + e_j^*]: how much worse the two planes' data are
// explained by the other plane's motion. Two deliberate changes to the paper:
//
// 1. Baseline. The paper subtracts e_i(T_i) + e_j(T_j) at the current T's; we subtract the
//    planes' own optima e^* (the b = 0 solve; so the first b-step has the paper's value). With
//    the paper's baseline the T-step objective of T_i is (1 - lambda_1 sum_j b_ij) e_i(T_i) +
//    lambda_1 sum_j b_ij e_j(T_i): e_i gets a negative weight (a maximisation) once a plane has
//    more than 1/lambda_1 merged neighbours, and f = 0 for any two planes with one motion, so a
//    merge could never be undone. With e^* the T-step is the joint fit e_i(T) + lambda_1 sum_j
//    b_ij e_j(T) and f >= 0.
//
// 2. Where f is evaluated. At the uncoupled start (b = 0) T_i and T_j are the planes' own
//    estimates. When one plane is much better determined than the other (a 4 m wall with 150
//    keypoints next to a floor, a large floor next to a small box face), the weak plane's
//    estimate is off by its own uncertainty and e_strong(T_weak) is hundreds of chi-square
//    units for two planes of ONE body: b = 0, and with b = 0 the T-step never couples them, so
//    they stay apart forever. We therefore evaluate f also at the motion both planes would
//    share if merged, T_ij = argmin e_i + e_j (one Gauss-Newton step from the planes' own
//    optima with their Hessians), and take the smaller value: f_ij = min(f(T_i, T_j),
//    f(T_ij, T_ij)). The second is the likelihood-ratio statistic of "one motion" against "two
//    motions", chi-square with 6 dof when i and j move together, whatever their relative
//    precision. It is computed from the own optima, not from the coupled T's of later
//    iterations: a plane pulled half-way toward a neighbour of another body (0 < b < 1) must
//    not drag the scores of its own body's edges along. Once two planes are merged, the T-step
//    gives both the joint motion and f(T_i, T_j) comes down to about the same value.
//
// A side evaluated at a weak motion is left out of f(T_i, T_j): when plane i's motion is not
// measured (PlaneMotionStatus) and j's is, T_i is mostly the prior, and e_j(T_i) says nothing
// about whether i moves with j; f(T_i, T_j) is then e_i(T_j) - e_i^* alone.
//
// The b-step: eq. 3 is linear in b, so its exact minimiser is 0 or 1 (b = 1 iff lambda_1 f <
// lambda_2). We add the entropy regulariser tau sum [b ln b + (1 - b) ln(1 - b)], whose
// minimiser is the logistic b = sigmoid((lambda_2 - lambda_1 f) / tau) and which tends to the
// 0/1 solution as tau -> 0 (tau = 0 gives it exactly).
#include <vector>

#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_observations.h"

namespace tessera::motion {

struct MotionDiscrepancy {
  double f = 0;             ///< min(cross, shared): the value the b-step uses, chi-square units
  double cross = 0;         ///< f(T_i, T_j): the sides that count (see used_i, used_j)
  double shared = 0;        ///< f(T_ij, T_ij) at the shared motion
  double side_i = 0;        ///< e_i(T_j) - e_i^*
  double side_j = 0;        ///< e_j(T_i) - e_j^*
  bool used_i = true;       ///< side_i counted in cross
  bool used_j = true;       ///< side_j counted in cross
  core::SE3 shared_motion;  ///< T_ij
};

MotionDiscrepancy motionDiscrepancy(const PlaneObservation& oi, const PlaneMotion& mi,
                                    const PlaneObservation& oj, const PlaneMotion& mj,
                                    const PlaneMotionOptions& options);

/// How strongly the pairwise test can see a translation between planes i and j: the smallest
/// eigenvalue of the translation block of the parallel sum P = (H_i^-1 + H_j^-1)^-1 of their
/// own-motion Hessians (PlaneMotion::own_information), chi-square units per m^2. A translation
/// difference d raises f by at least about d^2 times this. 0 when either plane leaves some
/// translation unobserved (a bare plane term).
double translationDetectionPower(const PlaneMotion& mi, const PlaneMotion& mj);

/// The weight of edge (i, j) in the solver's smoothness G_r (TrackOptions::
/// smoothness_reference_translation): b_ij x min(1, d^2 translationDetectionPower / lambda_2),
/// i.e. b_ij only as far as the pairwise test could have told a translation of d apart.
/// d <= 0 returns b_ij (the paper's weight).
double smoothnessWeight(double b_ij, const PlaneMotion& mi, const PlaneMotion& mj, double d,
                        double lambda_2);

/// The shared motion of two planes: argmin of the quadratic models e_i(exp(x) own_T_i) ~
/// e_i^* + x^T H_i x and e_j likewise, from their own optima and Hessians (PlaneMotion).
core::SE3 sharedMotion(const PlaneMotion& mi, const PlaneMotion& mj);

/// The motion all of `planes` would share: Gauss-Newton fusion of their own optima with their
/// Hessians (as sharedMotion, for any number of planes).
core::SE3 sharedMotion(const std::vector<int>& planes, const std::vector<PlaneMotion>& motions);

/// f of two groups of planes (two candidate bodies), the group version of the shared-motion f:
/// sum over a u b of e_i(T_ab) minus the sums over a at T_a and over b at T_b, all at shared
/// motions. rigid_bodies.h uses it to test each union of the connected components.
double groupDiscrepancy(const std::vector<int>& a, const std::vector<int>& b,
                        const std::vector<PlaneObservation>& observations,
                        const std::vector<PlaneMotion>& motions, const PlaneMotionOptions& options);

/// The closed-form b of one edge: sigmoid((lambda_2 - lambda_1 f) / tau); for tau = 0 the hard
/// 1 / 0 (1/2 exactly at lambda_1 f = lambda_2).
double mergeScore(double f, const MultimotionOptions& options);
/// The largest f whose mergeScore exceeds options.merge_threshold: (lambda_2 - tau
/// ln(b^ / (1 - b^))) / lambda_1 (23.4 with the defaults); infinite with lambda_1 = 0.
double mergeLimit(const MultimotionOptions& options);

/// The per-edge part of the regularised eq. 3 that mergeScore minimises over b in [0, 1]:
/// b (lambda_1 f - lambda_2) + tau [b ln b + (1 - b) ln(1 - b)]. For tests and plots.
double edgeObjective(double b, double f, const MultimotionOptions& options);

}  // namespace tessera::motion
