// Colour, textures, determinism, buffer reuse, the mesh cache and input validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "slam/core/error.h"
#include "slam/render/look_at.h"
#include "slam/render/mesh_builders.h"
#include "slam/render/renderer.h"

namespace tessera::render {
namespace {

using core::SE3;
using core::Vec3;

const core::Intrinsics kSmall{300, 280, 79.5, 61.5, 160, 120};

SE3 ahead(double z) { return SE3(core::Mat3::Identity(), Vec3(0, 0, z)); }

std::shared_ptr<const Mesh> shared(Mesh m) { return std::make_shared<const Mesh>(std::move(m)); }

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

bool identical(const RenderOutput& a, const RenderOutput& b) {
  return identical(a.rgb, b.rgb) && identical(a.depth, b.depth) &&
         identical(a.instance, b.instance) && identical(a.surface, b.surface);
}

// Expected 8-bit value of albedo * (ambient + diffuse * max(0, cos)).
double lambert(int albedo, double ambient, double diffuse, double cos_angle) {
  return std::min(255.0, albedo * (ambient + diffuse * std::max(0.0, cos_angle)));
}

TEST(RendererShading, UntexturedFaceFollowsLambertPlusAmbient) {
  Renderer renderer;
  Mesh quad = makeQuad(1.0, 1.0, 1);
  quad.base_color_bgr = cv::Vec3b(40, 120, 200);
  const auto mesh = shared(quad);
  RenderOptions options;
  options.ambient = 0.2;
  options.diffuse = 0.7;
  // The quad's normal +z points away from the camera, which sees its back: two-sided lighting
  // shades the visible side, whose normal is camera -z.
  for (double angle_deg : {0.0, 30.0, 60.0, 89.0, 120.0, 180.0}) {
    const double a = angle_deg * M_PI / 180.0;
    // World light direction, with a camera that is rotated in the world: the light must be
    // transformed into the camera frame correctly.
    const SE3 T_world_camera(Eigen::AngleAxisd(0.8, Vec3(1, 2, 3).normalized()).matrix(),
                             Vec3(0.5, 0.1, -2));
    const Vec3 light_cam(std::sin(a), 0.0, -std::cos(a));
    options.light_direction = T_world_camera.rotation() * light_cam;
    const RenderOutput out =
        renderer.render({{mesh, T_world_camera * ahead(2.0), 1}}, T_world_camera, kSmall, options);
    const cv::Vec3b px = out.rgb.at<cv::Vec3b>(60, 80);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(px[c], lambert(quad.base_color_bgr[c], 0.2, 0.7, std::cos(a)), 1.0)
          << "channel " << c << " at " << angle_deg << " deg";
    }
    // Flat face: every covered pixel has the same colour.
    const cv::Mat mask = out.instance != 0;
    cv::Mat channels[3];
    cv::split(out.rgb, channels);
    for (int c = 0; c < 3; ++c) {
      double lo, hi;
      cv::minMaxLoc(channels[c], &lo, &hi, nullptr, nullptr, mask);
      EXPECT_EQ(lo, hi);
    }
  }
}

TEST(RendererShading, LightCanBeCarriedByTheCameraAndFrontOrBackFacesShadeAlike) {
  Renderer renderer;
  Mesh quad = makeQuad(1.0, 1.0, 1);
  quad.base_color_bgr = cv::Vec3b(250, 10, 100);
  const auto mesh = shared(quad);
  RenderOptions options;
  options.light_in_camera_frame = true;
  options.light_direction = Vec3(0, 0, -1);  // towards the camera: head-on light
  const SE3 front_facing(Eigen::AngleAxisd(M_PI, Vec3::UnitY()).matrix(), Vec3(0, 0, 2));
  const RenderOutput front =
      renderer.render({{mesh, front_facing, 1}}, SE3::identity(), kSmall, options);
  const RenderOutput back =
      renderer.render({{mesh, ahead(2), 1}}, SE3::identity(), kSmall, options);
  // ambient + diffuse = 1 by default: head-on light shows the albedo itself.
  EXPECT_EQ(front.rgb.at<cv::Vec3b>(60, 80), quad.base_color_bgr);
  EXPECT_EQ(back.rgb.at<cv::Vec3b>(60, 80), quad.base_color_bgr);
}

TEST(RendererShading, FaceNormalsOptionOnlyChangesCurvedMeshes) {
  Renderer renderer;
  const auto box = shared(makeBox(Vec3(0.5, 0.4, 0.3), 1));
  const auto ball = shared(makeEllipsoid(Vec3(0.3, 0.3, 0.3), 12, 6));
  const SE3 T_world_camera = lookAt(Vec3(1.5, 1.2, 1.0), Vec3::Zero(), Vec3::UnitZ());
  RenderOptions smooth, flat;
  flat.face_normals = true;
  EXPECT_TRUE(identical(renderer.render({{box, SE3(), 1}}, T_world_camera, kSmall, smooth),
                        renderer.render({{box, SE3(), 1}}, T_world_camera, kSmall, flat)));
  const RenderOutput s = renderer.render({{ball, SE3(), 1}}, T_world_camera, kSmall, smooth);
  const RenderOutput f = renderer.render({{ball, SE3(), 1}}, T_world_camera, kSmall, flat);
  EXPECT_TRUE(identical(s.depth, f.depth));
  EXPECT_FALSE(identical(s.rgb, f.rgb));
  EXPECT_EQ(cv::countNonZero(s.surface), 0);  // non-planar: surface id 0 everywhere
  EXPECT_GT(cv::countNonZero(s.instance), 1000);
}

// A 2 x 1 texture (pure blue texel, pure red texel) on a quad that repeats it twice: bilinear
// filtering with wrap-around makes each channel a triangle wave along u, which fixes the
// sampling position (texel centres), the repeat mode and the BGR channel order at once.
TEST(RendererShading, TextureIsSampledBilinearlyWithRepeatInBgrOrder) {
  Renderer renderer;
  Mesh quad = makeQuad(2.0, 1.0, 1, 1.0);  // u in [0, 2]: two repeats
  quad.texture = cv::Mat(1, 2, CV_8UC3);
  quad.texture.at<cv::Vec3b>(0, 0) = cv::Vec3b(255, 0, 0);  // blue
  quad.texture.at<cv::Vec3b>(0, 1) = cv::Vec3b(0, 0, 255);  // red
  const core::Intrinsics K{200, 200, 159.5, 59.5, 320, 120};
  RenderOptions options;
  options.ambient = 1.0;  // unlit: colour = texture
  options.diffuse = 0.0;
  // Seen from +z so the texture is unmirrored: camera at z = +2 looking down -z, image x = +x.
  const SE3 T_world_camera(Eigen::AngleAxisd(M_PI, Vec3::UnitX()).matrix(), Vec3(0, 0, 2));
  const RenderOutput out = renderer.render({{shared(quad), SE3(), 1}}, T_world_camera, K, options);
  int checked = 0;
  const int v = 59;
  for (int u = 0; u < K.width; ++u) {
    if (out.instance.at<std::uint16_t>(v, u) == 0) continue;
    const double x = (u - K.cx) * 2.0 / K.fx;  // world x of the pixel-centre ray on the quad
    const double tex_u = (x + 1.0) / 1.0;      // metres from the left edge / texture size
    const double s = tex_u * 2.0 - 0.5;        // texel space, centres at integers
    const double f = s - std::floor(s);
    const bool even = static_cast<long>(std::floor(s)) % 2 == 0;
    const double red_weight = even ? f : 1.0 - f;  // texel 1 is red
    const cv::Vec3b px = out.rgb.at<cv::Vec3b>(v, u);
    EXPECT_NEAR(px[2], 255.0 * red_weight, 2.0) << "u " << u;
    EXPECT_NEAR(px[0], 255.0 * (1.0 - red_weight), 2.0) << "u " << u;
    EXPECT_EQ(px[1], 0) << "u " << u;
    ++checked;
  }
  EXPECT_EQ(checked, 200);  // 2 m at 2 m with fx = 200
}

// A busy scene (room, boxes, capsule, shared and textured meshes) for the determinism checks.
std::vector<MeshInstance> busyScene() {
  cv::Mat checker(64, 64, CV_8UC3);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      checker.at<cv::Vec3b>(y, x) =
          ((x / 8 + y / 8) % 2) ? cv::Vec3b(30, 90, 200) : cv::Vec3b(220, 210, 40 + 2 * x);
    }
  }
  Mesh room = makeBox(Vec3(6, 5, 3), 1, 0.5, true);
  room.texture = checker;
  Mesh box = makeBox(Vec3(0.6, 0.4, 0.5), 20, 0.3);
  box.texture = checker;
  const auto box_mesh = shared(box);
  Mesh person = makeCapsule(0.22, 1.7);
  person.base_color_bgr = cv::Vec3b(60, 80, 150);
  return {{shared(room), SE3(core::Mat3::Identity(), Vec3(0, 0, 1.5)), 1},
          {box_mesh, SE3(Eigen::AngleAxisd(0.3, Vec3::UnitZ()).matrix(), Vec3(1, 0.5, 0.25)), 2},
          {box_mesh, SE3(Eigen::AngleAxisd(-0.7, Vec3::UnitZ()).matrix(), Vec3(1.2, -1, 0.25)), 3},
          {shared(person), SE3(core::Mat3::Identity(), Vec3(0.3, 0.2, 0.85)), 4}};
}

