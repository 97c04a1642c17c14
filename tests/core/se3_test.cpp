#include "slam/core/se3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam/core/error.h"

namespace tessera::core {
namespace {

Vec6 randomTwist(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec3 axis(u(rng), u(rng), u(rng));
  axis.normalize();
  std::uniform_real_distribution<double> a(0.0, max_angle);
  Vec6 xi;
  xi << u(rng), u(rng), u(rng), a(rng) * axis;
  return xi;
}

TEST(SE3, ExpLogRoundTripGeneric) {
  std::mt19937 rng(1);
  for (int k = 0; k < 500; ++k) {
    const Vec6 xi = randomTwist(rng, M_PI - 1e-3);
    const Vec6 back = SE3::exp(xi).log();
    EXPECT_LT((back - xi).norm(), 1e-9) << "k=" << k;
  }
}

TEST(SE3, ExpLogSmallAngles) {
  for (double th : {0.0, 1e-14, 1e-10, 1e-7, 1e-5, 1e-3}) {
    Vec6 xi;
    xi << 0.3, -0.2, 0.1, th * 0.6, th * 0.0, th * 0.8;
    const SE3 T = SE3::exp(xi);
    EXPECT_TRUE(T.isValid(1e-12)) << th;
    EXPECT_LT((T.log() - xi).norm(), 1e-12) << th;
  }
}

TEST(SE3, LogNearPi) {
  for (double eps : {0.0, 1e-12, 1e-9, 1e-6, 1e-3}) {
    const Vec3 axis = Vec3(1.0, 2.0, -2.0).normalized();
    const double th = M_PI - eps;
    const Mat3 R = Eigen::AngleAxisd(th, axis).toRotationMatrix();
    const Vec3 w = logSO3(R);
    EXPECT_NEAR(w.norm(), th, 1e-9) << eps;
    // At exactly pi the axis sign is ambiguous; the rotation must still match.
    EXPECT_LT((expSO3(w) - R).norm(), 1e-9) << eps;
    if (eps > 0) {
      EXPECT_LT((w - th * axis).norm(), 1e-6) << eps;
    }
    Vec6 xi;
    xi << 0.5, -1.0, 2.0, w;
    EXPECT_LT((SE3::exp(xi).log() - xi).norm(), 1e-7) << eps;
  }
}

TEST(SE3, CompositionAndInverse) {
  std::mt19937 rng(2);
  for (int k = 0; k < 100; ++k) {
    const SE3 a = SE3::exp(randomTwist(rng, 3.0));
    const SE3 b = SE3::exp(randomTwist(rng, 3.0));
    const Vec3 p(0.3, -1.2, 2.5);
    EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-12);
    EXPECT_LT(((a * a.inverse()).matrix() - Mat4::Identity()).norm(), 1e-12);
    EXPECT_LT(((a * b).matrix() - a.matrix() * b.matrix()).norm(), 1e-12);
  }
}

TEST(SE3, QuaternionIsNormalisedAndSignStable) {
  const Eigen::Quaterniond q(-0.5, 0.5, -0.5, 0.5);  // w < 0
  const SE3 T(q, Vec3(1, 2, 3));
  const Eigen::Quaterniond out = T.quaternion();
  EXPECT_GE(out.w(), 0.0);
  EXPECT_NEAR(out.norm(), 1.0, 1e-15);
  EXPECT_TRUE(out.isApprox(Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5), 1e-12));
  // Same rotation from +q and -q gives the same numbers.
  const SE3 T2(Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5), Vec3::Zero());
  EXPECT_EQ(T2.quaternion().coeffs(), out.coeffs());
  // Unnormalised input is normalised.
  const SE3 T3(Eigen::Quaterniond(2.0, 0.0, 0.0, 0.0), Vec3::Zero());
  EXPECT_LT((T3.rotation() - Mat3::Identity()).norm(), 1e-15);
  // w == 0: the first non-zero vector component is made positive.
  const SE3 T4(Eigen::Quaterniond(0.0, 0.0, -1.0, 0.0), Vec3::Zero());
  EXPECT_EQ(T4.quaternion().y(), 1.0);
}

TEST(SE3, RejectsZeroOrNonFiniteQuaternion) {
  EXPECT_THROW(SE3(Eigen::Quaterniond(0, 0, 0, 0), Vec3::Zero()), ParameterError);
  EXPECT_THROW(SE3(Eigen::Quaterniond(NAN, 0, 0, 1), Vec3::Zero()), ParameterError);
}

TEST(SE3, AdjointIdentity) {
  std::mt19937 rng(3);
  const SE3 T = SE3::exp(randomTwist(rng, 2.0));
  const Vec6 xi = randomTwist(rng, 1.0);
  const SE3 lhs = SE3::exp(T.adjoint() * xi);
  const SE3 rhs = T * SE3::exp(xi) * T.inverse();
  EXPECT_LT((lhs.matrix() - rhs.matrix()).norm(), 1e-10);
}

TEST(SE3, PointJacobianMatchesNumeric) {
  std::mt19937 rng(4);
  const SE3 T = SE3::exp(randomTwist(rng, 2.0));
  const Vec3 p(0.4, -0.7, 1.9);
  const auto J = T.pointJacobian(p);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vec6 d = Vec6::Zero();
    d[k] = h;
    const Vec3 num = ((SE3::exp(d) * T) * p - (SE3::exp(-d) * T) * p) / (2 * h);
    EXPECT_LT((num - J.col(k)).norm(), 1e-8) << k;
  }
}

TEST(SO3, LeftJacobianMatchesNumericAndInverse) {
  std::mt19937 rng(5);
  for (double scale : {1e-9, 1e-3, 1.0, 3.0}) {
    const Vec3 w = randomTwist(rng, scale).tail<3>();
    const Mat3 J = leftJacobianSO3(w);
    EXPECT_LT((J * leftJacobianInverseSO3(w) - Mat3::Identity()).norm(), 1e-9) << scale;
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Vec3 d = Vec3::Zero();
      d[k] = h;
      // exp(w + d) exp(w)^-1 ~= exp(J d)
      const Vec3 num = (logSO3(expSO3(w + d) * expSO3(w).transpose()) -
                        logSO3(expSO3(w - d) * expSO3(w).transpose())) / (2 * h);
      EXPECT_LT((num - J.col(k)).norm(), 1e-7) << scale << " " << k;
    }
  }
}

TEST(SE3, FromMatrixReorthonormalises) {
  Mat4 m = SE3::exp((Vec6() << 1, 2, 3, 0.1, 0.2, 0.3).finished()).matrix();
  m(0, 1) += 1e-7;
  const SE3 T = SE3::fromMatrix(m);
  EXPECT_TRUE(T.isValid(1e-12));
  EXPECT_EQ(T.translation(), Vec3(m(0, 3), m(1, 3), m(2, 3)));
}

TEST(SE3, InterpolateEndpointsAndMidpoint) {
  const SE3 a(Eigen::Quaterniond::Identity(), Vec3(0, 0, 0));
  const SE3 b(Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Vec3::UnitZ())), Vec3(2, 0, 0));
  EXPECT_LT((interpolate(a, b, 0.0).matrix() - a.matrix()).norm(), 1e-12);
  EXPECT_LT((interpolate(a, b, 1.0).matrix() - b.matrix()).norm(), 1e-12);
  const SE3 m = interpolate(a, b, 0.5);
  EXPECT_NEAR(rotationAngle(m.rotation()), 0.5, 1e-12);
  EXPECT_NEAR(m.translation().x(), 1.0, 1e-12);
}

}  // namespace
}  // namespace tessera::core
