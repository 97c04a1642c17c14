#include "slam/map/model_alignment.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "slam/core/error.h"
#include "slam/track/dense_residuals.h"
#include "slam/track/prior_terms.h"

namespace tessera::map {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}  // namespace

RefinementResult refineAgainstModel(const RefinementInput& in, const MapOptions& mo,
                                    const track::TrackOptions& track_options) {
  track::TrackOptions o = track_options;
  o.photometric_weight *= mo.refine_photometric_scale;
  if (in.model == nullptr || in.cur == nullptr) {
    throw core::ParameterError("refineAgainstModel: model and current level are required");
  }
  const track::PyramidLevel& M = *in.model;
  const track::PyramidLevel& C = *in.cur;
  if (M.depth.size() != C.depth.size() || in.static_labels.size() != C.depth.size() ||
      in.static_labels.type() != CV_32SC1) {
    throw core::ParameterError(
        "refineAgainstModel: model, current level and static labels (CV_32SC1) must have one "
        "size");
  }
  RefinementResult res;
  res.T_prev_cur = in.initial;
  const track::LevelPixels px = track::collectPixels(M, C, in.static_labels, true, o);
  if (px.size() == 0) {
    res.message = "no static pixels";
    return res;
  }
  track::Residuals r;
  track::computeResiduals(px, M, in.initial, o, r);
  int landed = 0;
  for (size_t k = 0; k < r.geometric.size(); ++k) landed += std::isnan(r.geometric[k]) ? 0 : 1;
  res.coverage = static_cast<double>(landed) / px.size();
  if (res.coverage < mo.min_model_coverage) {
    res.message = "the map covers " + std::to_string(res.coverage) + " of the static pixels";
    return res;
  }
  // Exposure: the map's intensities average frames of other exposures (auto-exposure drifts by
  // a few per cent over seconds), which a frame-to-frame residual never sees but a model
  // residual would read as a motion. One gain g with I_cur ~ g I_model: the ratio of the sums
  // over the pixels that land on the model (unlike a least-squares fit through the origin, not
  // pulled toward 1 by the start's misalignment), applied to the model's intensity and gradients.
  const float alpha = static_cast<float>(o.photometric_weight);
  double sm = 0, sc = 0;
  for (size_t k = 0; alpha > 0.0f && k < r.photometric.size(); ++k) {
    if (std::isnan(r.photometric[k]) || std::isnan(r.geometric[k])) continue;
    const double ic = px.intensity[k];
    sm += ic + r.photometric[k] / (alpha * px.w_I[k]);
    sc += ic;
  }
  track::PyramidLevel Mg = M;
  res.gain = sm > 0 ? std::clamp(sc / sm, 0.5, 2.0) : 1.0;
  if (res.gain != 1.0) {
    const double g = res.gain;
    Mg.grey = M.grey * g;
    Mg.grey_dx = M.grey_dx * g;
    Mg.grey_dy = M.grey_dy * g;
    track::computeResiduals(px, Mg, in.initial, o, r);
  }
  // The frame-to-frame anchor: stage 5's residuals against the previous frame at its motion,
  // with its gamma, linearised once there (stage 5 converged, so its gradient is ~0 and its
  // Gauss-Newton information is what each direction of the motion is worth to it).
  core::Mat6 anchor = core::Mat6::Zero();
  // With a keyframe model the anchor lives in the previous frame's coordinates: a left step
  // delta of T_model_cur is the step Ad(chain^-1) delta of T_prev_cur.
  const core::SE3 frame_initial =
      in.frame_chain ? in.frame_chain->inverse() * in.initial : in.initial;
  const core::Mat6 Ad =
      in.frame_chain ? in.frame_chain->inverse().adjoint() : core::Mat6::Identity();
  if (mo.refine_frame_weight > 0.0 && in.frame_reference) {
    const track::LevelPixels pf =
        track::collectPixels(*in.frame_reference, C, in.frame_labels, true, o);
    track::Residuals rf;
    track::computeResiduals(pf, *in.frame_reference, frame_initial, o, rf);
    const double cf = track::cauchyScaleOf(rf, o);
    const track::NormalEquations nf =
        track::normalEquations(pf, *in.frame_reference, frame_initial, cf, in.frame_gamma, o);
    if (nf.residual_pixels >= 6) anchor = mo.refine_frame_weight * nf.H;
  }
  const std::vector<double> gamma = {1.0};
  core::SE3 T = in.initial;
  for (int it = 0; it < mo.refine_iterations; ++it) {
    // (The first step's residuals at `initial` exist already, from the coverage and gain.)
    if (it > 0) track::computeResiduals(px, Mg, T, o, r);
    // Cauchy scale and the robust mean F^ (H's unit) from the residuals at T, as stage 5.
    const double c = track::cauchyScaleOf(r, o);
    double F_sum = 0, F_n = 0;
    for (size_t k = 0; k < r.geometric.size(); ++k) {
      if (std::isnan(r.photometric[k]) && std::isnan(r.geometric[k])) continue;
      F_sum += track::cauchyPair(r.photometric[k], r.geometric[k], c);
      F_n += 1;
    }
    const double Fhat = std::max(F_n > 0 ? F_sum / F_n : 0.0,
                                 track::cauchy(track::kMinCauchyScale, track::kMinCauchyScale));
    const track::NormalEquations ne = track::normalEquations(px, Mg, T, c, gamma, o);
    if (ne.residual_pixels < 6) break;
    core::Mat6 H = ne.H;
    core::Vec6 g = ne.g;
    if (in.odometry && in.prior_weight > 0) {
      track::addScaledHuber(T, *in.odometry, o.prior_translation_scale,
                            o.prior_rotation_scale_deg * kDegToRad, o.prior_huber,
                            in.prior_weight * Fhat, H, g);
    }
    if (mo.refine_frame_weight > 0.0) {
      const core::SE3 Tf = in.frame_chain ? in.frame_chain->inverse() * T : T;
      H += Ad.transpose() * anchor * Ad;
      g += Ad.transpose() * anchor * track::twistDifference(Tf, frame_initial);
    }
    for (int i = 0; i < 6; ++i) H(i, i) += 1e-9 * H.trace() / 6.0 + 1e-15;
    const core::Vec6 delta = -Eigen::LDLT<core::Mat6>(H).solve(g);
    if (!delta.allFinite()) {
      res.message = "the Gauss-Newton system became singular or non-finite";
      return res;
    }
    T = core::SE3::exp(delta) * T;
    ++res.iterations;
    if (delta.head<3>().norm() < o.convergence_translation &&
        delta.tail<3>().norm() < o.convergence_rotation) {
      break;
    }
  }
  const core::Vec6 e = track::twistDifference(T, in.initial);
  if (e.head<3>().norm() > mo.max_correction_translation ||
      e.tail<3>().norm() > mo.max_correction_rotation_deg * kDegToRad) {
    res.message = "the correction exceeds the gate";
    return res;
  }
  res.T_prev_cur = T;
  res.applied = true;
  return res;
}

}  // namespace tessera::map
