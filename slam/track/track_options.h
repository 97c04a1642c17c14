#pragma once
// Parameters of stage 5 (METHOD.md eq. 4-8), the joint camera tracking and static/dynamic
// segmentation: the one options struct of the stage. Starting values are StaticFusion's QVGA
// settings (Scona et al., ICRA 2018) where it has an equivalent; docs/track.md lists how every
// term is normalised so that the defaults carry across image sizes and sequences.
#include <nlohmann/json.hpp>
#include <string>

#include "slam/core/depth_noise.h"

namespace tessera::track {

/// grey_blur_sigma's automatic value for a solve without gamma (px at the finest level).
constexpr double kAutoGreyBlurSigma = 1.2;

struct TrackOptions {
  // --- pyramid -------------------------------------------------------------------------------
  /// Pyramid levels (StaticFusion: 5 at QVGA, 320x240 -> 20x15). The coarsest level must keep
  /// at least 8x6 pixels.
  int pyramid_levels = 5;
  /// Width of the finest level, px: the input is reduced by the largest k x k block that keeps
  /// it at least this wide (finestReduction: VGA -> QVGA, 960x720 -> 320x240, 848x480 ->
  /// 424x240), as the paper runs the dense solver at 320x240.
  int finest_width = 320;
  /// Gaussian blur of the finest level's grey image, sigma in finest-level px; 0 = none, < 0 =
  /// automatic: kAutoGreyBlurSigma when gamma is not estimated (dense-static), else none.
  /// Why: the photometric residual compares the current image at pixel centres with the previous
  /// one interpolated bilinearly, which low-passes it; on sharp or aliased texture the cost is
  /// then lowest where the warp lands on pixel centres, which pulls sub-pixel flow toward zero
  /// ("pixel locking"). On the rendered `static` preset without sensor noise, dense-static found
  /// ~50 % of a forward motion (ATE 6.1 cm over 4 s); with 0.5 / 0.8 / 1.2 / 2.0 px 3.6 / 1.7 /
  /// 1.0 / 0.8 cm, and with the exposure walk removed 4.7 -> 0.84 / 0.38 / 0.41 cm for 0.8 / 1.2
  /// / 2.0 (docs/track.md, "Session 15"): 1.2 is the smallest blur at which the bias is gone.
  /// But the gamma step judges the same residuals, and blurred they hide slow movers: ours-prior
  /// long-loop pooled IoU 0.52 -> 0.22 (0.8 px: 0.26), robot-turn seed 2 0.92 -> 0.77, while its
  /// camera does not gain (G_p's keypoint priors set it); hence no blur where gamma is estimated.
  /// Not applied to a rendered model (buildLevel): the map fuses the (blurred) frames, and
  /// blurring its view again made the refinement worse (`static` with the map 0.30 -> 1.85 cm).
  double grey_blur_sigma = -1.0;
  /// Estimate the exposure gain of every frame against the previous one and apply it to the
  /// photometric residuals (exposure_gain.h). The synthetic sensor's exposure walk (0.4 % per
  /// frame) alone made dense-static drift 4.7 cm on the rendered `static` preset (0.29 cm with
  /// dense-static's automatic blur above); Kinect-class cameras auto-expose the same way. It
  /// leaves the labels as they were (ours-prior IoU within 0.01 on the presets).
  bool estimate_exposure_gain = true;
  /// Level of the estimate (2 = 80x60 at QVGA: thousands of samples, and a warm start a few
  /// millimetres off is a fraction of a pixel there) and the largest intensity gradient (per
  /// level pixel, [0, 1] grey) of the pixels used: in flat intensity a misalignment barely
  /// changes the ratio.
  int exposure_gain_level = 2;
  double exposure_gain_max_gradient = 0.02;
  /// 2x2 depth reduction: samples farther than this (m, plus depth_merge_rel x depth) from the
  /// nearest valid sample of the block are dropped, so that levels never average across an
  /// occlusion edge (a foreground/background mean is a surface that does not exist).
  double depth_merge_abs = 0.02;
  double depth_merge_rel = 0.03;
  /// Radius (finest-level pixels) of the symmetric pair mean that denoises the depth the xi
  /// step aligns (FramePyramid::alignmentLevel; depth_smoothing.h says why; pairs whose second
  /// difference exceeds the merge tolerance above are left out). 0 = off. 3 (a 7x7 window, 14x14
  /// VGA pixels) spans several quantisation steps on slanted surfaces: dense-static on 7-Scenes
  /// kitchen 0-299 3.71 -> 1.88 cm, ours-prior on the renders 3-4 % (r 2 about the same, r 6 / 8
  /// lose on the render and the kitchen; docs/track.md "Session 21").
  int depth_smooth_radius = 3;
  /// Depth range used by the solver, m (Kinect-class sensors: nothing valid below ~0.4 m; beyond
  /// ~6 m the axial noise exceeds 7 cm and the samples only add noise).
  double min_depth = 0.3;
  double max_depth = 6.0;