TEST(RendererDeterminism, RepeatedRendersAreBitIdenticalAcrossSizesAndRenderers) {
  const auto scene = busyScene();
  const SE3 T_world_camera = lookAt(Vec3(-2.5, -1.5, 1.4), Vec3(1, 0, 0.6), Vec3::UnitZ());
  const core::Intrinsics vga;
  Renderer renderer;
  const RenderOutput first = renderer.render(scene, T_world_camera, vga);
  EXPECT_GT(cv::countNonZero(first.instance == 1), 1000);
  for (std::uint16_t id = 2; id <= 4; ++id) EXPECT_GT(cv::countNonZero(first.instance == id), 200);
  EXPECT_EQ(cv::countNonZero(first.depth == 0.f), 0);  // inside a closed room
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(identical(first, renderer.render(scene, T_world_camera, vga)));
  }
  // Another size in between reallocates the target; coming back must give the same bits.
  const RenderOutput qvga = renderer.render(scene, T_world_camera, vga.scaled(0.5));
  EXPECT_EQ(qvga.rgb.size(), cv::Size(320, 240));
  EXPECT_TRUE(identical(first, renderer.render(scene, T_world_camera, vga)));
  // A second, independent context gives the same bits too.
  Renderer other;
  EXPECT_TRUE(identical(first, other.render(scene, T_world_camera, vga)));
  // renderInto reuses the buffers and still writes the same bits.
  RenderOutput reused = other.render(scene, T_world_camera, vga.scaled(0.5));
  other.renderInto(scene, T_world_camera, vga, RenderOptions{}, reused);
  EXPECT_TRUE(identical(first, reused));
}

