#include "slam/core/se3.h"

#include <cmath>

#include "slam/core/error.h"

namespace tessera::core {

Mat3 hat(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

Vec3 vee(const Mat3& m) {
  return 0.5 * Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Mat3 expSO3(const Vec3& w) {
  const double th2 = w.squaredNorm();
  const Mat3 W = hat(w);
  double a, b;  // R = I + a W + b W^2
  if (th2 < 1e-10) {
    // Taylor to 4th order keeps R orthonormal to machine precision for |w| < 1e-5.
    a = 1.0 - th2 / 6.0;
    b = 0.5 - th2 / 24.0;
  } else {
    const double th = std::sqrt(th2);
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / th2;
  }
  return Mat3::Identity() + a * W + b * W * W;
}

Vec3 logSO3(const Mat3& R) {
  // Through the quaternion: Eigen's matrix-to-quaternion conversion picks the largest diagonal
  // pivot, so it is accurate near pi where the axis from (R - R^T) vanishes.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-8) {
    // theta = 2 atan2(s, w) ~ 2 s / w (1 - s^2 / (3 w^2))
    return (2.0 / q.w()) * (1.0 - s * s / (3.0 * q.w() * q.w())) * v;
  }
  const double th = 2.0 * std::atan2(s, q.w());
  return (th / s) * v;
}

Mat3 leftJacobianSO3(const Vec3& w) {
  const double th2 = w.squaredNorm();
  const Mat3 W = hat(w);
  double a, b;  // J = I + a W + b W^2
  if (th2 < 1e-8) {
    a = 0.5 - th2 / 24.0;
    b = 1.0 / 6.0 - th2 / 120.0;
  } else {
    const double th = std::sqrt(th2);
    a = (1.0 - std::cos(th)) / th2;
    b = (th - std::sin(th)) / (th2 * th);
  }
  return Mat3::Identity() + a * W + b * W * W;
}

Mat3 leftJacobianInverseSO3(const Vec3& w) {
  const double th2 = w.squaredNorm();
  const Mat3 W = hat(w);
  double b;  // J^-1 = I - W / 2 + b W^2
  if (th2 < 1e-8) {
    b = 1.0 / 12.0 + th2 / 720.0;
  } else {
    // 1/th^2 - (1 + cos th) / (2 th sin th) written with cot(th/2), finite at th = pi.
    const double th = std::sqrt(th2);
    b = 1.0 / th2 - 0.5 / (th * std::tan(0.5 * th));
  }
  return Mat3::Identity() - 0.5 * W + b * W * W;
}

double rotationAngle(const Mat3& R) {
  const double c = std::min(1.0, std::max(-1.0, (R.trace() - 1.0) / 2.0));
  return std::acos(c);
}

SE3::SE3(const Eigen::Quaterniond& q, const Vec3& t) : t_(t) {
  const double n = q.norm();
  if (!std::isfinite(n) || n < 1e-12) {
    throw ParameterError("quaternion is zero or not finite");
  }
  R_ = (Eigen::Quaterniond(q.coeffs() / n)).toRotationMatrix();
}

SE3 SE3::fromMatrix(const Mat4& m) {
  Eigen::JacobiSVD<Mat3> svd(m.topLeftCorner<3, 3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0.0) {
    Mat3 D = Mat3::Identity();
    D(2, 2) = -1.0;
    R = svd.matrixU() * D * svd.matrixV().transpose();
  }
  return SE3(R, m.topRightCorner<3, 1>());
}

SE3 SE3::exp(const Vec6& xi) {
  const Vec3 v = xi.head<3>();
  const Vec3 w = xi.tail<3>();
  return SE3(expSO3(w), leftJacobianSO3(w) * v);
}

Vec6 SE3::log() const {
  const Vec3 w = logSO3(R_);
  Vec6 xi;
  xi.head<3>() = leftJacobianInverseSO3(w) * t_;
  xi.tail<3>() = w;
  return xi;
}

Eigen::Quaterniond SE3::quaternion() const {
  Eigen::Quaterniond q(R_);
  q.normalize();
  bool flip = q.w() < 0.0;
  if (q.w() == 0.0) {
    flip = q.x() < 0.0 || (q.x() == 0.0 && (q.y() < 0.0 || (q.y() == 0.0 && q.z() < 0.0)));
  }
  if (flip) q.coeffs() = -q.coeffs();
  return q;
}

Mat4 SE3::matrix() const {
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() = R_;
  m.topRightCorner<3, 1>() = t_;
  return m;
}

Mat6 SE3::adjoint() const {
  Mat6 A = Mat6::Zero();
  A.topLeftCorner<3, 3>() = R_;
  A.topRightCorner<3, 3>() = hat(t_) * R_;
  A.bottomRightCorner<3, 3>() = R_;
  return A;
}

Eigen::Matrix<double, 3, 6> SE3::pointJacobian(const Vec3& p) const {
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>().setIdentity();
  J.rightCols<3>() = -hat(*this * p);
  return J;
}

bool SE3::isValid(double tol) const {
  if (!R_.allFinite() || !t_.allFinite()) return false;
  if (!(R_.transpose() * R_).isApprox(Mat3::Identity(), tol)) return false;
  return std::abs(R_.determinant() - 1.0) < tol;
}

SE3 interpolate(const SE3& a, const SE3& b, double s) {
  const Eigen::Quaterniond qa(a.rotation()), qb(b.rotation());
  const Eigen::Quaterniond q = qa.slerp(s, qb);
  return SE3(q.toRotationMatrix(), (1.0 - s) * a.translation() + s * b.translation());
}

}  // namespace tessera::core