  // --- solver schedule -----------------------------------------------------------------------
  /// Alternations (gamma step, then IRLS Gauss-Newton on xi_c) per level (StaticFusion: 3).
  int iterations_per_level = 3;
  /// Gauss-Newton iterations per xi step, each re-warping and re-weighting (StaticFusion: up to 6
  /// IRLS iterations).
  int max_irls_iterations = 6;
  /// The same budget at the finest level, which costs 4x the next one and starts from its
  /// converged estimate (measured with 6 instead of 3: the same motion within 0.15 mm on the
  /// rendered and real pairs of bench_track, 10-40 % more time).
  int finest_max_irls_iterations = 3;
  /// An xi step stops when the update is below both, m and rad (0.05 mm / 0.003 deg: a
  /// twentieth of the accuracy wanted from a frame pair, and Gauss-Newton's next step would be
  /// smaller still).
  double convergence_translation = 5e-5;
  double convergence_rotation = 5e-5;
  /// A level stops alternating early when the gamma step changed no gamma by more than this and
  /// the previous xi step converged in one iteration (the next alternation would repeat it).
  double gamma_settle = 0.01;
  /// The solve is not trusted (valid = false) when fewer valid residual pixels than this share
  /// of the finest level remain (or fewer than 200 pixels): a 6-DoF dense fit on a few hundred
  /// pixels of one surface is degenerate.
  double min_valid_share = 0.02;

