#include "eval/alignment.h"

#include <Eigen/SVD>

#include "slam/core/error.h"

namespace tessera::eval {

Alignment alignPoints(const std::vector<core::Vec3>& model, const std::vector<core::Vec3>& data,
                      bool with_scale) {
  if (model.empty() || model.size() != data.size()) {
    throw core::ComputeError("alignment needs two equally long, non-empty point sets");
  }
  const double n = static_cast<double>(model.size());
  core::Vec3 mean_m = core::Vec3::Zero(), mean_d = core::Vec3::Zero();
  for (std::size_t i = 0; i < model.size(); ++i) {
    mean_m += model[i];
    mean_d += data[i];
  }
  mean_m /= n;
  mean_d /= n;
  core::Mat3 W = core::Mat3::Zero();
  double sigma_m = 0.0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    const core::Vec3 mc = model[i] - mean_m;
    W += mc * (data[i] - mean_d).transpose();
    sigma_m += mc.squaredNorm();
  }
  sigma_m /= n;
  Eigen::JacobiSVD<core::Mat3> svd(W.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const core::Mat3 U = svd.matrixU();
  const core::Mat3 V = svd.matrixV();
  core::Mat3 S = core::Mat3::Identity();
  if (U.determinant() * V.determinant() < 0.0) S(2, 2) = -1.0;
  Alignment a;
  a.R = U * S * V.transpose();
  if (with_scale) {
    if (sigma_m <= 0.0) throw core::ComputeError("Sim(3) alignment of a single point has no scale");
    // W^T / n is the cross-covariance; its singular values times S over sigma_m give the scale.
    a.scale = (svd.singularValues().asDiagonal() * S).trace() / n / sigma_m;
  }
  a.t = mean_d - a.scale * (a.R * mean_m);
  return a;
}

}  // namespace tessera::eval
