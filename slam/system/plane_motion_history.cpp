#include "slam/system/plane_motion_history.h"

#include <Eigen/Cholesky>
#include <unordered_set>

namespace tessera::system {

namespace {

core::Mat3 skew(const core::Vec3& p) {
  core::Mat3 S;
  S << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
  return S;
}

}  // namespace

void PlaneMotionHistory::update(const std::vector<Observation>& planes, const core::SE3& C_prev,
                                const core::SE3& T_c) {
  std::unordered_set<int> seen;
  const core::Mat3 Rw = C_prev.rotation();
  for (const Observation& o : planes) {
    if (o.plane_id < 0 || !o.covariance.allFinite() || o.covariance.cwiseAbs().maxCoeff() <= 0) {
      continue;
    }
    seen.insert(o.plane_id);
    Step s;
    s.M = C_prev * T_c * o.T_body.inverse() * C_prev.inverse();
    // exp(xi) acts on the left of T_b, in the previous camera frame: the centroid moves by
    // v + w x p, so J = [I, -[p]x] (twist order [v; w]).
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = core::Mat3::Identity();
    J.rightCols<3>() = -skew(o.centroid_prev);
    const core::Mat3 cov_cam = J * o.covariance * J.transpose();
    s.cov = Rw * cov_cam * Rw.transpose() +
            opt_.sigma_floor * opt_.sigma_floor * core::Mat3::Identity();
    std::deque<Step>& q = steps_[o.plane_id];
    q.push_back(s);
    while (static_cast<int>(q.size()) > opt_.window) q.pop_front();
  }
  for (auto it = steps_.begin(); it != steps_.end();) {
    it = seen.count(it->first) ? std::next(it) : steps_.erase(it);
  }
}

PlaneMotionHistory::Evidence PlaneMotionHistory::evidence(int plane_id,
                                                          const core::Vec3& centroid_world) const {
  Evidence e;
  const auto it = steps_.find(plane_id);
  if (it == steps_.end() || it->second.empty()) return e;
  core::SE3 A;
  core::Mat3 cov = core::Mat3::Zero();
  for (const Step& s : it->second) {
    A = s.M * A;
    cov += s.cov;
  }
  const core::Vec3 disp = centroid_world - A.inverse() * centroid_world;
  e.frames = static_cast<int>(it->second.size());
  e.displacement = disp.norm();
  e.d2 = disp.dot(cov.ldlt().solve(disp));
  return e;
}

}  // namespace tessera::system
