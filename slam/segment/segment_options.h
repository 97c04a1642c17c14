#pragma once
// Parameters of stage 1 (planes, super-pixels, region graphs): the one options struct of the
// stage. Plane defaults are PEAC's (Feng, Taguchi, Kamat, ICRA 2014) converted from millimetres
// to metres; sizes in pixels are given at VGA (640x480) and scaled with the image (see the
// *For(width, height) helpers), so a QVGA frame gets 5x5 blocks and 750 px minimum support.
#include <nlohmann/json.hpp>
#include <string>

namespace tessera::segment {

struct SegmentOptions {
  // ---- Planes: block initialisation -----------------------------------------------------------
  /// Block side in pixels at VGA. 10 px is PEAC's default: large enough for a stable plane fit
  /// (100 points), small enough that a block rarely straddles an edge. Scaled with image width.
  int block_size = 10;
  /// Largest share of invalid-depth pixels a block may contain and still be fitted. PEAC rejects
  /// any block with a missing pixel (0); Kinect holes sit mostly at edges, where rejection is what
  /// we want, and the pixel-level refinement later claims the valid pixels of rejected blocks.
  double block_max_invalid_fraction = 0.0;
  /// Depth discontinuity between 4-neighbours inside a block, T_dz(z) = alpha |z| + beta:
  /// relative part (dimensionless). 0.04 is PEAC's: about 10 quantisation steps of a Kinect at
  /// 2 m, far above the step between neighbours on any surface tilted less than ~75 deg.
  double discontinuity_alpha = 0.04;
  /// Absolute part of T_dz, metres. PEAC's 0.02 keeps the test meaningful close to the camera.
  double discontinuity_beta = 0.02;
  /// Depth-dependent MSE threshold T_mse(z) = (sigma z^2 + eps)^2 (m^2; z in m): sigma in 1/m.
  /// PEAC's 1.6e-6 /mm is 1.6e-3 /m (sigma z^2 in metres: 1.6e-6 * (1000 z)^2 mm = 1.6e-3 z^2 m),
  /// the quadratic growth of Kinect depth noise with range.
  double mse_sigma = 1.6e-3;
  /// eps of T_mse for a block to be accepted at initialisation, metres (PEAC: 5 mm).
  double mse_eps_init = 0.005;
  /// eps of T_mse for a merge to be accepted, metres (PEAC: 8 mm): looser than init because a
  /// large region averages over more depth, quantisation and calibration error.
  double mse_eps_merge = 0.008;
  /// Adjacent blocks are linked in the block graph only if their normals differ by less than an
  /// angle that grows linearly from `init_angle_near_deg` at `init_depth_near` to
  /// `init_angle_far_deg` at `init_depth_far` (clamped). PEAC: 15 deg at 0.5 m: near blocks have
  /// precise normals, so a larger difference means a real crease.
  double init_angle_near_deg = 15.0;
  /// PEAC: 90 deg at 4 m: far normals are dominated by noise, let the MSE test decide.
  double init_angle_far_deg = 90.0;
  /// Depth where the near angle applies, metres (PEAC: 500 mm).
  double init_depth_near = 0.5;
  /// Depth where the far angle applies, metres (PEAC: 4000 mm).
  double init_depth_far = 4.0;

