#include "tests/motion/multibody_scene.h"

#include <algorithm>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <random>

#include "slam/render/look_at.h"
#include "slam/render/mesh_builders.h"

namespace tessera::testing {

namespace {

// A tile of `tile_m` metres with corners at many scales: blurred colour noise under random
// rectangles, filled and outlined, 2-12 cm wide (they stay corners after the perspective
// minification at 2-4 m), `per_m2` per square metre. A tile must not repeat on one surface:
// repeats make wrong matches that look right.
cv::Mat cornerTexture(unsigned seed, int size, double tile_m, double per_m2) {
  std::mt19937 rng(seed);
  cv::Mat img(size, size, CV_8UC3);
  cv::RNG noise(seed);
  noise.fill(img, cv::RNG::UNIFORM, cv::Scalar::all(60), cv::Scalar::all(200));
  cv::GaussianBlur(img, img, cv::Size(0, 0), 3.0);
  const double px_per_m = size / tile_m;
  std::uniform_int_distribution<int> pos(0, size - 1), col(0, 255);
  std::uniform_int_distribution<int> len(static_cast<int>(0.02 * px_per_m),
                                         static_cast<int>(0.12 * px_per_m));
  const int count = static_cast<int>(per_m2 * tile_m * tile_m);
  const int thickness = std::max(2, static_cast<int>(0.006 * px_per_m));
  for (int k = 0; k < count; ++k) {
    const cv::Rect r(pos(rng), pos(rng), len(rng), len(rng));
    cv::rectangle(img, r, cv::Scalar(col(rng), col(rng), col(rng)), k % 3 == 0 ? -1 : thickness);
  }
  return img;
}

}  // namespace

core::SE3 MultibodyPair::cameraMotion() const {
  return prev.T_world_camera.inverse() * cur.T_world_camera;
}

core::SE3 MultibodyPair::egocentricMotion(int k) const {
  const SceneBox& b = scene.boxes.at(k);
  const core::SE3 T_oc_prev = b.pose_prev.inverse() * prev.T_world_camera;
  const core::SE3 T_oc_cur = b.pose_cur.inverse() * cur.T_world_camera;
  return T_oc_prev.inverse() * T_oc_cur;
}

int MultibodyPair::bodyOfSurface(int surface) {
  if (surface <= 0) return -1;
  if (surface < 10) return 0;
  return (surface - 11) / 10 + 1;
}

MultibodyPair renderMultibody(render::Renderer& r, const MultibodyScene& scene, int width,
                              int height) {
  using core::Vec3;
  MultibodyPair p;
  p.scene = scene;
  p.K = core::Intrinsics::preset("tum-ros-default").scaled(width / 640.0);
  p.K.height = height;
  std::vector<std::shared_ptr<render::Mesh>> boxes;
  for (std::size_t k = 0; k < scene.boxes.size(); ++k) {
    auto m = std::make_shared<render::Mesh>(
        render::makeBox(scene.boxes[k].size, static_cast<std::uint16_t>(11 + 10 * k), 1.0));
    if (scene.boxes[k].textured) {
      m->texture = cornerTexture(100 + static_cast<unsigned>(k), 512, 1.0, 250.0);
    } else {
      m->base_color_bgr = cv::Vec3b(150, 150, 150);
    }
    boxes.push_back(m);
  }
  std::shared_ptr<render::Mesh> room, wall;
  if (scene.room) {
    room = std::make_shared<render::Mesh>(render::makeBox(Vec3(6, 5, 3), 1, 6.0, /*inward=*/true));
    room->texture = cornerTexture(1, 2048, 6.0, 150.0);
  }
  if (scene.wall_size > 0.0) {
    wall = std::make_shared<render::Mesh>(
        render::makeQuad(scene.wall_size, scene.wall_size, 7, scene.wall_size));
    wall->texture = cornerTexture(7, 2048, scene.wall_size, 150.0);
  }
  const core::SE3 room_pose(core::Mat3::Identity(), Vec3(0, 0, 1.5));
  auto draw = [&](const core::SE3& T_wc, bool current, RenderedFrame& f) {
    std::vector<render::MeshInstance> instances;
    if (room) instances.push_back({room, room_pose, 1});
    if (wall) instances.push_back({wall, scene.wall_pose, 2});
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      const SceneBox& b = scene.boxes[k];
      instances.push_back(
          {boxes[k], current ? b.pose_cur : b.pose_prev, static_cast<std::uint16_t>(10 + k)});
    }
    // Light from behind the camera, so that the faces it sees are lit and keep their texture
    // contrast (the default top light leaves vertical faces at the ambient level).
    render::RenderOptions ro;
    ro.light_direction = Vec3(-1.0, -0.3, 0.8);
    ro.ambient = 0.5;
    ro.diffuse = 0.5;
    const render::RenderOutput o = r.render(instances, T_wc, p.K, ro);
    f.bgr = o.rgb;
    f.depth = o.depth;
    f.surface = o.surface;
    f.T_world_camera = T_wc;
  };
  draw(scene.camera_prev, false, p.prev);
  draw(scene.camera_cur, true, p.cur);
  return p;
}

core::SE3 moveBox(const core::SE3& pose, const core::Vec3& translation, double yaw_deg) {
  const Eigen::AngleAxisd yaw(yaw_deg * M_PI / 180.0, core::Vec3::UnitZ());
  const core::SE3 rot(yaw.toRotationMatrix(), core::Vec3::Zero());
  core::SE3 out = rot * core::SE3(pose.rotation(), core::Vec3::Zero());
  out.translation() = pose.translation() + translation;
  return out;
}

MultibodyScene twoBoxScene() {
  using core::Vec3;
  MultibodyScene s;
  // Room floor at z = 0 (the room box spans z 0..3), x in [-3, 3], y in [-2.5, 2.5].
  SceneBox a;
  a.size = Vec3(0.8, 0.8, 0.8);
  a.pose_prev =
      core::SE3(Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix(), Vec3(1.2, -0.7, 0.4));
  a.pose_cur = a.pose_prev;
  SceneBox b;
  b.size = Vec3(0.7, 0.9, 0.7);
  b.pose_prev =
      core::SE3(Eigen::AngleAxisd(-0.4, Vec3::UnitZ()).toRotationMatrix(), Vec3(1.6, 0.8, 0.35));
  b.pose_cur = b.pose_prev;
  s.boxes = {a, b};
  s.camera_prev = render::lookAt(Vec3(-1.0, 0.0, 1.5), Vec3(2.0, 0.0, 0.4), Vec3::UnitZ());
  s.camera_cur = s.camera_prev;
  return s;
}

}  // namespace tessera::testing
