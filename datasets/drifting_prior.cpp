#include "datasets/drifting_prior.h"

#include <cmath>
#include <random>
#include <vector>

#include "eval/rpe.h"
#include "slam/core/error.h"

namespace tessera::datasets {

namespace {

// Per-step unit error rates (per second): translational and rotational parts each normalised
// so that their integral over 1 s has an expected squared norm of about 1.
std::vector<core::Vec6> unitErrorRates(const core::Trajectory& gt, const DriftOptions& opt) {
  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double per_axis = 1.0 / std::sqrt(3.0);
  const double sigma_b = per_axis * std::sqrt(opt.bias_share);
  const double sigma_w = per_axis * std::sqrt(1.0 - opt.bias_share);
  std::vector<core::Vec6> rates(gt.size(), core::Vec6::Zero());
  core::Vec6 bias;
  for (int k = 0; k < 6; ++k) bias[k] = sigma_b * normal(rng);  // stationary start
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const double dt = gt[i].stamp - gt[i - 1].stamp;
    const double a = std::exp(-dt / opt.bias_time);
    const double drive = std::sqrt(std::max(0.0, 1.0 - a * a)) * sigma_b;
    for (int k = 0; k < 6; ++k) {
      bias[k] = a * bias[k] + drive * normal(rng);
      // White noise with rate density sigma_w: integrated over 1 s it has std sigma_w.
      const double white = sigma_w * normal(rng) / std::sqrt(std::max(dt, 1e-9));
      rates[i][k] = bias[k] + white;
    }
  }
  return rates;
}

core::Trajectory accumulate(const core::Trajectory& gt, const std::vector<core::Vec6>& rates,
                            double scale_trans, double scale_rot) {
  core::Trajectory out;
  if (gt.empty()) return out;
  core::SE3 pose = gt[0].pose;
  out.push_back(gt[0].stamp, pose);
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const double dt = gt[i].stamp - gt[i - 1].stamp;
    core::Vec6 e = rates[i] * dt;
    e.head<3>() *= scale_trans;
    e.tail<3>() *= scale_rot;
    const core::SE3 rel = gt[i - 1].pose.inverse() * gt[i].pose;
    pose = pose * rel * core::SE3::exp(e);
    out.push_back(gt[i].stamp, pose);
  }
  return out;
}

}  // namespace

DriftingPrior makeDriftingPrior(const core::Trajectory& gt, const DriftOptions& opt) {
  const double target_t = opt.drift_trans;
  const double target_r = opt.drift_rot < 0.0 ? kDefaultRotPerTrans * target_t : opt.drift_rot;
  if (!(target_t >= 0.0) || !(target_r >= 0.0) || !std::isfinite(target_t) ||
      !std::isfinite(target_r)) {
    throw core::ParameterError("drift magnitudes must be finite and >= 0");
  }
  if (!(opt.bias_share >= 0.0 && opt.bias_share <= 1.0) || !(opt.bias_time > 0.0)) {
    throw core::ParameterError("bias_share must be in [0, 1] and bias_time > 0");
  }
  DriftingPrior r;
  if (gt.empty()) return r;
  const std::vector<core::Vec6> rates = unitErrorRates(gt, opt);
  double st = target_t, sr = target_r;
  r.prior = accumulate(gt, rates, st, sr);
  if (target_t == 0.0 && target_r == 0.0) {
    r.calibrated = true;
    return r;
  }
  for (int it = 0; it <= opt.calibration_iterations; ++it) {
    eval::RpeResult m;
    try {
      m = eval::computeRpe(gt, r.prior);
    } catch (const core::ComputeError&) {
      return r;  // shorter than ~1 s: keep the nominal (uncalibrated) scale
    }
    r.rpe_trans = m.trans.rmse;
    r.rpe_rot = m.rot.rmse * M_PI / 180.0;
    r.calibrated = true;
    if (it == opt.calibration_iterations) break;
    // The RPE is nearly linear in the noise scale (errors are small), so a ratio update
    // converges in a few steps; rotation error leaks into translation through the lever arm,
    // hence the joint iteration.
    if (target_t > 0.0 && r.rpe_trans > 0.0) st *= target_t / r.rpe_trans;
    if (target_r > 0.0 && r.rpe_rot > 0.0) sr *= target_r / r.rpe_rot;
    r.prior = accumulate(gt, rates, st, sr);
  }
  return r;
}

}  // namespace tessera::datasets
