#pragma once
// Analytic test scenes for the segmentation tests: rectangles ray-cast into a depth image with
// the ground-truth face of every pixel, and a Kinect-like degradation (noise that grows with the
// square of the depth, disparity quantisation, holes), all seeded.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"

namespace tessera::segment::testing {

/// A planar rectangle {origin + s e1 + t e2 : s, t in [0, 1]} (e1 orthogonal to e2), in the
/// world frame.
struct Rect {
  core::Vec3 origin;
  core::Vec3 e1;
  core::Vec3 e2;
};

struct Scene {
  std::string name;
  std::vector<Rect> faces;  ///< face id = index
  /// World-to-camera rotation and camera centre: x_cam = R (x_world - centre); camera axes
  /// x right, y down, z forward.
  core::Mat3 R = core::Mat3::Identity();
  core::Vec3 centre = core::Vec3::Zero();
  /// Faces that share an edge in 3D (a plane must not straddle them).
  std::vector<std::pair<int, int>> creases;
};

struct Rendering {
  cv::Mat depth;     ///< CV_32FC1, metres, 0 where no face is hit
  cv::Mat face_ids;  ///< CV_32SC1, face index or -1
  /// Per face, plane in camera coordinates with the normal toward the camera: n.x + d = 0.
  std::vector<core::Vec3> normals;
  std::vector<double> offsets;
};

/// Ray-casts the nearest face through every pixel centre.
Rendering render(const Scene& scene, const core::Intrinsics& K);

struct KinectNoise {
  std::uint32_t seed = 1;
  /// sigma(z) = a + b (z - 0.4)^2, m (Nguyen, Izadi, Lovell 2012, axial noise of the Kinect v1).
  double a = 0.0012;
  double b = 0.0019;
  /// Disparity quantisation: z = fb / (round(fb / z * steps) / steps); Kinect v1 has
  /// fb ~ 575 px * 0.075 m and 1/8 px disparity steps.
  double focal_baseline = 575.0 * 0.075;
  double disparity_steps = 8.0;
  /// Circular holes of radius 3-8 px.
  int holes = 25;
};

/// Adds noise, quantisation and holes in place (face_ids of new holes become -1).
void degrade(Rendering& r, const KinectNoise& noise = {});

// The scenes of the tests, seen by a VGA camera at about 1 m height looking slightly down.
Scene roomCorner();
Scene boxOnFloor();
Scene twoParallelPlanes();
Scene tiltedPlane();

/// A vertical cylinder (a torso: radius 0.15-0.25 m, 0.8 m high; face 0) `distance` metres
/// ahead of a VGA camera, a fronto-parallel wall 1.5 m behind it (face 1). Not noisy yet.
Rendering cylinderScene(double radius, double distance);

/// Rotation of a camera that looks along the world +z axis after turning by `yaw_deg` to the
/// right and `pitch_deg` down.
core::Mat3 cameraRotation(double yaw_deg, double pitch_deg);

}  // namespace tessera::segment::testing
