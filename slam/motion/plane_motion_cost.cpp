#include "slam/motion/plane_motion_cost.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace tessera::motion {

namespace {

using RowJac3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// Huber scale c(s) = sqrt(rho(s) / s) of a residual with squared norm s, and dc/ds.
void huberScale(double s, double delta, double& c, double& dc_ds) {
  const double d2 = delta * delta;
  if (s <= d2) {
    c = 1.0;
    dc_ds = 0.0;
    return;
  }
  const double sq = std::sqrt(s);
  const double c2 = 2.0 * delta / sq - d2 / s;
  c = std::sqrt(c2);
  dc_ds = (-delta / (s * sq) + d2 / (s * s)) / (2.0 * c);
}

// The plane residual and (optionally) its Jacobians with respect to the chart (w, t) at
// R = exp(w) R0 (Jl = leftJacobianSO3(w)). atan2 is defined everywhere; it is smooth within
// 90 deg of the chart's axis (-m_z > 0), which a plane's prediction never leaves.
core::Vec3 planeResidualChart(const PlaneTerm& p, const core::Mat3& R, const core::Vec3& t,
                              const core::Mat3* Jl, RowJac3* J_w, RowJac3* J_t) {
  const core::Vec3 n_pred = R.transpose() * p.prev_normal;  // T^-T Pi_i': current frame
  const double d_pred = p.prev_d + p.prev_normal.dot(t);
  const core::Vec3 m = p.chart.transpose() * n_pred;
  const double x = -m.z();
  // q(Pi_i) - q(prediction), q(Pi_i) = [0, 0, d_i] in the chart.
  const core::Vec3 r(-std::atan2(m.x(), x), -std::atan2(m.y(), x), p.cur_d - d_pred);
  if (J_w || J_t) {
    // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2), with dx = -dm_z.
    const double qx = std::max(x * x + m.x() * m.x(), 1e-300);
    const double qy = std::max(x * x + m.y() * m.y(), 1e-300);
    Eigen::Matrix<double, 2, 3> dr_dm;
    dr_dm << -x / qx, 0.0, -m.x() / qx, 0.0, -x / qy, -m.y() / qy;
    if (J_w) {
      // d(R^T n') / dw = R^T hat(n') Jl(w)  (from exp(w + dw) = exp(Jl dw) exp(w)).
      const core::Mat3 dn_dw = R.transpose() * core::hat(p.prev_normal) * (*Jl);
      J_w->topRows<2>() = dr_dm * p.chart.transpose() * dn_dw;
      J_w->row(2).setZero();
    }
    if (J_t) {
      J_t->topRows<2>().setZero();
      J_t->row(2) = -p.prev_normal.transpose();
    }
  }
  return r;
}

}  // namespace

double huber(double s, double delta) {
  return s <= delta * delta ? s : 2.0 * delta * std::sqrt(s) - delta * delta;
}

core::Vec3 planeResidual(const PlaneTerm& term, const core::SE3& T) {
  return planeResidualChart(term, T.rotation(), T.translation(), nullptr, nullptr, nullptr);
}

double planeCost(const PlaneObservation& o, const core::SE3& T, const PlaneMotionOptions& opt) {
  double e = 0.0;
  for (const KeypointPair& p : o.pairs) {
    const core::Vec3 r = p.whitening * (p.prev - T * p.cur);
    e += huber(r.squaredNorm(), opt.huber_delta);
  }
  if (o.plane_term) {
    e += planeTermLambda(*o.plane_term, opt) * planeResidual(*o.plane_term, T).squaredNorm();
  }
  if (o.dense) e += (o.dense->sqrt_information * denseResidual(*o.dense, T)).squaredNorm();
  return e;
}

double motionCost(const std::vector<WeightedObservation>& terms, const core::SE3& T,
                  const PlaneMotionOptions& opt) {
  double e = 0.0;
  for (const WeightedObservation& t : terms) e += t.weight * planeCost(*t.observation, T, opt);
  return e;
}

