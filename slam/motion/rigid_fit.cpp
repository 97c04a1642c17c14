#include "slam/motion/rigid_fit.h"

#include <Eigen/SVD>

namespace tessera::motion {

std::optional<core::SE3> fitRigidTransform(const core::Vec3* cur, const core::Vec3* prev, int count,
                                           const double* weights) {
  if (count < 3) return std::nullopt;
  double W = 0.0;
  core::Vec3 mc = core::Vec3::Zero(), mp = core::Vec3::Zero();
  for (int k = 0; k < count; ++k) {
    const double w = weights ? weights[k] : 1.0;
    W += w;
    mc += w * cur[k];
    mp += w * prev[k];
  }
  if (!(W > 0.0)) return std::nullopt;
  mc /= W;
  mp /= W;
  core::Mat3 S = core::Mat3::Zero();  // cross-covariance, prev = R cur
  for (int k = 0; k < count; ++k) {
    const double w = weights ? weights[k] : 1.0;
    S.noalias() += w * (prev[k] - mp) * (cur[k] - mc).transpose();
  }
  const Eigen::JacobiSVD<core::Mat3> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const core::Vec3 sv = svd.singularValues();
  // Rank 2 suffices (coplanar points, as on one plane); rank 1 (collinear) does not.
  if (!(sv(0) > 0.0) || sv(1) < 1e-9 * sv(0)) return std::nullopt;
  core::Mat3 D = core::Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  const core::Mat3 R = svd.matrixU() * D * svd.matrixV().transpose();
  return core::SE3(R, mp - R * mc);
}

}  // namespace tessera::motion
