#include "tests/segment/synthetic_scene.h"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

namespace tessera::segment::testing {

namespace {

core::Vec3 V(double x, double y, double z) { return core::Vec3(x, y, z); }

// An axis-aligned box [x0,x1] x [y0,y1] x [z0,z1] (y down: y1 is the bottom): its five faces
// other than the bottom one.
void addBox(Scene& s, double x0, double x1, double y0, double y1, double z0, double z1) {
  const double dx = x1 - x0, dy = y1 - y0, dz = z1 - z0;
  s.faces.push_back({V(x0, y0, z0), V(dx, 0, 0), V(0, dy, 0)});  // front (z = z0)
  s.faces.push_back({V(x0, y0, z1), V(dx, 0, 0), V(0, dy, 0)});  // back
  s.faces.push_back({V(x0, y0, z0), V(0, 0, dz), V(0, dy, 0)});  // left (x = x0)
  s.faces.push_back({V(x1, y0, z0), V(0, 0, dz), V(0, dy, 0)});  // right
  s.faces.push_back({V(x0, y0, z0), V(dx, 0, 0), V(0, 0, dz)});  // top (y = y0)
}

}  // namespace

core::Mat3 cameraRotation(double yaw_deg, double pitch_deg) {
  const double yaw = yaw_deg * M_PI / 180.0, pitch = pitch_deg * M_PI / 180.0;
  // Camera-to-world: yaw about the world y axis (down), then pitch about the camera x axis.
  const Eigen::AngleAxisd turn(yaw, core::Vec3::UnitY());
  const Eigen::AngleAxisd tilt(-pitch, core::Vec3::UnitX());
  const core::Mat3 camera_to_world = (turn * tilt).toRotationMatrix();
  return camera_to_world.transpose();
}

Rendering render(const Scene& scene, const core::Intrinsics& K) {
  Rendering r;
  r.depth = cv::Mat(K.height, K.width, CV_32FC1, cv::Scalar(0));
  r.face_ids = cv::Mat(K.height, K.width, CV_32SC1, cv::Scalar(-1));
  struct CamRect {
    core::Vec3 o, e1, e2, n;
    double e1n2, e2n2;
  };
  std::vector<CamRect> rects;
  for (const Rect& f : scene.faces) {
    CamRect c;
    c.o = scene.R * (f.origin - scene.centre);
    c.e1 = scene.R * f.e1;
    c.e2 = scene.R * f.e2;
    c.n = c.e1.cross(c.e2).normalized();
    if (c.n.dot(c.o) > 0) c.n = -c.n;
    c.e1n2 = c.e1.squaredNorm();
    c.e2n2 = c.e2.squaredNorm();
    rects.push_back(c);
    r.normals.push_back(c.n);
    r.offsets.push_back(-c.n.dot(c.o));
  }
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const core::Vec3 ray((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      double best = std::numeric_limits<double>::infinity();
      int id = -1;
      for (std::size_t i = 0; i < rects.size(); ++i) {
        const CamRect& c = rects[i];
        const double den = c.n.dot(ray);
        if (std::abs(den) < 1e-12) continue;
        const double t = c.n.dot(c.o) / den;  // depth, since ray.z = 1
        if (!(t > 0.05) || t >= best) continue;
        const core::Vec3 q = t * ray - c.o;
        const double s1 = q.dot(c.e1) / c.e1n2, s2 = q.dot(c.e2) / c.e2n2;
        if (s1 < 0 || s1 > 1 || s2 < 0 || s2 > 1) continue;
        best = t;
        id = static_cast<int>(i);
      }
      if (id >= 0) {
        r.depth.at<float>(v, u) = static_cast<float>(best);
        r.face_ids.at<int>(v, u) = id;
      }
    }
  }
  return r;
}

void degrade(Rendering& r, const KinectNoise& k) {
  std::mt19937 rng(k.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int v = 0; v < r.depth.rows; ++v) {
    for (int u = 0; u < r.depth.cols; ++u) {
      float& z = r.depth.at<float>(v, u);
      if (z <= 0) continue;
      const double sigma = k.a + k.b * (z - 0.4) * (z - 0.4);
      const double noisy = z + sigma * gauss(rng);
      const double disparity =
          std::round(k.focal_baseline / noisy * k.disparity_steps) / k.disparity_steps;
      z = static_cast<float>(k.focal_baseline / disparity);
    }
  }
  std::uniform_int_distribution<int> pu(0, r.depth.cols - 1), pv(0, r.depth.rows - 1), pr(3, 8);
  for (int i = 0; i < k.holes; ++i) {
    const cv::Point c(pu(rng), pv(rng));
    const int radius = pr(rng);
    cv::circle(r.depth, c, radius, cv::Scalar(0), cv::FILLED);
    cv::circle(r.face_ids, c, radius, cv::Scalar(-1), cv::FILLED);
  }
}

Scene roomCorner() {
  Scene s;
  s.name = "room corner";
  // Floor y = 1.0 (1 m below the camera), right wall x = 1.2, back wall z = 2.4, 2.5 m high:
  // the corner is 2.7 m away, in the middle of the view.
  s.faces.push_back({V(-3.0, 1.0, 0.0), V(4.2, 0, 0), V(0, 0, 2.4)});   // 0 floor
  s.faces.push_back({V(1.2, -1.5, 0.0), V(0, 0, 2.4), V(0, 2.5, 0)});   // 1 right wall
  s.faces.push_back({V(-3.0, -1.5, 2.4), V(4.2, 0, 0), V(0, 2.5, 0)});  // 2 back wall
  s.R = cameraRotation(26.0, 20.0);
  s.creases = {{0, 1}, {0, 2}, {1, 2}};
  return s;
}

Scene boxOnFloor() {
  Scene s;
  s.name = "box on the floor";
  s.faces.push_back({V(-4.0, 1.0, 0.0), V(8.0, 0, 0), V(0, 0, 3.4)});   // 0 floor
  s.faces.push_back({V(-4.0, -1.5, 3.4), V(8.0, 0, 0), V(0, 2.5, 0)});  // 1 back wall
  addBox(s, -0.35, 0.35, 0.4, 1.0, 1.9, 2.5);                           // 2-6 box
  // Seen from the front left, 1.2 m above the floor: front, left side and top are visible.
  s.centre = V(-1.0, -0.2, 0.4);
  s.R = cameraRotation(29.0, 23.6);
  // Front 2, back 3, left 4, right 5, top 6; the floor meets the vertical faces and the wall.
  s.creases = {{0, 2}, {0, 3}, {0, 4}, {0, 5}, {2, 4}, {2, 5}, {3, 4},
               {3, 5}, {2, 6}, {3, 6}, {4, 6}, {5, 6}, {0, 1}};
  return s;
}

Scene twoParallelPlanes() {
  Scene s;
  s.name = "two parallel planes";
  // Two boards facing the camera, turned 15 deg about the vertical axis, 0.6 m apart in depth;
  // the near one covers the left part of the far one.
  const double c = std::cos(15.0 * M_PI / 180.0), sn = std::sin(15.0 * M_PI / 180.0);
  const core::Vec3 across(c, 0, sn), down(0, 1, 0);
  s.faces.push_back({V(-1.6, -1.0, 2.2), 3.0 * across, 2.0 * down});  // 0 far
  s.faces.push_back({V(-1.4, -0.6, 1.6), 1.3 * across, 1.4 * down});  // 1 near
  return s;
}

Scene tiltedPlane() {
  Scene s;
  s.name = "tilted plane";
  // A large board whose normal makes 60 deg with the optical axis, visible from 1.2 to 3.6 m.
  const double a = 60.0 * M_PI / 180.0;
  const core::Vec3 along(std::cos(a), 0, std::sin(a));  // in-plane, receding to the right
  s.faces.push_back({V(-0.9, -1.2, 1.0), 3.0 * along, V(0, 2.4, 0)});
  return s;
}

Rendering cylinderScene(double radius, double distance) {
  const core::Intrinsics K;
  Rendering r;
  r.depth = cv::Mat(K.height, K.width, CV_32FC1, cv::Scalar(0));
  r.face_ids = cv::Mat(K.height, K.width, CV_32SC1, cv::Scalar(-1));
  const double wall = distance + 1.5;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const double x = (u - K.cx) / K.fx, y = (v - K.cy) / K.fy;  // ray (x, y, 1)
      // (t x)^2 + (t - distance)^2 = radius^2: nearest root.
      const double a = x * x + 1, b = -2 * distance, c = distance * distance - radius * radius;
      const double disc = b * b - 4 * a * c;
      double z = wall;
      int face = 1;
      if (disc >= 0) {
        const double t = (-b - std::sqrt(disc)) / (2 * a);
        if (std::abs(t * y) < 0.4) z = t, face = 0;
      }
      r.depth.at<float>(v, u) = static_cast<float>(z);
      r.face_ids.at<int>(v, u) = face;
    }
  }
  r.normals = {core::Vec3(0, 0, -1), core::Vec3(0, 0, -1)};  // unused for the cylinder
  r.offsets = {distance, wall};
  return r;
}

}  // namespace tessera::segment::testing