  // --- R: residuals (eq. 7) ------------------------------------------------------------------
  /// Cauchy scale c = cauchy_c_factor x mean |weighted residual| over both residual types,
  /// recomputed at every alternation (StaticFusion: 0.5).
  double cauchy_c_factor = 0.5;
  /// alpha_I: weight of the photometric residual against the geometric one (StaticFusion: 0.15).
  double photometric_weight = 0.15;
  /// Pre-weights w = 1 / sqrt(sigma^2 + k_grad |grad|^2 + k_temporal (cur - prev)^2) at each
  /// current pixel (StaticFusion style): noisy depth (core::DepthNoiseModel sigma_z), edges and
  /// strong temporal change count less. Intensity noise sigma_I on [0, 1] grey: 0.02 ~ 5 grey
  /// levels (sensor noise plus JPEG-free 8-bit quantisation and auto-exposure flicker).
  double intensity_sigma = 0.02;
  /// Gradient terms, unitless multipliers of |grad|^2 per level pixel (1: a residual at an edge
  /// of one pixel's worth of change counts as one sigma of noise, the warp's sub-pixel error).
  double intensity_grad_weight = 1.0;
  double depth_grad_weight = 1.0;
  /// Temporal terms, unitless multipliers of (cur - prev)^2 at the same pixel (1: a change as
  /// large as the residual itself halves the weight; it marks moving things and occlusions).
  /// They shape the xi step only: the gamma step's evidence divides them out again
  /// (LevelPixels::evidence_*). The intensity term is off: under the camera's own motion the
  /// intensity at a fixed pixel changes most where the texture is, so it down-weighted exactly
  /// the pixels that carry the motion. Measured in session 16 (docs/track.md): dense-static on
  /// 7-Scenes kitchen 0-299 / 300-599 / 600-899 3.87 / 7.57 / 5.87 -> 3.75 / 6.69 / 5.00 cm, on
  /// the rendered `static` preset 0.29 -> 0.19 cm; ours-prior / `ours` geometric mean of the ATE
  /// ratios 0.993 over 17 synthetic and 0.917 over 7 real-based sequences, pooled IoU unchanged
  /// (within 0.01; the augmented kitchen +0.01). Without the depth term as well: 0.992 / 0.929.
  double intensity_temporal_weight = 0.0;
  double depth_temporal_weight = 1.0;
  /// Axial depth noise sigma_z = a + b (z - z0)^2, m (core::DepthNoiseModel defaults, Nguyen et
  /// al. 2012 for the Kinect v1).
  double depth_noise_a = 0.0012;
  double depth_noise_b = 0.0019;
  double depth_noise_z0 = 0.4;
  /// The block size of the input reduction (finestReduction) at which intensity_sigma and the
  /// depth law above describe the finest level's pixels: 2, the VGA -> QVGA reduction at which
  /// every default of this struct was measured. A finest pixel that averages k x k input
  /// samples (k > 2) has its sigmas scaled by (noise_reference_block / k)^noise_scale_exponent
  /// (PyramidLevel::noise_scale); never scaled up (k = 1, a QVGA input: doubling the model lost
  /// the movers, overtake / pass-behind / stop-restart pooled IoU 0.62 / 0.83 / 0.72 -> 0.44 /
  /// 0.30 / 0.46). Why: without it the residuals of a 960x720 input (3 x 3 blocks) sit below
  /// the noise floor (noise_floor_sigmas) everywhere and nothing is labelled dynamic (ours-prior
  /// on pass-behind rendered at 960x720: pooled IoU 0.00, VGA 0.97).
  int noise_reference_block = 2;
  /// 1 is what independent per-pixel noise predicts (the mean of k^2 samples: sigma / k). 2
  /// because it was measured better on every preset rendered at 960x720 and 1280x720, with the
  /// renderer's width-scaled textures and with the VGA texture density alike (ours-prior ATE cm
  /// / pooled IoU, exponent 1 -> 2 at 1280x720: overtake 4.05 / 0.57 -> 2.68 / 0.67,
  /// stop-restart 3.11 / 0.72 -> 1.24 / 0.91; docs/track.md, "Session 16"): the residuals of a
  /// finer-sampled frame fall faster than its sensor noise, since aliasing and the sub-pixel
  /// interpolation error of the warp average away as well.
  double noise_scale_exponent = 2.0;
  /// The law above as core::DepthNoiseModel (its axialSigma).
  core::DepthNoiseModel depthNoise() const {
    core::DepthNoiseModel m;
    m.axial_a = depth_noise_a;
    m.axial_b = depth_noise_b;
    m.axial_z0 = depth_noise_z0;
    return m;
  }

