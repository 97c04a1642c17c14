#pragma once
// Parameters of stages 3-4 (per-plane motion, eq. 2; multimotion segmentation into rigid bodies,
// eq. 3; the RANSAC motion prior of every body): the options struct of the stage with its two
// parts. All costs are in chi-square units: a keypoint residual is whitened by its depth-noise
// covariance, so one 1-sigma 3D error costs 1 (Ceres' own cost is half of these numbers).
// docs/motion.md explains how the defaults were chosen and what they separate.
#include <cstdint>

namespace tessera::motion {

/// The per-plane cost e_i(T) of eq. 2 and its Ceres solve.
struct PlaneMotionOptions {
  /// Huber threshold on the whitened 3D keypoint residual ||x_prev - T x_cur||_Sigma (unitless,
  /// in standard deviations): sqrt(7.815) = 2.796, the 95 % chi-square bound for 3 dof that
  /// ORB-SLAM2 uses for 3D points. Inliers cost their chi-square, outliers grow only linearly.
  double huber_delta = 2.796;
  /// lambda_h of eq. 2: weight of ||q(Pi_i) - q(T^-T Pi_i')||^2, per rad^2 (angles) and per m^2
  /// (distance). 1e4 = 1 / 0.01^2: a plane discrepancy of 0.01 rad (0.57 deg) or 1 cm costs as
  /// much as one 1-sigma keypoint coordinate. That is the accuracy of a segmented plane's
  /// parameters across frames (border pixels, depth bias), not their much smaller formal
  /// variance, so the plane term helps planes with few keypoints without overruling many
  /// keypoints that see an in-plane motion the plane term is blind to.
  double lambda_h = 1e4;
  /// lambda_h for plane terms whose segment kept its extent between the frames (pixel counts
  /// within stable_extent_ratio of each other); 0 = off (lambda_h for every term). Measured
  /// against ground truth (docs/motion.md, session 8): on 7-Scenes kitchen such pairs have
  /// plane-offset errors of 1.7 mm median / 10 mm at 90 %, pairs whose extent changed by more
  /// than 15 % 17-32 mm median; rendered planes 0.1-0.2 mm. 1e5 (3.2 mm) lets a keypoint-poor
  /// box face moving 1 cm per frame along its normal cost f ~ 10 instead of 1 against the floor.
  /// Off by default: with 1e5, the real-based sequences gain (geometric-mean ATE 0.936, kitchen
  /// windows 0.84, overtake no longer worse than its prior) and the synthetic ones lose (1.031).
  double stable_extent_lambda_h = 0.0;
  /// Pixel-count ratio min / max at or above which a plane term counts as stable (0.95: the
  /// bucket with 1.7 mm median error above).
  double stable_extent_ratio = 0.95;
  /// A plane's motion counts as measured with at least this many keypoint matches (3: the
  /// minimum for a rigid fit). Fewer, or a degenerate spread, and the plane gets the fallback of
  /// PlaneMotionStatus (plane term plus a weak motion prior).
  int min_matches = 3;
  /// ... and when the current keypoints spread at least this far across the plane, metres: the
  /// second principal standard deviation of their positions. 2 cm rejects (near) collinear sets
  /// whose rotation about their line is unobservable.
  double min_spread = 0.02;
  /// Use only matches whose previous keypoint lies on the associated previous plane i' (the
  /// paper's chi_ii'). Drops matches of keypoints that changed segment at plane borders, which
  /// are mostly silhouette corners that are not points of any one rigid body. Matches of planes
  /// without an associated previous plane are always kept.
  bool require_associated_plane = true;
  /// The plane term is used only when the association's Jaccard index of the two masks is at
  /// least this. Below it the segments are not the same extent of surface (split or merged
  /// between the frames, e.g. two coplanar faces of adjacent boxes fused into one plane in one
  /// frame: seen at J = 0.47 in the benchmark scene, against 0.7-0.98 for true matches), and
  /// their parameters differ by more than the plane term's 1 cm / 0.6 deg, which biased a far,
  /// keypoint-poor face by 15 cm. The keypoint matches are kept.
  double min_plane_term_jaccard = 0.6;
  /// Standard deviation of the weak motion prior on translation, metres, for planes whose
  /// motion is not measured (plane term alone fixes only 3 of 6 dof). 5 cm is about what a
  /// robot or a pushed box moves in one 30 Hz frame: it fills the unobservable dof without
  /// competing with any measurement.
  double prior_sigma_translation = 0.05;
  /// Same for rotation, degrees per frame (3 deg/frame = 90 deg/s, a fast turn).
  double prior_sigma_rotation_deg = 3.0;
  /// Dense evidence (ours, off at 0): each plane's own dense motion (track::
  /// estimateSegmentMotions, its pixels alone) enters e_i as a quadratic term around that
  /// motion with this multiple of its information. The pixels' residuals are correlated and
  /// carry the sensor's systematic errors, so the raw information (thousands of pixels) is
  /// over-confident; the scale and the floors below bound what the term may claim.
  double dense_weight = 1.0;
  /// Standard deviations added to the dense motion's covariance (after scaling): the
  /// per-frame accuracy a plane's dense motion is trusted to, metres and degrees.
  double dense_sigma_floor_translation = 0.002;
  double dense_sigma_floor_rotation_deg = 0.1;
  /// A plane with a dense term counts as measured (PlaneMotionStatus::kMeasured) when its
  /// largest translation standard deviation under the term is at most this, metres.
  double dense_measured_sigma = 0.01;
  /// Gauss-Newton steps of the dense motions: at most this many on the coarsest level used
  /// (track::SegmentMotionOptions::coarsest_iterations) and on each finer one (iterations);
  /// a level stops early once no plane moves.
  int dense_coarsest_iterations = 3;
  int dense_iterations = 3;
  /// Start a plane's dense motion at its associated previous plane's dense motion (a constant
  /// egocentric velocity) instead of the frame's expected camera motion, where its pixels agree
  /// with that better on the coarsest level.
  bool dense_previous_start = false;
  /// Levenberg-Marquardt iterations per solve (Ceres). The problems have 6 unknowns and start
  /// within a few cm / deg of the optimum; 20 is never reached in the tests (typical: 3-6).
  int max_iterations = 20;
  /// Ceres' relative function tolerance. 1e-8 lets the solve get to well below 0.1 mm / 0.01 deg.
  double function_tolerance = 1e-8;
};

/// RANSAC of every rigid body's egocentric motion prior xi~_m on all its keypoint matches.
struct RigidBodyPriorOptions {
  /// A match is an inlier when its whitened squared residual is below this (chi-square, 3 dof):
  /// 11.34 = 99 %. The threshold in metres is thus sqrt(11.34) = 3.4 depth-noise standard
  /// deviations of the two keypoints: about 2.5 cm at 1.5 m, 6 cm at 3 m.
  double inlier_chi2 = 11.34;
  /// Probability that at least one all-inlier minimal sample was drawn; sets the adaptive
  /// number of iterations log(1 - p) / log(1 - w^3) for the current inlier ratio w.
  double confidence = 0.999;
  /// Iterations are at least this (a few samples cost microseconds and protect against a lucky
  /// first sample that stops the adaptive count too early) ...
  int min_iterations = 16;
  /// ... and at most this: enough for 30 % inliers at 99.9 % confidence (253 samples).
  int max_iterations = 300;
  /// Samples whose three current points are closer than this to each other or to collinear
  /// (triangle height) are rejected, metres: the 3-point fit would amplify noise.
  double min_sample_spread = 0.03;
  /// A body's prior is "reliable" with at least this many inliers (6: twice the minimal sample,
  /// so the refinement is over-determined).
  int min_inliers = 6;
  /// Refinement rounds on the inliers: solve eq. 2 over the inliers plus the body's plane terms,
  /// re-select inliers at the refined motion, repeat. 2 rounds settle the inlier set.
  int refine_rounds = 2;
  /// After the refinement, each reliable body's motion is also solved with its planes' dense
  /// terms (RigidBodyPrior::dense_T): its pixels determine a body 2-3x better per frame than
  /// its keypoints (docs/motion.md, "Session 10"). T, which stage 5 uses, stays the keypoints':
  /// fed to the tracker, dense_T lost (ATE 1.24x synthetic, 1.28x real), its errors being
  /// systematic over frames where the keypoints' are white.
  bool dense_refinement = true;
  /// Seed of the samplers: body m uses a generator seeded from (seed, m), so the result does not
  /// depend on which thread handles which body.
  std::uint64_t seed = 0x7e55e7a;
};

struct MultimotionOptions {
  PlaneMotionOptions plane;
  RigidBodyPriorOptions prior;
  /// lambda_1 of eq. 3: weight of the pairwise motion discrepancy f(T_i, T_j). 1 keeps f in the
  /// same chi-square units as e_i, so in the T-step a merged neighbour's data count fully (a
  /// joint fit) and lambda_2 is directly a threshold on f.
  double lambda_1 = 1.0;
  /// lambda_2 of eq. 3: reward per merged edge, i.e. the f at which b = 1/2. 30: above the 99.9 %
  /// quantile of the likelihood-ratio statistic of two planes with one motion (chi-square, 6
  /// dof: 22.5) and far below the f of two box faces moving 1 cm or 0.5 deg apart (~100-1000).
  double lambda_2 = 30.0;
  /// tau, temperature of the entropy regulariser of b (same units as f): b_ij =
  /// sigmoid((lambda_2 - lambda_1 f_ij) / tau). 3 gives b > 0.9 for f < 23.4 and b < 0.1 for
  /// f > 36.6: soft enough that the T-step couples plausible pairs before they are certain, sharp
  /// compared with the gap between one and two motions. tau = 0 is the hard 0/1 solution.
  double tau = 3.0;
  /// Planes i, j merge into one rigid body when b_ij exceeds this (the paper: 0.9).
  double merge_threshold = 0.9;
  /// Test every union of the connected components: two groups of planes become one body only if
  /// the b of the two whole groups (groupDiscrepancy) also exceeds merge_threshold. Without it a
  /// single edge of a plane with few keypoints that passed by chance chains a moving box to the
  /// floor (seen in the rendered tests: a 16-match face of a box moving 1 cm); with it the test
  /// has the power of all the group's keypoints. false = the paper's plain components.
  bool check_unions = true;
  /// After the connected components, also merge bodies that are NOT adjacent in E_p when the
  /// group test passes (b(f_group) > merge_threshold over their measured planes, lowest f
  /// first). E_p only joins planes that touch in the image; a floor cut in two by a box, or a
  /// wall seen on both sides of a person, otherwise stays several "static" bodies although
  /// their keypoints say they move as one (7-Scenes kitchen: 42 % of the measured planes in the
  /// largest body without it). Bodies of weak planes only are left alone (no evidence).
  /// false = the paper's bodies (components of E_p).
  bool merge_disconnected = true;
  /// ... but only between bodies whose own planes fix their translation to this standard
  /// deviation (largest eigenvalue of the translation block of the inverse summed Hessian), m.
  /// 2 cm: a wall at 3.6 m with 150 keypoints qualifies (1.2 cm), a single box face at 3-4 m
  /// with 10-50 keypoints does not (3-15 cm); testing such a face against every body finds one
  /// it fits by chance (synthetic `overtake`: purity 0.90 -> 0.74 without this gate).
  double merge_disconnected_max_sigma = 0.02;
  /// A plane whose motion is not measured joins the body of its best merged neighbour only if
  /// that body's f is lower than every other candidate body's by at least this (chi-square
  /// units; f is -2 log-likelihood, so 2 ln 9 = 4.39 is odds of 9:1, the confidence of b > 0.9).
  /// A bare floor patch between boxes that slide on the floor fits every box's motion equally
  /// (f = 0 to all): it stays a body of its own (unreliable) instead of joining one at random.
  double weak_plane_margin = 4.39;
  /// Decay a of the pairwise relative-motion history (relative_motion_history.h): each pair of
  /// measured planes also gets the chi-square statistic of its relative motion summed along
  /// the plane tracks, D_t = a D_t-1 + delta_t (effective window 1 / (1 - a) frames), and an
  /// edge's f, a union's and a disconnected merge's group f are raised to it where it is
  /// larger. A slow mover (2 mm per frame against a floor with 60 keypoints) is inside one
  /// frame pair's noise but not inside ten. 0 = off (the paper's per-frame eq. 3). 0.9 (a
  /// window of ~10 frames, 1/3 s at 30 Hz), measured in session 14 (docs/motion.md) against
  /// 0.8 and 0.95: `tessera run` ATE geometric mean 0.896 of the per-frame test's on the 17
  /// synthetic sequences (0.905 / 0.887), 1.01 on ten real-based ones (0.975 / 1.00, within
  /// the spread of single real runs); purity overtake 0.774 -> 0.822 (0.783 / 0.884); the
  /// kitchen's static-body share 0.538 -> 0.506 (0.518 / 0.500).
  double history_decay = 0.9;
  /// Frames k of stage 4's long baseline (plane_baseline.h): every pair of measured planes also
  /// gets the chi-square of its relative motion measured directly against a frame k back
  /// (keypoints matched against that frame, planes associated by persistent id), and an edge's
  /// f, a union's and a disconnected merge's group f are raised to it where it is larger, as
  /// with the history. The history sums per-frame relative motions, whose noise grows with the
  /// window; a direct match has the noise of one pair, so a stack that starts slowly separates
  /// sooner (long-loop: frame 72 instead of 83). 0 = off. 10 (1/3 s at 30 Hz, the history's
  /// window), measured in session 25 (docs/motion.md) against off, 6 and 15: see there.
  int baseline_frames = 10;
  /// Frames whose statistics calibrate stage 4's tests against the sensor
  /// (statistic_calibration.h: every f and pair statistic is divided by max(1, its
  /// calibration_quantile over these frames / the chi-square's)). 0 = off (the model's
  /// covariances as they are). See docs/motion.md "Session 26" for the measured choice.
  int calibration_frames = 30;
  /// q of the calibration: low, so that the pairs within bodies decide it even where most
  /// pairs straddle a mover (0.1: nine in ten pairs may lie across bodies).
  double calibration_quantile = 0.1;
  /// Values a statistic's pool needs before its scale leaves 1 (a few frames' edges).
  int calibration_min_samples = 50;
  /// T-steps of the alternation (the first with b = 0 is the per-plane solve of eq. 2). It stops
  /// earlier when no b changes by more than `b_tolerance`. 4: b settles in 2-3 in the tests.
  int max_iterations = 4;
  /// See max_iterations; also, a plane whose edges' b all changed less than this keeps its T.
  double b_tolerance = 1e-3;
  /// Neighbour terms with lambda_1 b_ij below this are left out of the T-step (their effect on
  /// T_i is below 1e-3 of one keypoint of the neighbour): saves Ceres work on separated pairs.
  double min_coupling = 1e-3;
  /// Solve the planes of a T-step (and the bodies' RANSAC) with cv::parallel_for_. Each solve
  /// is single-threaded and writes only its own slot: bit-identical results for any thread
  /// count. false for profiling the single-core cost.
  bool parallel = true;

  /// Throws core::ParameterError naming the first invalid field.
  void validate() const;
};

}  // namespace tessera::motion
