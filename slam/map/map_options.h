#pragma once
// Every parameter of stage 6 (METHOD.md: background map and pose refinement, eq. 9), with the
// reason for its default. Lengths in metres, angles in degrees.
namespace tessera::map {

struct MapOptions {
  /// Stage 6 on: the solved motion of stage 5 is refined against the map's prediction, and the
  /// static pixels are fused into the map (variants with the dense solver).
  bool enabled = false;
  /// Pixels farther than this are not fused (StaticFusion's cut-off ~4.5 m: a structured-light
  /// sensor's axial noise there is ~2.6 cm, more than a surfel could average out).
  double max_depth = 4.5;
  /// Observation weight = gamma x exp(-r^2 / (2 s^2)), r the pixel's distance from the image
  /// centre over the half diagonal (ElasticFusion's radial confidence, s = 0.6): lens borders are
  /// the least calibrated part of the image.
  double radial_sigma = 0.6;
  /// A pixel's gamma below this is not fused at all (the labels' own static threshold).
  double min_static_weight = 0.5;
  /// Measurement switches (off = the method as METHOD.md has it): fuse every pixel with weight
  /// 1 whatever its gamma, and align every pixel instead of the static ones only. On a static
  /// real sequence, where stage 5 calls ~45 % of the pixels dynamic, both help (docs/map.md);
  /// on the dynamic presets they fuse the movers.
  bool fuse_all_pixels = false;
  bool align_all_pixels = false;
  /// A surfel is stable, i.e. rendered into predictions, once its summed weight reaches this:
  /// about 9 observations near the image centre. One frame's surfels are no better than the
  /// previous frame itself; averaged observations are what makes the prediction quieter. 3
  /// was measured too: a young map then pulls the pose (walking 2.47 against 0.77 cm ATE,
  /// geometric mean over the presets 0.927 against 0.867 of the map's absence; docs/map.md).
  double stable_confidence = 8.0;
  /// An unstable surfel not re-observed within this many frames of its creation is dropped
  /// (ElasticFusion's time window): a moving object's trail and sensor outliers do not stay.
  int unstable_frames = 20;
  /// A measurement is the same surface as a surfel projecting into its pixel when their depths
  /// differ by less than max(association_min, association_sigmas x sigma_z(z)) and their normals
  /// by less than association_angle_deg. 1 cm and 3 sigma: the noise plus the pose error of one
  /// frame; 45 deg: normals from depth differences are noisy at 2-3 m and at grazing views, and
  /// the surfel's averaged normal only settles over several observations.
  double association_min = 0.01;
  double association_sigmas = 3.0;
  double association_angle_deg = 45.0;
  /// Free space: a surfel that projects onto a static pixel more than
  /// max(free_space_min, free_space_sigmas x sigma_z) in front of what the pixel measures is
  /// no longer there (a box that moved away): its confidence drops by free_space_penalty x the
  /// pixel's weight and it goes at zero. 5 cm: well beyond the association gate, so
  /// misregistration does not erase the background; penalty 2: a surface fused from N frames is
  /// gone after N / 2 frames that see through it, before a slow mover's old place is re-used.
  double free_space_min = 0.05;
  double free_space_sigmas = 5.0;
  double free_space_penalty = 2.0;
  /// Gauss-Newton steps of the refinement at the finest level (eq. 9: finest level only).
  int refine_iterations = 6;
  /// The refinement's photometric weight as a multiple of stage 5's alpha_I (1 = the same).
  double refine_photometric_scale = 1.0;
  /// Weight of the frame-to-frame term in the refinement: stage 5's own residuals against the
  /// previous frame (its gamma weights, at its motion) as a quadratic anchor, their Gauss-Newton
  /// information times this. The refinement then solves frame-to-model and frame-to-frame
  /// jointly: each direction of the motion goes to whichever constrains it better, so a model
  /// that disagrees with the frame in a weakly observed direction (a table seen from above:
  /// x-translation against yaw; Kinect v1's depth distortion differs between the views a surfel
  /// was fused from) cannot slide the pose along it. 0 = frame-to-model alone.
  double refine_frame_weight = 0.0;
  /// Without the map (`enabled` false): the same refinement against a keyframe, the finest
  /// level of an earlier frame, kept for at most this many frames (KeyframeReference). 0 = off;
  /// -1 = the variant's choice (system::SystemOptions::variantAdjusted): 10 for `ours` and
  /// ours-prior, off for the peers (they stay frame to frame). A keyframe carries no fused
  /// distortion and no label history, only its own view. `ours` has no odometry, so nothing
  /// else bounds its drift: with 10, over the 1000 7-Scenes kitchen frames 8.84 -> 5.97 cm,
  /// geometric mean of the ATE ratios 0.53 over the renders (docs/map.md "Session 20").
  /// ours-prior: on the raw finest level it lost (gm 1.14 over the renders, session 20), on the
  /// denoised one (keyframe_denoised) it gains: gm 0.73 (docs/map.md "Session 21").
  int keyframe_max_frames = -1;
  /// Which finest level the keyframe refinement aligns: 1 = the denoised one the xi step aligns
  /// (track::FramePyramid::alignmentLevel, TrackOptions::depth_smooth_radius), 0 = the raw one,
  /// -1 = the variant's choice: 1 for ours-prior, 0 for the others. Measured, not understood:
  /// `ours` on the real kitchen loses with the denoised level (all 1000 frames 5.60 -> 7.13 cm,
  /// 600-899 4.52 -> 7.73) though the renders gain (gm 0.79), while ours-prior on the renders
  /// gains only with it (docs/map.md "Session 21").
  int keyframe_denoised = -1;
  /// The refinement runs only when the prediction covers at least this share of the frame's
  /// static pixels: a young or partial map would pull the pose toward its own few surfels.
  double min_model_coverage = 0.5;
  /// A refinement that moves the pose by more than this from stage 5's solution is rejected
  /// (the stage-5 motion is kept): a wrong association of map and frame, not a correction.
  double max_correction_translation = 0.05;
  double max_correction_rotation_deg = 3.0;
  /// Static veto (labels): a segment stage 5 calls dynamic is labelled static (gamma raised to
  /// the static threshold) when at least veto_min_coverage of its pixels land on the map's
  /// prediction and at least veto_min_inliers of those agree with it within veto_sigmas of the
  /// depth noise. Off by default: measured in docs/map.md.
  bool static_veto = false;
  double veto_min_coverage = 0.7;
  double veto_min_inliers = 0.8;
  double veto_sigmas = 2.5;
  /// The map the labels are judged against: surfels of at least this confidence (-1 = the
  /// stable ones the refinement uses). A forward-moving camera keeps seeing surfaces no surfel
  /// has yet observed ~9 times, so the stable map covers too little to judge most segments;
  /// for a label, 2-3 observations of the same surface are enough (a pose pulled by a young
  /// map is what stable_confidence protects against, docs/map.md).
  double veto_confidence = -1.0;
  /// Dynamic veto (labels): a segment stage 5 calls static is labelled dynamic (gamma 0) when
  /// at least veto_min_coverage of its pixels land on the prediction and their mean |depth
  /// residual| exceeds max(dynamic_kb x the frame's mean over the covered pixels,
  /// dynamic_min_sigmas) in units of the depth noise (StaticFusion's kb 1.5 against its model).
  /// 0 = off. Measured in docs/map.md.
  double dynamic_kb = 0.0;
  double dynamic_min_sigmas = 2.0;
  /// Keyframe veto (labels and the carried evidence; needs keyframe_max_frames > 0): after the
  /// keyframe refinement, a segment stage 5 calls dynamic is labelled static, and its carried
  /// evidence for dynamic is dropped, when at least veto_min_coverage of its pixels land on the
  /// keyframe and both its mean |depth| and mean |intensity| residual against it (in sigmas of
  /// the sensor noise) are below keyframe_veto_ratio x the pixel-weighted median of the
  /// segments labelled static (map::applyKeyframeVeto). It breaks the loop that holds real
  /// static planes dynamic (docs/track.md "Session 23"), but also clears stacks at rest and
  /// slow starters. 0 = off (default); 1.5 measured in docs/track.md "Session 24".
  double keyframe_veto_ratio = 0.0;
  /// Splats: a surfel covers its projected radius, clamped to this many pixels around its centre.
  int max_splat_pixels = 2;

  /// Throws core::ParameterError naming the first invalid field.
  void validate() const;
};

}  // namespace tessera::map