core::Mat6 motionHessian(const std::vector<WeightedObservation>& terms, const core::SE3& T,
                         const PlaneMotionOptions& opt) {
  // Evaluate the cost functions at w = 0 around R0 = R(T), then change coordinates from the chart
  // (w, t) to the left twist: w = omega, t = t0 + v - hat(t0) omega to first order.
  core::Mat6 H = core::Mat6::Zero();
  const double w0[3] = {0, 0, 0};
  const double* params[2] = {w0, T.translation().data()};
  const core::Mat3 hat_t = core::hat(T.translation());
  auto accumulate = [&](const ceres::CostFunction& f) {
    const int n = f.num_residuals();
    Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> Jw(n, 3), Jt(n, 3);
    Eigen::VectorXd r(n);
    double* jac[2] = {Jw.data(), Jt.data()};
    f.Evaluate(params, r.data(), jac);
    Eigen::Matrix<double, Eigen::Dynamic, 6> J(n, 6);
    J.leftCols<3>() = Jt;
    J.rightCols<3>() = Jw - Jt * hat_t;
    H.noalias() += J.transpose() * J;
  };
  for (const WeightedObservation& t : terms) {
    const PlaneObservation& o = *t.observation;
    if (!o.pairs.empty()) {
      accumulate(KeypointsCost(o.pairs.data(), static_cast<int>(o.pairs.size()), t.weight,
                               opt.huber_delta, T.rotation()));
    }
    if (o.plane_term) {
      accumulate(PlaneTermCost(*o.plane_term, t.weight * planeTermLambda(*o.plane_term, opt),
                               T.rotation()));
    }
    if (o.dense) accumulate(DenseMotionCost(*o.dense, t.weight, T.rotation()));
  }
  return H;
}

KeypointsCost::KeypointsCost(const KeypointPair* pairs, int count, double weight,
                             double huber_delta, const core::Mat3& R0)
    : pairs_(pairs), count_(count), sqrt_weight_(std::sqrt(weight)), delta_(huber_delta), R0_(R0) {
  set_num_residuals(3 * count);
  mutable_parameter_block_sizes()->push_back(3);
  mutable_parameter_block_sizes()->push_back(3);
}

bool KeypointsCost::Evaluate(double const* const* parameters, double* residuals,
                             double** jacobians) const {
  const Eigen::Map<const core::Vec3> w(parameters[0]);
  const Eigen::Map<const core::Vec3> t(parameters[1]);
  const core::Mat3 R = core::expSO3(w) * R0_;
  const bool want_w = jacobians && jacobians[0];
  const bool want_t = jacobians && jacobians[1];
  const core::Mat3 Jl = want_w ? core::leftJacobianSO3(w) : core::Mat3::Identity();
  for (int k = 0; k < count_; ++k) {
    const KeypointPair& p = pairs_[k];
    const core::Vec3 y = R * p.cur;
    const core::Vec3 r = p.whitening * (p.prev - y - t);
    double c, dc_ds;
    huberScale(r.squaredNorm(), delta_, c, dc_ds);
    Eigen::Map<core::Vec3> res(residuals + 3 * k);
    res = sqrt_weight_ * c * r;
    if (!want_w && !want_t) continue;
    // d(c r)/dr = c I + 2 dc/ds r r^T.
    const core::Mat3 S =
        sqrt_weight_ * (c * core::Mat3::Identity() + 2.0 * dc_ds * r * r.transpose());
    if (want_w) {
      // d(exp(w) R0 x)/dw = -hat(y) Jl(w)  =>  dr/dw = W hat(y) Jl.
      Eigen::Map<RowJac3> J(jacobians[0] + 9 * k);
      J = S * p.whitening * core::hat(y) * Jl;
    }
    if (want_t) {
      Eigen::Map<RowJac3> J(jacobians[1] + 9 * k);
      J = -S * p.whitening;
    }
  }
  return true;
}

PlaneTermCost::PlaneTermCost(const PlaneTerm& term, double weight, const core::Mat3& R0)
    : term_(term), sqrt_weight_(std::sqrt(weight)), R0_(R0) {}