  // ---- Planes: agglomerative merging ---------------------------------------------------------
  /// Two regions merge only if their normals differ by less than this, degrees (PEAC: cos > cos
  /// 60 deg). Loose on purpose: the merged-MSE test is the real criterion, this one only stops
  /// two parallel offset planes with a degenerate small region from merging.
  double merge_max_angle_deg = 60.0;
  /// The normal test applies only when both regions' normals are determined: the region's
  /// smaller in-plane variance is at least this many times its plane-fit MSE (ours, not PEAC's;
  /// 0 = always, PEAC). A 10x10 block at 4 m spans 8 cm while Kinect noise and disparity
  /// quantisation spread its depths by 2-3 cm: its normal is random (adjacent blocks on one box
  /// face measured 5-170 deg apart), so PEAC's 60 deg test refused most merges beyond ~3.5 m
  /// and whole box faces stayed unsegmented. 9 (in-plane spread 3x the residual spread) keeps
  /// the test for regions whose normal means something; the MSE test still decides the rest,
  /// as PEAC's 90 deg init angle at 4 m does for the block graph. (The same rule for the block
  /// graph's init angle, at a ratio of 2, was measured and lost: planes across creases on
  /// sitting/walking/toward-each-other, recall robot-turn 0.77 -> 0.72, stop-restart 0.53 ->
  /// 0.47; PEAC's init angle does useful work up to ~3.5 m.)
  double merge_angle_min_conditioning = 9.0;
  /// Excess-residual test of a merge (ours, not PEAC's). dSSE = n_u mse_u - n_a mse_a - n_b mse_b
  /// (>= 0) is what two regions lose by sharing one plane. Two pieces of one ideal plane lose only
  /// noise, about 3 sigma(z)^2 (3 plane parameters); pieces of a curved surface lose a geometric
  /// deviation on every pixel of the smaller part. The merge is refused when
  /// dSSE > n_eff tau^2 + 3 k^2 sigma(z)^2, n_eff = n_a n_b / (n_a + n_b) (about the smaller part),
  /// sigma(z) = mse_sigma z^2 + mse_eps_init, tau = merge_excess_rms + merge_max_curvature
  /// lambda_mid, lambda_mid the union's smaller in-plane variance (m^2). The residual of a
  /// surface of curvature kappa grows like kappa * extent^2, so tau allows a fixed curvature, not
  /// a fixed residual: real Kinect planes add 5-15 mm RMS when two large parts merge (depth
  /// distortion over metres), a torso at 2 m adds 3-6 mm over decimetres. This floor, metres:
  /// the residual any merge may add regardless of extent (quantisation bands of real depth).
  double merge_excess_rms = 0.002;
  /// See merge_excess_rms, 1/m (times z^2): the floor grows like Kinect v1's disparity
  /// quantisation, whose bands (step z^2 / (f b 8) = 2.9e-3 z^2 m) are structured, not white:
  /// one band's RMS is 0.84e-3 z^2, 16 mm at 4.4 m, where regions in different bands differ by
  /// far more than the white-noise term allows.
  double merge_excess_rms_rel = 1.0e-3;
  /// See merge_excess_rms: the largest curvature, 1/m, of a surface still taken for a plane. A
  /// person's torso has 1.4-3.3 /m (radii 0.3-0.7 m); real walls, desks and cabinets on Kinect
  /// v1 data measured 0.1-0.4 /m (docs/segment.md).
  double merge_max_curvature = 0.8;
  /// The excess test applies only when both regions have at least this many points at VGA
  /// (scaled with the block area): below, the excess is dominated by structured noise, and a
  /// refused candidate is never queued again, so refusing small merges fragments flat surfaces.
  int merge_excess_min_pixels = 1000;
  /// Chi-square margin k of the noise part of the excess test (k^2 3 sigma^2): 3 = a 3-sigma
  /// fluctuation of a 3-dof chi-square never refuses a merge. Negative disables the whole
  /// excess test (PEAC's behaviour), the default: with 3 it raised the precision on `sitting`
  /// and `stop-restart` by 0.12-0.13 but cost 2-5 planes on the real frames and 1.6 points of
  /// planar share on fr1-desk (docs/segment.md), which the brief forbids.
  double merge_excess_noise_k = -1.0;
  /// Minimum pixels of a plane at VGA (PEAC: 3000), scaled by (width*height)/(640*480): smaller
  /// regions are too small for ORB features and reliable per-plane motion later.
  int min_plane_pixels = 3000;
  /// Flatness check (plane_flatness.h, ours): a plane is dropped when the quadric fitted to its
  /// residuals has a principal curvature above this (1/m) AND explains more than
  /// `flat_min_bulge` RMS beyond the plane. 0 = off (PEAC).
  double flat_max_curvature = 2.0;
  /// RMS the quadric must explain beyond the plane, metres, for the plane to count as curved.
  double flat_min_bulge = 0.003;
  /// The quadric is fitted on every n-th row and column (VGA; scaled like block_size).
  int flat_sample_step = 2;
  /// Join occluded pieces of one plane (occluded_planes.h, ours): two refined regions that are
  /// not adjacent become one plane when their union passes the merge test (with the excess part
  /// at k = 3 even while merge_excess_noise_k is off) and the pixels on the line between their
  /// centroids are in front of the joint plane or on it. A box face behind a person, a wall on
  /// both sides of a box, a floor cut by an object: one surface, one plane, one motion.
  bool join_occluded_planes = true;
  /// ... refused when more than this share of the pixels between the pieces that have depth lie
  /// behind the joint plane (3 sigma(z) of T_mse beyond it): background seen through a gap, so
  /// two surfaces (two stacks with flush fronts), not one behind an occluder.
  double join_max_behind_share = 0.05;
  /// ... and not made when it is ambiguous: one piece could as well join a region that touches
  /// the other (two stacked boxes' faces on one side of a person, the stack's other side behind
  /// it, the boxes twisted by less than the merge test resolves). Which of the two surfaces
  /// the piece continues is then decided by noise and flips from frame to frame.
  bool join_refuse_ambiguous = true;