  // --- gamma step (G_np, G_r and the well-posedness term) -------------------------------------
  /// false: every gamma = 1, no G term (the `dense-static` variant: StaticFusion-free dense
  /// odometry with the H prior only).
  bool estimate_gamma = true;
  /// A segment is static when gamma >= this (alpha_s, labels, map fusion).
  double static_threshold = 0.5;
  /// kb: a segment whose mean robust residual exceeds kb x the frame's mean robust residual is
  /// pushed to dynamic (StaticFusion: 1.05 while the map is young, 1.5 afterwards; this solver
  /// is frame to frame, so the young-map value).
  double kb = 1.05;
  /// kb's reference: false = the mean robust residual per pixel (StaticFusion), true = the
  /// pixel-weighted median of the segments' mean residuals.
  bool reference_median = false;
  /// Floor of kb's reference, in sigmas of the pre-weight noise model: a segment is judged
  /// against the frame's mean residual only when that mean exceeds the cost of residuals of
  /// this many sigmas. Without a floor a static, well-tracked frame puts every segment at the
  /// threshold (a coin toss). 0.3 because the noise model (axial sigma plus gradient terms) is
  /// pessimistic: on the synthetic push-clear preset at QVGA the mean residual is ~0.5 sigma, a
  /// floor of 1 sigma hid every moving box (static share 1.0, ATE 5.9 cm), 0.5 gave 3.7 cm,
  /// 0.3 and 0 gave 1.7 / 1.6 cm (the prior alone: 1.4 cm).
  double noise_floor_sigmas = 0.3;
  /// lambda_np: weight of the "static reward" F(c^) (1 - gamma_i) N_i. Applied to every segment
  /// (not only super-pixels, see docs/track.md): without it gamma = 0 minimises R + G_p.
  double lambda_np = 1.0;
  /// lambda_r: smoothness over E_p (times b_ij) and E_np (StaticFusion's lambda_reg 0.35).
  double lambda_reg = 0.35;
  /// Plane edges of G_r are weighted by b_ij times the test's power to see a translation of
  /// this size between the two planes (ours): min(1, d^2 power / lambda_2), power from
  /// motion::translationDetectionPower, lambda_2 the multimotion's. b_ij = 1 means "the keypoints
  /// show no different motion", which for planes with few or noisy keypoints (a box face at
  /// 4 m: 10-20 matches, 3-6 cm noise) is no evidence of a shared motion; the smoothness then
  /// pulled a moving far stack to the floor's static label (robot-turn pooled IoU 0.64; without
  /// any E_p smoothness 0.94). 0.005 m: a box moving 0.15 m/s, the slow end of what the method
  /// must see, moves 5 mm per 30 Hz frame; an edge gets full weight only when the keypoints
  /// would have told such a motion apart (robot-turn IoU 0.94; 0.02 m: 0.68, docs/track.md).
  /// 0 = the paper's b_ij alone.
  double smoothness_reference_translation = 0.005;
  /// mu: the quadratic mu N_i (gamma_i - 1/2)^2 that makes the gamma step strictly convex
  /// (unique, soft gamma; 1: gamma = 1/2 exactly at the kb threshold, 0 at twice the excess).
  double gamma_softness = 1.0;
  /// Projected Gauss-Seidel sweeps of the gamma step (fixed order) and its stopping change.
  int gamma_max_sweeps = 200;
  double gamma_tolerance = 1e-7;