bool PlaneTermCost::Evaluate(double const* const* parameters, double* residuals,
                             double** jacobians) const {
  const Eigen::Map<const core::Vec3> w(parameters[0]);
  const Eigen::Map<const core::Vec3> t(parameters[1]);
  const core::Mat3 R = core::expSO3(w) * R0_;
  const bool want_w = jacobians && jacobians[0];
  const bool want_t = jacobians && jacobians[1];
  const core::Mat3 Jl = want_w ? core::leftJacobianSO3(w) : core::Mat3::Identity();
  RowJac3 J_w, J_t;
  const core::Vec3 r = planeResidualChart(term_, R, t, want_w ? &Jl : nullptr,
                                          want_w ? &J_w : nullptr, want_t ? &J_t : nullptr);
  Eigen::Map<core::Vec3> res(residuals);
  res = sqrt_weight_ * r;
  if (want_w) {
    Eigen::Map<RowJac3> J(jacobians[0]);
    J = sqrt_weight_ * J_w;
  }
  if (want_t) {
    Eigen::Map<RowJac3> J(jacobians[1]);
    J = sqrt_weight_ * J_t;
  }
  return true;
}

MotionPriorCost::MotionPriorCost(const core::SE3& prior, double sigma_translation,
                                 double sigma_rotation, const core::Mat3& R0)
    : w_p_(core::logSO3(prior.rotation() * R0.transpose())),
      t_p_(prior.translation()),
      inv_sigma_t_(1.0 / sigma_translation),
      inv_sigma_r_(1.0 / sigma_rotation) {}

bool MotionPriorCost::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const Eigen::Map<const core::Vec3> w(parameters[0]);
  const Eigen::Map<const core::Vec3> t(parameters[1]);
  Eigen::Map<Eigen::Matrix<double, 6, 1>> res(residuals);
  res.head<3>() = inv_sigma_r_ * (w - w_p_);
  res.tail<3>() = inv_sigma_t_ * (t - t_p_);
  using RowJac63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;
  if (jacobians && jacobians[0]) {
    Eigen::Map<RowJac63> J(jacobians[0]);
    J.setZero();
    J.topRows<3>() = inv_sigma_r_ * core::Mat3::Identity();
  }
  if (jacobians && jacobians[1]) {
    Eigen::Map<RowJac63> J(jacobians[1]);
    J.setZero();
    J.bottomRows<3>() = inv_sigma_t_ * core::Mat3::Identity();
  }
  return true;
}

DenseMotionCost::DenseMotionCost(const DenseMotionTerm& term, double weight, const core::Mat3& R0)
    : L_(std::sqrt(weight) * term.sqrt_information),
      RdT_(term.T.rotation().transpose()),
      td_(term.T.translation()),
      R0_(R0) {}

bool DenseMotionCost::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const Eigen::Map<const core::Vec3> w(parameters[0]);
  const Eigen::Map<const core::Vec3> t(parameters[1]);
  const core::Mat3 dR = core::expSO3(w) * R0_ * RdT_;
  const core::Vec3 b = dR * td_;
  core::Vec6 d;
  d.head<3>() = t - b;
  d.tail<3>() = core::logSO3(dR);
  Eigen::Map<Eigen::Matrix<double, 6, 1>> res(residuals);
  res = L_ * d;
  // First order in the chart: d(exp(w) a)/dw = -hat(a); the rotation part's Jacobian is the
  // identity up to the size of the residual (|w| is one update, the term's delta a few mrad).
  using RowJac63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;
  if (jacobians && jacobians[0]) {
    Eigen::Matrix<double, 6, 3> Jd;
    Jd.topRows<3>() = core::hat(b);
    Jd.bottomRows<3>() = core::Mat3::Identity();
    Eigen::Map<RowJac63> J(jacobians[0]);
    J = L_ * Jd;
  }
  if (jacobians && jacobians[1]) {
    Eigen::Matrix<double, 6, 3> Jd;
    Jd.topRows<3>() = core::Mat3::Identity();
    Jd.bottomRows<3>().setZero();
    Eigen::Map<RowJac63> J(jacobians[1]);
    J = L_ * Jd;
  }
  return true;
}

}  // namespace tessera::motion