  // ---- Planes: pixel-level refinement ----------------------------------------------------------
  /// Pixels of boundary and rejected blocks join an adjacent plane if their point-to-plane
  /// distance |n.x + d| is below refine_sigma z^2 + refine_eps (metres). PEAC's merge tolerance
  /// (1.6e-3) bounds the RMS of a region; a single pixel needs about 2.5 standard deviations, and
  /// PEAC's sigma z^2 is one Kinect v1 standard deviation at range (2 cm at 3.5 m), hence twice
  /// PEAC's value.
  double refine_sigma = 3.2e-3;
  /// See refine_sigma; metres (PEAC's merge eps, 8 mm).
  double refine_eps = 0.008;
  /// ... and if the local pixel normal differs from the plane normal by less than this, degrees
  /// (PEAC's refinement threshold: cos > cos 30 deg). Keeps the foot of a box out of the floor.
  double refine_max_angle_deg = 30.0;
  /// Two candidate planes whose normals differ by more than this meet at a crease: a pixel
  /// within the distance test of both goes to the one its ray shows (visibleAtCrease), not to the
  /// nearer (within ~1 sigma of the edge, noise decides that). 20 deg: the evaluation's "faces
  /// that meet at an edge"; stacked faces twisted by a few degrees stay with the distance test.
  /// 0 = off (PEAC: the nearest).
  double refine_crease_min_angle_deg = 20.0;
  /// After growing, the borders of planes that meet at such a crease are walked, and a pixel
  /// moves to the other plane when that plane's distance test passes and the pixel's ray shows
  /// it (crease_borders.h; at a convex edge its tangents must agree too). It gives back the
  /// strip next to a room corner whose wall had no accepted block there, which the refinement
  /// gave to the other wall: `sitting`'s straddling planes 13 -> 0, stop-restart recall 0.552
  /// -> 0.567; the cost is the fit of grazing wall strips that lose those pixels (sitting's
  /// normal error 1.18 -> 1.32 deg; docs/segment.md "Session 28"). false = before session 28.
  bool refine_crease_sweep = true;
  /// Valid non-plane specks of at most this many pixels at VGA (scaled by image area) that are
  /// enclosed by a single plane join it. 64 px is a quarter of a 16x16 super-pixel cell: smaller
  /// pieces are noise spikes or rims of dropouts, not objects worth a segment of their own.
  int plane_fragment_max_pixels = 64;
  /// Half-width of the central-difference stencil of those tangents, in pixels at VGA per metre
  /// of depth (scaled with image width; at least 1 px, at most 16). Growing with depth keeps the
  /// tangent's length (~ r z / f, so ~ z^2) a fixed multiple of the depth noise (~ z^2). 2 px/m
  /// is the best of 1-4 on the synthetic tests: longer stencils reach across creases, shorter
  /// ones drown in noise.
  double refine_tangent_px_per_m = 2.0;

