// Geometry of the renderer's output: metric depth, coverage, pixel conventions, ids, occlusion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "slam/core/error.h"
#include "slam/render/look_at.h"
#include "slam/render/mesh_builders.h"
#include "slam/render/renderer.h"

namespace tessera::render {
namespace {

using core::SE3;
using core::Vec3;

// Rotation about a unit axis by an angle in radians.
core::Mat3 rotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Analytic image of a rectangle (a makeQuad of size_x by size_y at pose T_camera_quad): for each
// pixel, whether the ray through its centre hits the rectangle and at which camera z.
struct PlaneTruth {
  cv::Mat inside;  // CV_8U, 1 where the pixel-centre ray hits the rectangle
  cv::Mat z;       // CV_64F, z of the ray's intersection with the (infinite) plane
};

PlaneTruth analyticQuad(const core::Intrinsics& K, const SE3& T_camera_quad, double size_x,
                        double size_y) {
  PlaneTruth t{cv::Mat(K.height, K.width, CV_8U, cv::Scalar(0)),
               cv::Mat(K.height, K.width, CV_64F, cv::Scalar(0))};
  const Vec3 c = T_camera_quad.translation();
  const Vec3 ax = T_camera_quad.rotation().col(0), ay = T_camera_quad.rotation().col(1);
  const Vec3 n = T_camera_quad.rotation().col(2);
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Vec3 ray = K.backProject(u, v, 1.0);  // z = 1, so the ray parameter is z
      const double denom = n.dot(ray);
      if (std::abs(denom) < 1e-12) continue;
      const double z = n.dot(c) / denom;
      if (z <= 0) continue;
      const Vec3 local = z * ray - c;
      t.z.at<double>(v, u) = z;
      t.inside.at<uchar>(v, u) =
          std::abs(local.dot(ax)) < size_x / 2 && std::abs(local.dot(ay)) < size_y / 2;
    }
  }
  return t;
}

// True if some 8-neighbour of (u, v) has a different expected coverage: only such boundary
// pixels may legitimately differ (the rasteriser's tie rule and float rounding decide them).
bool isBoundary(const cv::Mat& inside, int u, int v) {
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const int uu = u + du, vv = v + dv;
      if (uu < 0 || vv < 0 || uu >= inside.cols || vv >= inside.rows) return true;
      if (inside.at<uchar>(vv, uu) != inside.at<uchar>(v, u)) return true;
    }
  }
  return false;
}

struct PlaneCheck {
  int covered = 0;
  int mismatched = 0;
  int interior_mismatched = 0;
  double max_depth_error = 0;
  double max_z = 0;
};

PlaneCheck checkQuad(const RenderOutput& out, const PlaneTruth& truth, std::uint16_t instance,
                     std::uint16_t surface) {
  PlaneCheck r;
  for (int v = 0; v < out.depth.rows; ++v) {
    for (int u = 0; u < out.depth.cols; ++u) {
      const float d = out.depth.at<float>(v, u);
      const bool drawn = d > 0.f;
      const bool expected = truth.inside.at<uchar>(v, u) != 0;
      r.covered += drawn;
      if (drawn != expected) {
        ++r.mismatched;
        if (!isBoundary(truth.inside, u, v)) ++r.interior_mismatched;
      }
      if (drawn) {
        EXPECT_EQ(out.instance.at<std::uint16_t>(v, u), instance);
        EXPECT_EQ(out.surface.at<std::uint16_t>(v, u), surface);
        const double z = truth.z.at<double>(v, u);
        r.max_depth_error = std::max(r.max_depth_error, std::abs(d - z));
        r.max_z = std::max(r.max_z, z);
      } else {
        EXPECT_EQ(out.instance.at<std::uint16_t>(v, u), 0);
        EXPECT_EQ(out.surface.at<std::uint16_t>(v, u), 0);
        EXPECT_EQ(out.rgb.at<cv::Vec3b>(v, u), cv::Vec3b(0, 0, 0));
      }
    }
  }
  return r;
}