  // --- G_p (eq. 8): plane body priors ----------------------------------------------------------
  /// lambda_p: weight of gamma_i rho(d_i^2) per plane with a body prior, in units of the frame's
  /// mean robust residual per pixel times the plane's pixel share.
  double lambda_p = 1.0;
  /// rho(d^2) = log(1 + d^2 / chi2) on the Mahalanobis distance d of xi_c to the body prior
  /// (4 = 2 sigma: rho = 0.69 at 2 sigma, 1.6 at 4 sigma, so a body 3-4 sigma off the camera
  /// outweighs a segment's residual being merely average; 0.2 at 1 sigma).
  double prior_chi2 = 4.0;
  /// Subtracted from rho in the gamma step (in lambda_p units): rho - reward < 0 for a body
  /// closer than sqrt(chi2 (e^reward - 1)) sigma, so agreeing with the camera counts for static.
  /// Equivalent to a larger static reward for planes with a body prior; 0 = the paper's
  /// gamma rho only (default). Tried log 2 (sign change at 2 sigma): TUM fr1/desk-9 static share
  /// 0.59 -> 0.91 and ATE 2.7 -> 2.1 mm, but push-clear-120 box IoU 0.82 -> 0.06 (stage 4's
  /// unreliable box bodies get the wide "unknown" sigmas and then agree with the camera).
  double prior_agreement_reward = 0.0;
  /// The same reward, but only for planes whose body is `reliable` with a covariance (stage 4
  /// measured its motion): such a body agreeing with xi_c within its covariance is evidence FOR
  /// static. Unreliable bodies (which get the wide "unknown" sigmas and so always "agree") get
  /// none. Shaped as reward x exp(-d^2 / chi2): full at d = 0, 37 % at 2 sigma. Off: 1.0 lifted
  /// the 7-Scenes kitchen static share 0.49 -> 0.73 but dropped push-clear IoU 0.84 -> 0.06
  /// (docs/track.md, "Static share on real data").
  double reliable_agreement_reward = 0.0;
  /// Weight of the residual evidence (a_i / E^ - lambda_np kb) of planes in a reliable body:
  /// below 1, G_p dominates and the residual only breaks ties (1 = the residual counts fully).
  double reliable_plane_residual_weight = 1.0;
  // --- G_p checked against the plane's own pixels ---------------------------------------------
  /// G_p's disagreement log(1 + d^2 / chi2) acts on a plane of a measured body (reliable, with a
  /// covariance) only when the body's motion prior T_b explains the plane's own pixels better
  /// than xi_c does: the plane's mean robust residual under xi_c minus under T_b (a per-plane
  /// log-likelihood ratio) must be positive. On 7-Scenes kitchen the background's bodies are
  /// 4.6 mm / 0.18 deg (median), 25 mm / 0.57 deg (90 %) from the true motion (keypoints at
  /// corners, unregistered depth) while xi_c is 2-3 mm off, so G_p called a quarter of the
  /// background dynamic; the check removes that without touching a box whose body prior does
  /// explain it. Agreement rewards and the plane history are not gated. Measured with
  /// temporal_decay in docs/track.md ("Defaults since session 4"); using the ratio as the gamma
  /// step's data term instead of the kb test was measured there too and lost the boxes.
  bool ratio_gates_rho = true;
  /// At the finest level, the check above only where the plane's pixels can tell the two
  /// motions apart: the mean robust cost of the per-pixel difference of the residuals under
  /// xi_c and under T_b, in E^ units, must reach this; a plane below it is judged by its body's
  /// ratio pooled over all of the body's planes, which must exceed this (track/ratio_gate.h).
  /// A box side sliding along itself (overtake: 0.26) then keeps the verdict its back faces
  /// confirm (1.1-1.2), and a real static plane whose ratio sits just above 0 by chance no
  /// longer keeps its biased keypoint body's claim. 0 = the plane's own ratio alone (before
  /// session 22). 0.3 against 0 (docs/track.md "Session 22"): `ours` on the 7-Scenes kitchen
  /// better on 5 of 7 windows (300-599 5.11 -> 3.72 cm; 700-999 4.91 -> 5.16), static share
  /// +0.03-0.07, augmented gm 0.97, renders gm 1.02 (overtake seed 2 5.38 -> 4.44, long-loop
  /// 0.75 -> 1.41); 0.2 / 0.4 measured.
  double ratio_min_discrimination = 0.3;
  /// The margin of that check: a plane that can judge keeps G_p's claim only when its ratio
  /// exceeds this pixel-weighted quantile of the own-motion ratios of the planes labelled static
  /// (each plane's own dense motion from stage 3, SegmentPriors::plane_motions, against xi_c on
  /// its pixels, E^ units; floored at 0; track/ratio_gate.h). On real data no single motion fits
  /// every static surface (7-Scenes kitchen: own-motion ratio 0.06 median, 0.26 at 90 %), and a
  /// biased keypoint body explains a static plane better than xi_c by as much by chance; on the
  /// renders the margin is ~0 (static planes <= 0.01 at the median). 0.75 against off (docs/
  /// track.md "Session 23"): augmented kitchen gm 0.872 (seed 1 4.88 -> 4.00, seed 2 7.67 ->
  /// 7.07, control 6.51 -> 5.71 cm), real static share +0.01-0.07, `ours` on the kitchen windows
  /// gm 0.98 (300-599 3.72 -> 5.03, 600-899 4.22 -> 3.62), renders unchanged but overtake seed
  /// 2 4.44 -> 4.57. A fixed margin of 0.1 helped the real windows more (gm 0.93) but lost
  /// long-loop's slow stacks on three seeds (1.41 -> 1.87, 2.49 -> 3.56, 1.68 -> 3.31). 0 = off.
  double ratio_margin_quantile = 0.75;
  // --- start of the solve ---------------------------------------------------------------------
  /// Start the coarse-to-fine solve at the candidate with the lowest robust cost on level
  /// `initial_select_level`, among TrackInput::initial and the measured body priors (with an
  /// odometry prior: only bodies within `initial_prior_gate` scaled units of it, so a box moving
  /// differently from the prior is never a candidate; a motion model standing in for odometry,
  /// TrackInput::odometry_measured = false, gates nothing). false = always TrackInput::initial.
  /// Measured (docs/track.md, "Start of the solve"): TUM fr1/desk-9 `ours` ATE 1.56 -> 0.30 cm
  /// (the constant-velocity start was centimetres off in this fast sequence, the first levels
  /// then judged the static planes dynamic and G_p pushed the rest away), 7-Scenes kitchen
  /// 0-299 5.29 -> 5.23 cm; the presets (ours-prior and ours) and the augmented no-object
  /// control are unchanged to the printed digits.
  bool initial_from_bodies = true;
  /// The bodies' dense-refined motions (motion::RigidBodyPrior::dense_T) as further start
  /// candidates, never as cost terms (the tracker fed with them as priors lost: docs/motion.md
  /// "Session 10"). Measured (session 10): ours-prior on the presets and the augmented kitchen
  /// within 0.02 cm (the odometry gate above admits the same starts), `ours` on 7-Scenes kitchen
  /// 3.46 / 5.51 / 5.22 -> 3.75 / 4.18 / 5.47 cm on frames 0-299 / 300-599 / 600-899; geometric
  /// mean of the real-based ATE ratios 0.978, synthetic 1.000.
  bool initial_from_dense_bodies = true;
  /// Level of that comparison (0 = finest; clamped to the coarsest): 2 is 80x60 at QVGA, where
  /// the comparison costs a fraction of a millisecond and still resolves millimetres.
  int initial_select_level = 2;
  /// |S (T_b - prior)| gate, in the H term's scales (prior_translation_scale and
  /// prior_rotation_scale_deg): 0.6 = 6 mm / 0.9 deg per frame, below a box moving 8-10 mm per
  /// frame relative to the camera. It is NOT a multiple of the prior's error: the presets' 7 cm/s
  /// priors are 3.7-8.5 mm off per frame (median; 90th percentile 5.5-13.6 mm, most of it the
  /// white share of datasets/drifting_prior), so in about half the frames the background's body
  /// is refused too, and restart_static_share below catches the frames that then collapse.
  /// Wider gates let the stacks start the solve (session 17, ours-prior: 1.0 / 1.5 / 2.0 ->
  /// augmented kitchen seed 1 5.95 -> 6.72 / 9.51 / 11.29 cm, pass-behind 2.21 -> 2.50 / 2.58 /
  /// 2.90); with 3 (session 4), overtake 5.6 -> 11.8 cm.
  double initial_prior_gate = 0.6;
  /// Restart on collapse (docs/track.md "Session 17"): a solve that ends with a static share
  /// below this, or without enough static residual pixels to be valid, found no rigid
  /// background. Mostly the collapse is carried over: a collapsed frame returns evidence
  /// clamped at +temporal_clamp on every plane track, and temporal_decay times that makes the
  /// next frame collapse too (robot-turn frames 43-47, 7-Scenes kitchen 333-335). So the frame is
  /// solved again without the carried evidence, first from the same start, then from the
  /// measured bodies' motions nearest to the odometry (else to the warm start); the first
  /// restart that keeps at least restart_min_static_share is taken. 0.05: no frame of the
  /// presets has a true static share that low (pass-behind's lowest is 0.26), and every frame
  /// that ended below it in the session-16 sweep had collapsed. 0 = off.
  double restart_static_share = 0.05;
  /// 0.2: a restart has to find a background well above the collapse, not just above 0.05.
  double restart_min_static_share = 0.2;
  /// Gate of the restarts' body starts around the odometry (with a measured odometry prior
  /// only), in the H term's scales like initial_prior_gate: 2 = 2 cm / 3 deg, above the 90th
  /// percentile of the presets' prior error per frame (13.6 mm), since only collapsed frames use
  /// it.
  double restart_gate = 2.0;
  /// At most this many restarts per frame (each costs one solve, ~15 ms at QVGA).
  int restart_max_solves = 2;
  // --- temporal evidence -----------------------------------------------------------------------
  /// Decay of the evidence carried from the previous frame (SegmentPriors::carried_evidence):
  /// e_t = e_t(frame) + decay x e_{t-1}, a decaying sum of per-frame log-odds per surface (plane
  /// track id; slam/system). One frame pair rarely separates a box moving 3-10 mm per frame from
  /// a static surface with biased residuals; a consistent signal accumulates to 1/(1 - decay)
  /// times its per-frame size while the per-frame noise grows only by 1/sqrt(1 - decay^2).
  /// 0.8 (since session 17; a window of ~5 frames). Session 4 chose 0.65 because 0.8 lost the
  /// real static control (4.20 against 3.54 cm) and, without the ratio gate, had accumulated the
  /// kitchen's false dynamic planes (11.6 cm): collapses that carried over from frame to frame.
  /// With restart_static_share they are caught, and 0.8 wins against 0.65 (docs/track.md
  /// "Session 17"): geometric-mean ATE ratio 0.965 over 17 synthetic sequences, 0.905 over 7
  /// fresh seed-3 renders, 0.966 over 7 real-based ones; augmented kitchen IoU 0.777 / 0.548 ->
  /// 0.849 / 0.677; but `ours` on six static 7-Scenes kitchen windows is ~8 % worse (3.17 ->
  /// 3.52 cm on frames 0-299) and their static share 0.01-0.05 lower. 0.9: walking and the
  /// kitchen lose more. 0 = off.
  double temporal_decay = 0.8;
  /// |carried evidence| is clamped to this (E^ units): a surface that starts or stops moving
  /// flips within a frame or two instead of being held by a long history.
  double temporal_clamp = 2.0;
  /// Carry only evidence for static (clamp the carried value at 0 from above): a surface that was
  /// static keeps a memory of it, while dynamic decisions are made afresh every frame.
  bool temporal_static_only = false;
  /// kb for super-pixels (0: kb).
  double superpixel_kb = 0.0;
  // --- multi-frame motion evidence per plane track (slam/system/plane_motion_history.h) ------
  /// Weight of the history term in the gamma step, in lambda_p units (0: off). Per plane with
  /// a track of f >= history_min_frames frames: (f / history_window) x
  /// [log(1 + d^2 / chi2) - history_reward exp(-d^2 / chi2)], d^2 the Mahalanobis norm of the
  /// plane's accumulated displacement in the world over the window (3 dof). Static planes of
  /// 7-Scenes kitchen: d^2 median 1.8, 90 % 6.1 (a calibrated chi-square with 3 dof has 2.4 /
  /// 6.3); moving stacks of overtake: median 20, 44 % above 50; resting stacks <= 0.2.
  double history_weight = 0.0;
  /// 9 = 3 sigma in 3 dof: the term changes sign at d^2 ~ 6.8 with the reward below (above the
  /// 90 % point of a static plane), and reaches +1 at d^2 = 16, +1.9 at 50.
  double history_chi2 = 9.0;
  /// Agreement reward of the history term: a plane that stayed put over the window is evidence
  /// for static (1.5: -1.05 at the static median d^2 1.8, enough to outweigh a plane residual
  /// merely above the frame's mean, whose term is -0.3..+0.3).
  double history_reward = 1.5;
  /// A track needs this many frames before its history counts (a few frames of noise are not
  /// evidence either way); the weight then ramps up to 1 at history_window frames.
  int history_min_frames = 5;
  /// Frames accumulated per plane track (15 = 0.5 s at 30 Hz: a box at 10 cm/s moves 5 cm,
  /// ~4 times the accumulated noise; longer windows mix a stop with the motion before it).
  int history_window = 15;
  /// Standard deviation floor of one frame's plane displacement, m (stage 4's per-frame
  /// accuracy, 1-4 mm on rendered and real pairs; docs/motion.md).
  double history_sigma_floor = 0.0025;
  /// Standard-deviation floors added to the body covariance, m and deg: RANSAC covariances of
  /// 100+ ORB points are often sub-millimetre, which would make a 1 mm disagreement "10 sigma".
  /// 3 mm / 0.2 deg is the measured per-frame accuracy of stage 4's body priors (static body
  /// 0.4-1.1 mm / <= 0.02 deg, boxes 0.7-5.9 mm / <= 0.15 deg on rendered scenes, docs/motion.md).
  /// A looser floor hides moving boxes: at 30 Hz a box at 0.3 m/s moves 1 cm per frame, which a
  /// 1 cm floor calls "1 sigma" (overtake: ATE 14.1 cm with 1 cm / 0.5 deg, 5.6 cm with this
  /// default; push-clear 1.19 -> 0.81 cm; 7-Scenes kitchen 0-299 `ours` 6.95 -> 5.29 cm;
  /// pass-behind 2.76 -> 3.55 cm is the one sequence that lost; docs/track.md).
  double body_sigma_floor_translation = 0.003;
  double body_sigma_floor_rotation_deg = 0.2;
  /// Multiply each body's covariance by stage 4's calibrated frame scale
  /// (motion::StatisticCalibration, docs/motion.md "Session 26"; applied by system::System,
  /// which owns the calibration) before the floors: the same over-confidence that splits a real
  /// static scene makes G_p call its bodies' planes dynamic. Off by default, measured in
  /// session 26 (docs/track.md): `ours` on the 7-Scenes kitchen windows gm 0.922 (300-599 5.37
  /// -> 3.85 cm, all 1000 frames 5.62 -> 5.04), augmented kitchen 0.996, but the renders 1.027,
  /// all of it the slowly starting stacks (long-loop 1.13 / 2.23 / 0.98 -> 1.40 / 2.38 / 1.23 on
  /// its three seeds): looser bodies let the starter pass for static longer.
  bool body_covariance_calibrated = false;
  /// Sigmas used instead when a body has no covariance (all zero) or is not `reliable`, m / deg.
  double body_sigma_unknown_translation = 0.03;
  double body_sigma_unknown_rotation_deg = 1.5;