  // ---- Super-pixels (own SLIC restricted to the non-planar valid mask) -------------------------
  /// Super-pixel grid step in pixels at VGA. 16 px is Co-Fusion's cell size. Scaled with width.
  int superpixel_size = 16;
  /// SLIC runs on an image downsampled by this integer factor (2 = QVGA for VGA input) and its
  /// labels are copied back to full resolution: 4x less work, the budget of the stage is ~2 ms,
  /// and 16 px cells are 8 px at QVGA, still well resolved.
  int superpixel_downsample = 2;
  /// SLIC iterations (Co-Fusion: 5). Centres move little after 3-5 iterations.
  int superpixel_iterations = 5;
  /// Colour distance (ITU-R 601 Y'CbCr, 0..255 units) that costs as much as one grid step in
  /// the image. 10 is SLIC's usual compactness m (there in CIELAB units of similar range);
  /// larger values give rounder, colour-blind super-pixels.
  double superpixel_color_scale = 10.0;
  /// Relative depth difference |dz| / z that costs as much as one grid step. 0.05 (5 cm at 1 m)
  /// is ~10 noise standard deviations, so super-pixels follow depth edges but not noise.
  double superpixel_depth_scale = 0.05;
  /// Connected pieces smaller than this fraction of a cell's area (at the SLIC resolution) are
  /// merged into a neighbouring super-pixel (SLIC's connectivity step; 0.25 as in SLIC).
  double superpixel_min_fraction = 0.25;

  // ---- Region graphs -------------------------------------------------------------------------
  /// Two planes are adjacent in the image if their pixels are separated by at most this many
  /// non-plane pixels along a row or column, at VGA (scaled). The refinement leaves a 1-3 px seam
  /// of unassigned pixels at creases; 4 px bridges it.
  int plane_graph_max_pixel_gap = 4;
  /// ... and close in 3D if the median 3D distance of their border pixel pairs is below
  /// plane_graph_gap_abs + plane_graph_gap_rel * z (metres; z the pair's mean depth). 3 cm +
  /// 3 % of the depth covers the lateral extent of the seam (gap px * z / f) plus noise, and
  /// rejects an occluding plane in front of a wall (typically >= 10 cm apart).
  double plane_graph_gap_abs = 0.03;
  /// See plane_graph_gap_abs; dimensionless.
  double plane_graph_gap_rel = 0.03;
  /// Minimum number of border pixel pairs for a plane edge: a couple of pairs are noise.
  int plane_graph_min_border = 10;

  // ---- Execution -----------------------------------------------------------------------------
  /// Use cv::parallel_for_ over fixed row chunks. Results are bit-identical either way (fixed
  /// chunking, reductions in chunk order); false is for profiling single-core cost.
  bool parallel = true;

  /// Throws core::ParameterError naming the first invalid field (non-positive sizes, angles
  /// outside (0, 180), non-finite or negative thresholds).
  void validate() const;

  /// Reads overrides from a YAML file (a map of the field names above; unknown keys are an
  /// error so typos do not go unnoticed). Throws core::InputError naming the file and key.
  static SegmentOptions fromYaml(const std::string& path);
  /// Every field by its YAML name (the table fromYaml reads, so each field is in both);
  /// toJson().dump() reads back through fromYaml.
  nlohmann::ordered_json toJson() const;

  // Scaled pixel sizes for an image of width x height (reference VGA 640x480).
  int blockSizeFor(int width) const;
  int minPlanePixelsFor(int width, int height) const;
  int planeFragmentMaxPixelsFor(int width, int height) const;
  double refineTangentPxPerMetreFor(int width) const;
  int superpixelSizeFor(int width) const;
  int planeGraphGapFor(int width) const;
  int flatSampleStepFor(int width) const;
};

}  // namespace tessera::segment
