#include "tests/track/track_scene.h"

#include <map>

#include "slam/render/look_at.h"

namespace tessera::testing {

MultibodyScene staticScene() {
  MultibodyScene s = twoBoxScene();
  s.camera_cur =
      s.camera_prev *
      core::SE3::exp((core::Vec6() << 0.015, -0.008, 0.012, 0.006, 0.012, -0.004).finished());
  return s;
}

render::Renderer& sharedRenderer() {
  static render::Renderer r;
  return r;
}

TrackCase makeTrackCase(render::Renderer& renderer, const MultibodyScene& scene,
                        const track::TrackOptions& o) {
  TrackCase c;
  c.pair = renderMultibody(renderer, scene);
  c.seg = segment::segmentFrame(c.pair.cur.bgr, c.pair.cur.depth, c.pair.K);
  c.prev = track::FramePyramid::build(c.pair.prev.bgr, c.pair.prev.depth, c.pair.K, o);
  c.cur = track::FramePyramid::build(c.pair.cur.bgr, c.pair.cur.depth, c.pair.K, o);
  std::vector<std::map<int, int>> votes(static_cast<size_t>(c.seg.numSegments()));
  int valid = 0, dynamic = 0;
  for (int v = 0; v < c.seg.segment_labels.rows; ++v) {
    for (int u = 0; u < c.seg.segment_labels.cols; ++u) {
      const int body = MultibodyPair::bodyOfSurface(c.pair.cur.surface.at<uint16_t>(v, u));
      const float z = c.pair.cur.depth.at<float>(v, u);
      if (z > 0 && body >= 0) {
        ++valid;
        if (body > 0) ++dynamic;
      }
      const int l = c.seg.segment_labels.at<int>(v, u);
      if (l >= 0) ++votes[static_cast<size_t>(l)][body];
    }
  }
  c.dynamic_share = valid > 0 ? static_cast<double>(dynamic) / valid : 0.0;
  for (const auto& m : votes) {
    int best = -1, n = -1;
    for (const auto& [id, k] : m) {
      if (k > n) {
        best = id;
        n = k;
      }
    }
    c.gt_body.push_back(best);
  }
  return c;
}

track::TrackInput TrackCase::input() const {
  track::TrackInput in;
  in.prev = &prev;
  in.cur = &cur;
  in.segmentation = &seg;
  return in;
}

track::SegmentPriors TrackCase::priors(double dt, double dr, double sigma_t,
                                       double sigma_r_deg) const {
  track::SegmentPriors p;
  const int nb = 1 + static_cast<int>(pair.scene.boxes.size());
  const core::Vec6 noise =
      (core::Vec6() << dt, -dt, 0.5 * dt, dr * M_PI / 180, 0.0, -dr * M_PI / 180).finished();
  for (int b = 0; b < nb; ++b) {
    track::SegmentPriors::Body body;
    const core::SE3 truth = b == 0 ? pair.cameraMotion() : pair.egocentricMotion(b - 1);
    body.T = core::SE3::exp(noise) * truth;
    body.covariance.setZero();
    for (int i = 0; i < 3; ++i) {
      body.covariance(i, i) = sigma_t * sigma_t;
      body.covariance(i + 3, i + 3) = std::pow(sigma_r_deg * M_PI / 180, 2);
    }
    body.reliable = true;
    p.bodies.push_back(body);
  }
  for (size_t i = 0; i < seg.planes.size(); ++i) p.body_of_plane.push_back(gt_body[i]);
  // Stage 4's b_ij: 1 between planes of one body, 0 across bodies.
  for (const auto& e : seg.plane_graph.edges) {
    p.plane_edge_b.push_back(
        gt_body[static_cast<size_t>(e.a)] == gt_body[static_cast<size_t>(e.b)] ? 1.0 : 0.0);
  }
  return p;
}

double TrackCase::meanGamma(const track::TrackResult& r, int body) const {
  double s = 0, n = 0;
  for (int i = 0; i < seg.numSegments(); ++i) {
    if (gt_body[static_cast<size_t>(i)] != body) continue;
    const double px = seg.isPlane(i)
                          ? seg.planes[static_cast<size_t>(i)].pixels
                          : seg.superpixels[static_cast<size_t>(seg.superpixelIndex(i))].pixels;
    s += px * r.gamma[static_cast<size_t>(i)];
    n += px;
  }
  return n > 0 ? s / n : 0.0;
}

MultibodyScene bigBoxScene() {
  using core::Vec3;
  MultibodyScene s;
  SceneBox box;
  box.size = Vec3(0.9, 1.6, 1.3);
  box.pose_prev =
      core::SE3(Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix(), Vec3(0.9, 0.1, 0.65));
  box.pose_cur = moveBox(box.pose_prev, Vec3(0.01, 0.04, 0.0), 1.5);
  s.boxes = {box};
  s.camera_prev = render::lookAt(Vec3(-1.0, -0.2, 1.3), Vec3(2.0, 0.3, 0.6), Vec3::UnitZ());
  s.camera_cur =
      s.camera_prev *
      core::SE3::exp((core::Vec6() << 0.012, -0.004, 0.015, 0.002, -0.008, 0.003).finished());
  return s;
}

double translationError(const core::SE3& a, const core::SE3& b) {
  return (a.translation() - b.translation()).norm();
}

double rotationErrorDeg(const core::SE3& a, const core::SE3& b) {
  return core::logSO3(a.rotation().transpose() * b.rotation()).norm() * 180.0 / M_PI;
}

}  // namespace tessera::testing