MeshInstance instanceOf(Mesh mesh, const SE3& pose, std::uint16_t id) {
  return MeshInstance{std::make_shared<const Mesh>(std::move(mesh)), pose, id};
}

TEST(RendererGeometry, FrontoParallelPlaneDepthIsExactAndCoverageMatches) {
  Renderer renderer;
  const core::Intrinsics K{525.0, 500.0, 310.3, 245.7, 640, 480};
  const double sx = 1.0, sy = 0.75;  // inside the image at every distance: edges are tested
  for (double distance : {1.0, 2.5, 5.0}) {
    // Off-axis and camera rotated: the pose conventions matter, not only the intrinsics.
    const SE3 T_world_camera(rotation(Vec3(0.2, 1, 0.1), 0.4), Vec3(0.3, -0.2, 1.0));
    const SE3 T_camera_quad(core::Mat3::Identity(), Vec3(0.1, -0.05, distance));
    const SE3 T_world_quad = T_world_camera * T_camera_quad;
    const RenderOutput out =
        renderer.render({instanceOf(makeQuad(sx, sy, 5), T_world_quad, 3)}, T_world_camera, K);
    ASSERT_EQ(out.depth.type(), CV_32F);
    ASSERT_EQ(out.depth.size(), cv::Size(640, 480));
    const PlaneCheck c = checkQuad(out, analyticQuad(K, T_camera_quad, sx, sy), 3, 5);
    EXPECT_GT(c.covered, 1000);
    EXPECT_EQ(c.interior_mismatched, 0);
    EXPECT_LT(c.max_depth_error, 1e-4) << "at " << distance << " m";
    std::printf(
        "[ metric   ] fronto-parallel plane at %.1f m: max |depth error| %.3g m, "
        "%d boundary pixels differ of %d\n",
        distance, c.max_depth_error, c.mismatched, c.covered);
  }
}

TEST(RendererGeometry, TiltedPlaneDepthIsExact) {
  Renderer renderer;
  const core::Intrinsics K{535.4, 539.2, 320.1, 247.6, 640, 480};  // tum-fr3
  // A 6 m x 6 m floor-like plane seen obliquely, spanning about 1 m to 5+ m of depth.
  const double s = 6.0;
  const SE3 T_camera_quad(rotation(Vec3(1, 0.15, 0), -1.1), Vec3(0.2, 0.9, 3.4));
  const RenderOutput out =
      renderer.render({instanceOf(makeQuad(s, s, 9), T_camera_quad, 2)}, SE3::identity(), K);
  const PlaneTruth truth = analyticQuad(K, T_camera_quad, s, s);
  const PlaneCheck c = checkQuad(out, truth, 2, 9);
  EXPECT_GT(c.covered, 50000);
  EXPECT_EQ(c.interior_mismatched, 0);
  EXPECT_GT(c.max_z, 5.0);
  EXPECT_LT(c.max_depth_error, 1e-4);
  std::printf(
      "[ metric   ] tilted plane (z up to %.2f m): max |depth error| %.3g m, "
      "%d boundary pixels differ of %d\n",
      c.max_z, c.max_depth_error, c.mismatched, c.covered);
}