TEST(RendererCache, UploadsEachMeshOnceAndForgetsDestroyedOnes) {
  Renderer renderer;
  auto mesh = shared(makeQuad(1, 1, 1));
  std::vector<MeshInstance> scene = {{mesh, ahead(2), 1}, {mesh, ahead(3), 2}};
  renderer.render(scene, SE3(), kSmall);
  EXPECT_EQ(renderer.cachedMeshCount(), 1u);
  scene.clear();
  mesh.reset();
  renderer.render(scene, SE3(), kSmall);
  EXPECT_EQ(renderer.cachedMeshCount(), 0u);

  // A new mesh (the allocator may well reuse the old address) must be drawn with its own data.
  RenderOptions head_on;
  head_on.light_in_camera_frame = true;
  head_on.light_direction = Vec3(0, 0, -1);
  for (const cv::Vec3b& colour : {cv::Vec3b(10, 20, 30), cv::Vec3b(200, 100, 0)}) {
    Mesh m = makeQuad(1, 1, 1);
    m.base_color_bgr = colour;
    const RenderOutput out = renderer.render({{shared(m), ahead(2), 1}}, SE3(), kSmall, head_on);
    EXPECT_EQ(out.rgb.at<cv::Vec3b>(60, 80), colour);
  }
  renderer.clearCache();
  EXPECT_EQ(renderer.cachedMeshCount(), 0u);
}

TEST(RendererOutput, EmptySceneIsZeroEverywhere) {
  Renderer renderer;
  const RenderOutput out = renderer.render({}, SE3(), kSmall);
  EXPECT_EQ(out.rgb.type(), CV_8UC3);
  EXPECT_EQ(out.depth.type(), CV_32F);
  EXPECT_EQ(out.instance.type(), CV_16U);
  EXPECT_EQ(out.surface.type(), CV_16U);
  EXPECT_EQ(cv::countNonZero(out.rgb.reshape(1)), 0);
  EXPECT_EQ(cv::countNonZero(out.depth), 0);
  EXPECT_EQ(cv::countNonZero(out.instance), 0);
  EXPECT_EQ(cv::countNonZero(out.surface), 0);
  EXPECT_FALSE(renderer.description().empty());
}

TEST(RendererValidation, BadInputThrowsParameterError) {
  Renderer renderer;
  const auto quad = shared(makeQuad(1, 1, 1));
  const std::vector<MeshInstance> ok = {{quad, ahead(2), 1}};
  EXPECT_THROW(renderer.render({{nullptr, ahead(2), 1}}, SE3(), kSmall), core::ParameterError);
  RenderOptions bad;
  bad.near_m = 0.0;
  EXPECT_THROW(renderer.render(ok, SE3(), kSmall, bad), core::ParameterError);
  bad = RenderOptions{};
  bad.far_m = bad.near_m;
  EXPECT_THROW(renderer.render(ok, SE3(), kSmall, bad), core::ParameterError);
  bad = RenderOptions{};
  bad.light_direction = Vec3::Zero();
  EXPECT_THROW(renderer.render(ok, SE3(), kSmall, bad), core::ParameterError);
  core::Intrinsics K = kSmall;
  K.fx = 0;
  EXPECT_THROW(renderer.render(ok, SE3(), K), core::ParameterError);
  K = kSmall;
  K.width = 20000;
  EXPECT_THROW(renderer.render(ok, SE3(), K), core::ParameterError);
  SE3 nan_pose;
  nan_pose.translation().x() = std::nan("");
  EXPECT_THROW(renderer.render(ok, nan_pose, kSmall), core::ParameterError);
  EXPECT_THROW(renderer.render({{quad, nan_pose, 1}}, SE3(), kSmall), core::ParameterError);
  Mesh broken = makeQuad(1, 1, 1);
  broken.triangles[0][2] = 4;
  EXPECT_THROW(renderer.render({{shared(broken), ahead(2), 1}}, SE3(), kSmall),
               core::ParameterError);
  // The renderer stays usable after a rejected call.
  EXPECT_GT(cv::countNonZero(renderer.render(ok, SE3(), kSmall).instance), 0);
}

}  // namespace
}  // namespace tessera::render