  // --- H: odometry prior ----------------------------------------------------------------------
  /// lambda_c of H = lambda_c (1 - alpha_s) rho_Huber(|S (xi_c - xi~_c)|^2) (StaticFusion's
  /// lambda_prior 0.5), in units of the mean robust residual per pixel.
  double lambda_prior = 0.5;
  /// Scales S of the twist difference, m and deg. One frame of the paper's translational prior
  /// drift is 2.4 mm (7.3 cm/s at 30 Hz); the translation scale is ~4 times that, so the prior
  /// decides what the static pixels leave open but does not pull a well-observed motion by
  /// millimetres (with 5 mm, a 6 mm-off prior moved a correct solve by 4 mm on the rendered
  /// big-box pair). The rotation scale was set from the paper's printed "0.4 rad/s" (0.76 deg
  /// per frame); datasets/drifting_prior reads that as 0.4 deg/s (0.013 deg per frame), so for
  /// our priors 1.5 deg is ~100x looser than the prior's rotational accuracy. Measured on the
  /// augmented kitchen (docs/run.md): 0.1 deg brings ours-prior's rotational RPE down to the
  /// prior's (0.40-0.44 deg/s) but the ATE moves both ways (0.0878 -> 0.0852, 0.1421 -> 0.1272,
  /// no-object control 0.0420 -> 0.0513 m), so the default stays until a drift sweep decides.
  double prior_translation_scale = 0.01;
  double prior_rotation_scale_deg = 1.5;
  /// Huber threshold on |S e| (unitless): quadratic within one scale, linear beyond.
  double prior_huber = 1.0;

  /// Throws core::ParameterError naming the field.
  void validate() const;
  /// Reads a YAML map of the fields above (any subset; JSON is valid YAML, so toJson().dump()
  /// reads back). Throws core::InputError naming the file and the key on an unknown key or a bad
  /// value, or the file when it cannot be read; validates.
  static TrackOptions fromYaml(const std::string& path);
  /// Every field by name (for run.json).
  nlohmann::json toJson() const;
  /// From the toJson form (same key rules as fromYaml; `where` names the source in errors).
  static TrackOptions fromJson(const nlohmann::json& j, const std::string& where = "json");
};

bool operator==(const TrackOptions& a, const TrackOptions& b);

}  // namespace tessera::track
