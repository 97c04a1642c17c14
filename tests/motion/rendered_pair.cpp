#include "tests/motion/rendered_pair.h"

#include <opencv2/imgproc.hpp>
#include <random>

#include "slam/render/mesh_builders.h"

namespace tessera::testing {

namespace {

// A texture with corners at many scales (large enough that it never repeats on a wall: repeats
// make correct-looking wrong matches): blurred noise plus random rectangles and lines.
cv::Mat makeTexture(unsigned seed, int size = 2048) {
  std::mt19937 rng(seed);
  cv::Mat noise(size, size, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(40), cv::Scalar::all(215));
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  std::uniform_int_distribution<int> pos(0, size - 1), len(5, 60), col(0, 255);
  for (int k = 0; k < 2000; ++k) {
    const cv::Point a(pos(rng), pos(rng));
    cv::rectangle(noise, cv::Rect(a.x, a.y, len(rng), len(rng)), cv::Scalar(col(rng), col(rng), col(rng)),
                  k % 3 == 0 ? -1 : 2);
  }
  return noise;
}

}  // namespace

RenderedPair renderPair(render::Renderer& r, const core::SE3& motion, const core::SE3& box_motion,
                        int width, int height) {
  using core::Vec3;
  auto room = std::make_shared<render::Mesh>(render::makeBox(Vec3(6, 5, 3), 1, 6.0, /*inward=*/true));
  room->texture = makeTexture(1);
  auto box = std::make_shared<render::Mesh>(render::makeBox(Vec3(0.8, 0.8, 0.8), 11, 0.8));
  box->texture = makeTexture(2);
  const core::SE3 room_pose(core::Mat3::Identity(), Vec3(0, 0, 1.5));
  const core::SE3 box_pose(core::Mat3::Identity(), Vec3(2.0, 0.3, 0.4));

  // Camera at 1.2 m looking along +x (z forward, y down in the camera frame).
  core::Mat3 R;
  R.col(2) = Vec3(1, 0, 0);
  R.col(1) = Vec3(0, 0, -1);
  R.col(0) = R.col(1).cross(R.col(2));
  const core::SE3 cam(R, Vec3(-1.0, 0.2, 1.2));

  RenderedPair p;
  p.K = core::Intrinsics::preset("tum-ros-default").scaled(width / 640.0);
  p.K.height = height;
  auto draw = [&](const core::SE3& T_wc, const core::SE3& box_w, RenderedFrame& f) {
    const std::vector<render::MeshInstance> scene{{room, room_pose, 1}, {box, box_w, 2}};
    const render::RenderOutput o = r.render(scene, T_wc, p.K);
    f.bgr = o.rgb;
    f.depth = o.depth;
    f.surface = o.surface;
    f.T_world_camera = T_wc;
  };
  draw(cam, box_pose, p.prev);
  draw(cam * motion, box_motion * box_pose, p.cur);
  return p;
}

}  // namespace tessera::testing
