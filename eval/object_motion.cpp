#include "eval/object_motion.h"

#include <cmath>

namespace tessera::eval {

namespace {

bool stepMoves(const core::SE3& a, const core::SE3& b, const ObjectMotionOptions& opt) {
  const core::SE3 d = a.inverse() * b;
  const double angle_deg = core::rotationAngle(d.rotation()) * 180.0 / M_PI;
  return d.translation().norm() > opt.min_translation || angle_deg > opt.min_rotation_deg;
}

}  // namespace

std::vector<int> restingObjects(const std::map<int, core::Trajectory>& objects, double stamp,
                                const ObjectMotionOptions& opt) {
  std::vector<int> resting;
  for (const auto& [id, traj] : objects) {
    if (traj.empty()) continue;
    const std::optional<std::size_t> k = traj.closestIndexWithin(stamp, opt.max_difference);
    if (!k) continue;
    const std::size_t i = *k;
    bool moves = false;
    if (i > 0) moves = moves || stepMoves(traj[i - 1].pose, traj[i].pose, opt);
    if (i + 1 < traj.size()) moves = moves || stepMoves(traj[i].pose, traj[i + 1].pose, opt);
    if (!moves) resting.push_back(id);
  }
  return resting;  // std::map iterates in ascending id order
}

}  // namespace tessera::eval
