#include "datasets/synth/scene_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace tessera::synth {

core::SE3 planarToSE3(const PlanarPose& p, double z) {
  return core::SE3(Eigen::AngleAxisd(p.yaw, core::Vec3::UnitZ()).toRotationMatrix(),
                   core::Vec3(p.x, p.y, z));
}

core::SE3 cameraMount(const CameraRig& rig) {
  // Optical frame (x right, y down, z forward) in the base frame (x forward, y left, z up).
  core::Mat3 R0;
  R0.col(0) = core::Vec3(0, -1, 0);
  R0.col(1) = core::Vec3(0, 0, -1);
  R0.col(2) = core::Vec3(1, 0, 0);
  const core::Mat3 pitch =
      Eigen::AngleAxisd(rig.tilt_deg * M_PI / 180.0, core::Vec3::UnitY()).toRotationMatrix();
  return core::SE3(pitch * R0, core::Vec3(0, 0, rig.height));
}

std::vector<core::SE3> stackBoxPoses(const PlanarObject& object) {
  std::vector<core::SE3> poses;
  double z = 0.0;
  for (const StackBox& b : object.boxes) {
    poses.push_back(planarToSE3({b.dx, b.dy, b.yaw_deg * M_PI / 180.0}, z + b.size.z() / 2));
    z += b.size.z();
  }
  return poses;
}

StackBounds stackBounds(const PlanarObject& object) {
  StackBounds bounds;
  bounds.min = core::Vec3::Constant(1e9);
  bounds.max = core::Vec3::Constant(-1e9);
  const std::vector<core::SE3> poses = stackBoxPoses(object);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const core::Vec3 h = object.boxes[i].size / 2;
    for (int c = 0; c < 8; ++c) {
      const core::Vec3 corner(c & 1 ? h.x() : -h.x(), c & 2 ? h.y() : -h.y(),
                              c & 4 ? h.z() : -h.z());
      const core::Vec3 p = poses[i] * corner;
      bounds.min = bounds.min.cwiseMin(p);
      bounds.max = bounds.max.cwiseMax(p);
    }
  }
  return bounds;
}

double pusherSetback(const PlanarObject& object, double person_height) {
  // Shoulder ~0.1 m behind the pelvis line is ignored; 0.3 H puts the hands on the face with the
  // elbows slightly bent for any height (arm + hand ~0.44 H, shoulder-to-hand drop ~0.2 H).
  return -stackBounds(object).min.x() + 0.3 * person_height;
}

double pusherHandHeight(double person_height) { return 0.6 * person_height; }

}  // namespace tessera::synth
