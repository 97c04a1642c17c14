// Moments, the closed-form smallest eigenvalue and the cheap normal against Eigen's solver.
#include "slam/segment/plane_moments.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

namespace tessera::segment {
namespace {

TEST(PlaneMoments, SmallestEigenvalueMatchesEigen) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    // Covariances of flat point sets: two large and one small eigenvalue, random orientation.
    const Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    const core::Mat3 R = q.normalized().toRotationMatrix();
    const double small = std::pow(10.0, -7.0 + 5.0 * (trial % 10) / 9.0);
    const core::Vec3 ev(small, 0.01 + std::abs(g(rng)), 0.02 + std::abs(g(rng)));
    const core::Mat3 C = R * ev.asDiagonal() * R.transpose();
    const double expected = Eigen::SelfAdjointEigenSolver<core::Mat3>(C).eigenvalues()(0);
    EXPECT_NEAR(smallestEigenvalue(C), expected, 1e-9 * expected + 1e-15) << "trial " << trial;
  }
  // Repeated roots (degenerate point sets) go through the trigonometric fallback, whose acos
  // costs about half the digits there.
  EXPECT_NEAR(smallestEigenvalue(core::Mat3::Identity() * 2.0), 2.0, 1e-7);
  EXPECT_NEAR(smallestEigenvalue(core::Vec3(0.5, 0.5, 3.0).asDiagonal().toDenseMatrix()), 0.5,
              1e-7);
  EXPECT_EQ(smallestEigenvalue(core::Mat3::Zero()), 0.0);
}

TEST(PlaneMoments, FitRecoversANoisyPlaneAndOrientsItTowardTheCamera) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  // Plane n.x + d = 0 with n toward the camera at the origin: points at z ~ 2.
  const core::Vec3 n = core::Vec3(0.2, -0.5, -1.0).normalized();
  const double d = 2.0;
  const core::Vec3 a = n.unitOrthogonal(), b = n.cross(a);
  PlaneMoments m, half1, half2;
  for (int i = 0; i < 5000; ++i) {
    const core::Vec3 p = -d * n + uni(rng) * a + uni(rng) * b + noise(rng) * n;
    m.add(p.x(), p.y(), p.z());
    (i % 2 ? half1 : half2).add(p.x(), p.y(), p.z());
  }
  for (bool accurate : {false, true}) {
    const PlaneFit f = fitPlane(m, accurate);
    EXPECT_LT(std::acos(std::min(1.0, f.normal.dot(n))), 0.002);
    EXPECT_NEAR(f.d, d, 1e-3);
    EXPECT_LT(f.normal.dot(f.centroid), 0.0);
    EXPECT_NEAR(f.mse, 0.002 * 0.002, 0.3 * 0.002 * 0.002);
  }
  EXPECT_NEAR(m.planeMse(), fitPlane(m, true).mse, 1e-12);
  const core::Vec3 cheap = m.normal(m.planeMse());
  EXPECT_GT(cheap.dot(fitPlane(m, true).normal), 1.0 - 1e-9);
  // Moments add: the union's plane is the plane of the union.
  const PlaneMoments sum = half1 + half2;
  EXPECT_DOUBLE_EQ(sum.n, m.n);
  EXPECT_NEAR(sum.planeMse(), m.planeMse(), 1e-12);
  EXPECT_NEAR(sum.sxx, m.sxx, 1e-9 * m.sxx);
}

TEST(PlaneMoments, CovarianceOfKnownPoints) {
  PlaneMoments m;
  m.add(0, 0, 1);
  m.add(2, 0, 1);
  m.add(0, 2, 1);
  m.add(2, 2, 1);
  EXPECT_EQ(m.centroid(), core::Vec3(1, 1, 1));
  const core::Mat3 c = m.covariance();
  EXPECT_DOUBLE_EQ(c(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(c(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(c(2, 2), 0.0);
  EXPECT_DOUBLE_EQ(c(0, 1), 0.0);
  EXPECT_EQ(m.planeMse(), 0.0);
  EXPECT_EQ(m.normal(0.0), core::Vec3(0, 0, -1));  // the plane z = 1, normal toward the origin
}

// remove() takes back add(), exactly for points whose products are exact in binary: a pixel the
// crease sweep moves to another region leaves no trace in the one it left.
TEST(PlaneMomentsRemove, TakesBackAnAdd) {
  PlaneMoments m, before;
  m.add(0.5, -1.25, 2.0);
  m.add(1.0, 0.75, 3.5);
  before = m;
  m.add(-0.25, 2.5, 4.0);
  m.remove(-0.25, 2.5, 4.0);
  EXPECT_EQ(m.n, before.n);
  EXPECT_EQ(m.sx, before.sx);
  EXPECT_EQ(m.sy, before.sy);
  EXPECT_EQ(m.sz, before.sz);
  EXPECT_EQ(m.sxx, before.sxx);
  EXPECT_EQ(m.sxy, before.sxy);
  EXPECT_EQ(m.sxz, before.sxz);
  EXPECT_EQ(m.syy, before.syy);
  EXPECT_EQ(m.syz, before.syz);
  EXPECT_EQ(m.szz, before.szz);
}

}  // namespace
}  // namespace tessera::segment