// A quad smaller than a pixel, centred on a back-projected point, must light exactly the pixel
// Intrinsics::project rounds it to: catches half-pixel offsets, a y flip, swapped fx/fy or a
// principal point taken from the image centre.
TEST(RendererGeometry, TinyQuadLandsOnTheProjectedPixel) {
  Renderer renderer;
  const core::Intrinsics K{600.0, 450.0, 171.3, 88.8, 400, 300};
  const SE3 T_world_camera(rotation(Vec3(-0.3, 0.5, 1), 0.7), Vec3(1, 2, 0.5));
  const double offsets[3] = {-0.35, 0.0, 0.35};
  std::vector<MeshInstance> instances;
  std::vector<Eigen::Vector2d> expected_pixel;
  std::uint16_t id = 1;
  for (int gy = 0; gy < 5; ++gy) {
    for (int gx = 0; gx < 6; ++gx) {
      const double u = 15 + 70 * gx + offsets[(gx + gy) % 3];
      const double v = 10 + 65 * gy + offsets[(gx + 2 * gy) % 3];
      const double z = 0.7 + 0.9 * ((gx + gy) % 5);
      const Vec3 p_cam = K.backProject(u, v, z);
      ASSERT_NEAR(K.project(p_cam).x(), u, 1e-9);
      // Half extent 0.4 px: covers the nearest pixel centre (<= 0.35 px away) and no other.
      Mesh quad = makeQuad(0.8 * z / K.fx, 0.8 * z / K.fy, id);
      const SE3 T_world_quad = T_world_camera * SE3(core::Mat3::Identity(), p_cam);
      instances.push_back(instanceOf(std::move(quad), T_world_quad, id));
      expected_pixel.emplace_back(std::round(u), std::round(v));
      ++id;
    }
  }
  const RenderOutput out = renderer.render(instances, T_world_camera, K);
  for (std::size_t k = 0; k < instances.size(); ++k) {
    const std::uint16_t want = instances[k].instance_id;
    const cv::Mat hits = out.instance == want;
    ASSERT_EQ(cv::countNonZero(hits), 1) << "instance " << want;
    std::vector<cv::Point> where;
    cv::findNonZero(hits, where);
    EXPECT_EQ(where[0].x, expected_pixel[k].x()) << "instance " << want;
    EXPECT_EQ(where[0].y, expected_pixel[k].y()) << "instance " << want;
  }
}

TEST(RendererGeometry, BoxSeenHeadOnShowsOnlyItsFrontFace) {
  Renderer renderer;
  const core::Intrinsics K;
  const auto box = std::make_shared<const Mesh>(makeBox(Vec3(1.0, 0.8, 0.6), 10));
  const SE3 T_world_camera = lookAt(Vec3(4, 0, 0), Vec3::Zero(), Vec3::UnitZ());
  const RenderOutput out = renderer.render({{box, SE3::identity(), 7}}, T_world_camera, K);
  const int covered = cv::countNonZero(out.instance);
  EXPECT_EQ(cv::countNonZero(out.instance == 7), covered);
  EXPECT_EQ(cv::countNonZero(out.surface == 10), covered);  // +x face only
  // The +x face (0.8 m x 0.6 m at 3.5 m) spans 120 x 90 pixels.
  EXPECT_NEAR(covered, 120 * 90, 2 * (120 + 90));
  // Its depth is the constant 3.5 m.
  double min_d, max_d;
  cv::minMaxLoc(out.depth, &min_d, &max_d, nullptr, nullptr, out.instance != 0);
  EXPECT_NEAR(min_d, 3.5, 1e-5);
  EXPECT_NEAR(max_d, 3.5, 1e-5);
}

TEST(RendererGeometry, BoxSeenFromACornerShowsThreeFaces) {
  Renderer renderer;
  const core::Intrinsics K;
  const auto box = std::make_shared<const Mesh>(makeBox(Vec3(1.0, 0.8, 0.6), 10));
  const SE3 T_world_box(rotation(Vec3::UnitZ(), 0.0), Vec3(0.5, -0.3, 0.2));
  const SE3 T_world_camera =
      lookAt(T_world_box * Vec3(2.6, 2.2, 1.9), T_world_box.translation(), Vec3::UnitZ());
  const RenderOutput out = renderer.render({{box, T_world_box, 4}}, T_world_camera, K);
  const int covered = cv::countNonZero(out.instance);
  EXPECT_EQ(cv::countNonZero(out.instance == 4), covered);
  const int px = cv::countNonZero(out.surface == 10);  // +x
  const int py = cv::countNonZero(out.surface == 12);  // +y
  const int pz = cv::countNonZero(out.surface == 14);  // +z
  EXPECT_GT(px, 2000);
  EXPECT_GT(py, 2000);
  EXPECT_GT(pz, 2000);
  // A hidden face (-x, -y, -z) may only win a pixel whose centre lies on the silhouette, where it
  // meets a visible face edge-on (the rasteriser's tie rule decides those).
  int hidden = 0;
  for (int v = 1; v + 1 < out.surface.rows; ++v) {
    for (int u = 1; u + 1 < out.surface.cols; ++u) {
      const int sid = out.surface.at<std::uint16_t>(v, u);
      if (sid == 0 || sid == 10 || sid == 12 || sid == 14) continue;
      ++hidden;
      const cv::Mat around = out.instance(cv::Rect(u - 1, v - 1, 3, 3));
      EXPECT_LT(cv::countNonZero(around), 9) << "hidden face " << sid << " inside the silhouette";
    }
  }
  EXPECT_EQ(px + py + pz + hidden, covered);
  EXPECT_LE(hidden, 4);
}

