#include "slam/render/look_at.h"

#include "slam/core/error.h"

namespace tessera::render {

core::SE3 lookAt(const core::Vec3& eye, const core::Vec3& target, const core::Vec3& up_world) {
  const core::Vec3 forward = target - eye;
  if (!forward.allFinite() || !up_world.allFinite() || forward.norm() < 1e-12) {
    throw core::ParameterError("render::lookAt: eye and target must be finite and distinct");
  }
  const core::Vec3 z = forward.normalized();
  // x = right = forward x up for a y-down image (right-handed x, y, z).
  const core::Vec3 right = z.cross(up_world);
  if (right.norm() < 1e-9 * up_world.norm() || up_world.norm() < 1e-12) {
    throw core::ParameterError("render::lookAt: viewing direction is parallel to up_world");
  }
  const core::Vec3 x = right.normalized();
  const core::Vec3 y = z.cross(x);
  core::Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return core::SE3(R, eye);
}

}  // namespace tessera::render
