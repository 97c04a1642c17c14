#pragma once
// Pinhole camera intrinsics (no distortion: the TUM and 7-Scenes images Tessera reads are used
// as the benchmarks' own tools use them, undistorted by assumption).
#include <string>
#include <vector>

#include "slam/core/se3.h"

namespace tessera::core {

struct Intrinsics {
  double fx = 525.0;  ///< focal length in pixels, x
  double fy = 525.0;  ///< focal length in pixels, y
  double cx = 319.5;  ///< principal point x, pixels, origin at the centre of the top-left pixel
  double cy = 239.5;  ///< principal point y
  int width = 640;    ///< image width in pixels
  int height = 480;   ///< image height in pixels

  /// Named presets: tum-fr1, tum-fr2, tum-fr3, tum-ros-default, 7scenes. Throws
  /// core::ParameterError listing the valid names otherwise.
  static Intrinsics preset(const std::string& name);
  static std::vector<std::string> presetNames();

  /// Reads a YAML file. Accepted forms: plain keys `fx fy cx cy [width height]`, the same under a
  /// `camera:` map, or ORB-SLAM style `Camera.fx ...` (the cabinet data's TUM3.yaml). Throws
  /// core::InputError naming the file on a missing or non-numeric key.
  static Intrinsics fromYaml(const std::string& path);
  /// Writes the plain form (atomically: temp file then rename).
  void toYaml(const std::string& path) const;

  /// Intrinsics of the image resized by `factor` (0.5 = half size), keeping the pixel-centre
  /// convention: c' = (c + 0.5) * factor - 0.5.
  Intrinsics scaled(double factor) const;

  Vec3 backProject(double u, double v, double z) const {
    return Vec3((u - cx) * z / fx, (v - cy) * z / fy, z);
  }
  /// Projects a camera-frame point; z must be > 0.
  Eigen::Vector2d project(const Vec3& p) const {
    return Eigen::Vector2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
  }

  bool isValid() const;
};

bool operator==(const Intrinsics& a, const Intrinsics& b);

}  // namespace tessera::core