TEST(RendererGeometry, NearerObjectWinsInEveryBuffer) {
  Renderer renderer;
  const core::Intrinsics K{500, 500, 159.5, 119.5, 320, 240};
  Mesh near_quad = makeQuad(0.6, 0.6, 1);
  near_quad.base_color_bgr = cv::Vec3b(0, 0, 255);
  Mesh far_quad = makeQuad(3.0, 3.0, 2);
  far_quad.base_color_bgr = cv::Vec3b(255, 0, 0);
  const MeshInstance a = instanceOf(near_quad, SE3(core::Mat3::Identity(), Vec3(0, 0, 2)), 11);
  const MeshInstance b = instanceOf(far_quad, SE3(core::Mat3::Identity(), Vec3(0, 0, 3)), 22);
  RenderOptions options;
  options.light_in_camera_frame = true;
  options.light_direction = Vec3(0, 0, -1);  // head-on: colour = albedo
  const RenderOutput ab = renderer.render({a, b}, SE3::identity(), K, options);
  const RenderOutput ba = renderer.render({b, a}, SE3::identity(), K, options);
  // Draw order does not matter when depths differ.
  for (const auto& [x, y] :
       {std::pair(ab.rgb, ba.rgb), std::pair(ab.depth, ba.depth),
        std::pair(ab.instance, ba.instance), std::pair(ab.surface, ba.surface)}) {
    EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0.0);
  }
  // Centre: near quad (0.6 m at 2 m = 150 px wide). Between: far quad. Corner: nothing.
  EXPECT_EQ(ab.instance.at<std::uint16_t>(120, 160), 11);
  EXPECT_EQ(ab.surface.at<std::uint16_t>(120, 160), 1);
  EXPECT_NEAR(ab.depth.at<float>(120, 160), 2.0f, 1e-6);
  EXPECT_EQ(ab.rgb.at<cv::Vec3b>(120, 160), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(ab.instance.at<std::uint16_t>(120, 20), 22);
  EXPECT_EQ(ab.surface.at<std::uint16_t>(120, 20), 2);
  EXPECT_NEAR(ab.depth.at<float>(120, 20), 3.0f, 1e-6);
  EXPECT_EQ(ab.rgb.at<cv::Vec3b>(120, 20), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(cv::countNonZero(ab.instance == 11), 150 * 150);
}

TEST(RendererGeometry, ClippingPlanesCutGeometry) {
  Renderer renderer;
  const core::Intrinsics K{300, 300, 79.5, 59.5, 160, 120};
  RenderOptions options;
  options.near_m = 0.5;
  options.far_m = 4.0;
  const auto quad = std::make_shared<const Mesh>(makeQuad(1, 1, 1));
  const auto at = [&](double z) {
    return renderer.render({{quad, SE3(core::Mat3::Identity(), Vec3(0, 0, z)), 1}}, SE3::identity(),
                           K, options);
  };
  EXPECT_EQ(cv::countNonZero(at(0.3).instance), 0);
  EXPECT_GT(cv::countNonZero(at(1.0).instance), 0);
  EXPECT_EQ(cv::countNonZero(at(4.5).instance), 0);
}

}  // namespace
}  // namespace tessera::render
