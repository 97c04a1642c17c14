#include "slam/render/projection.h"

namespace tessera::render {

Eigen::Matrix4d projectionMatrix(const core::Intrinsics& K, double near_m, double far_m) {
  const double w = K.width;
  const double h = K.height;
  // Window x = (ndc_x + 1) w / 2 must equal u + 0.5 = fx x / z + cx + 0.5, hence
  // clip_x = ndc_x z = (2 fx / w) x + ((2 cx + 1) / w - 1) z; the same for y with v.
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * K.fx / w;
  P(0, 2) = (2.0 * K.cx + 1.0) / w - 1.0;
  P(1, 1) = 2.0 * K.fy / h;
  P(1, 2) = (2.0 * K.cy + 1.0) / h - 1.0;
  P(2, 2) = (far_m + near_m) / (far_m - near_m);
  P(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  P(3, 2) = 1.0;
  return P;
}

}  // namespace tessera::render
