#pragma once
// Rigid-body transforms SE(3) and their Lie algebra se(3).
//
// Convention used everywhere in Tessera: a twist is xi = [v; w] (translation part first, then
// rotation), T = exp(xi) = [exp(w^) V(w) v; 0 1]. Poses stored in trajectories are camera-to-world.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tessera::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Skew-symmetric matrix with hat(a) * b == a.cross(b).
Mat3 hat(const Vec3& a);
/// Inverse of hat() for a skew-symmetric matrix (uses the antisymmetric part).
Vec3 vee(const Mat3& m);

/// SO(3) exponential (Rodrigues), stable for tiny angles.
Mat3 expSO3(const Vec3& w);
/// SO(3) logarithm, angle in [0, pi]; stable near 0 and near pi (goes through the quaternion).
Vec3 logSO3(const Mat3& R);
/// Left Jacobian of SO(3): exp(w + dw) ~= exp(J_l(w) dw) exp(w). Also the V matrix of exp(SE3).
Mat3 leftJacobianSO3(const Vec3& w);
/// Inverse of leftJacobianSO3, stable up to |w| = pi.
Mat3 leftJacobianInverseSO3(const Vec3& w);
/// Rotation angle of R in radians, arccos((trace - 1) / 2) clamped like the TUM tools do.
double rotationAngle(const Mat3& R);

class SE3 {
 public:
  SE3() : R_(Mat3::Identity()), t_(Vec3::Zero()) {}
  /// R must be a rotation matrix (not checked in release builds; use isValid()).
  SE3(const Mat3& R, const Vec3& t) : R_(R), t_(t) {}
  /// Normalises q. Throws core::ParameterError if q is zero or non-finite.
  SE3(const Eigen::Quaterniond& q, const Vec3& t);

  static SE3 identity() { return SE3(); }
  /// From a homogeneous 4x4 matrix; the rotation block is re-orthonormalised (nearest rotation).
  static SE3 fromMatrix(const Mat4& m);
  /// exp of a twist xi = [v; w].
  static SE3 exp(const Vec6& xi);
  /// log as a twist [v; w], with |w| in [0, pi].
  Vec6 log() const;

  const Mat3& rotation() const { return R_; }
  const Vec3& translation() const { return t_; }
  Mat3& rotation() { return R_; }
  Vec3& translation() { return t_; }

  /// Unit quaternion with w >= 0 (and, when w == 0, the first non-zero of x, y, z positive), so
  /// the same rotation always yields the same four numbers.
  Eigen::Quaterniond quaternion() const;
  Mat4 matrix() const;

  SE3 inverse() const { return SE3(R_.transpose(), -(R_.transpose() * t_)); }
  SE3 operator*(const SE3& o) const { return SE3(R_ * o.R_, R_ * o.t_ + t_); }
  Vec3 operator*(const Vec3& p) const { return R_ * p + t_; }

  /// Adjoint: exp(Ad(T) xi) = T exp(xi) T^-1, for xi = [v; w].
  Mat6 adjoint() const;
  /// Jacobian of exp(xi) * T * p with respect to xi at xi = 0 (3x6, [I, -hat(T p)]).
  Eigen::Matrix<double, 3, 6> pointJacobian(const Vec3& p) const;

  /// Finite, and R orthonormal with det +1 within tol.
  bool isValid(double tol = 1e-6) const;

 private:
  Mat3 R_;
  Vec3 t_;
};

/// Interpolates between a (at s = 0) and b (at s = 1): slerp on rotation, linear on translation
/// (the usual choice for sampling trajectories; not the SE(3) geodesic).
SE3 interpolate(const SE3& a, const SE3& b, double s);

}  // namespace tessera::core
