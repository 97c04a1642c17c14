#include <gtest/gtest.h>

#include <map>
#include <opencv2/core/utility.hpp>

#include "slam/motion/feature_matching.h"
#include "slam/motion/multimotion.h"
#include "slam/motion/plane_association.h"
#include "slam/motion/plane_features.h"
#include "slam/render/look_at.h"
#include "tests/motion/multibody_scene.h"

namespace tessera::motion {
namespace {

using core::SE3;
using core::Vec3;

render::Renderer& sharedRenderer() {
  static render::Renderer r;
  return r;
}

// Ground-truth body of every current plane: the majority body of the rendered surface ids
// under its mask.
std::vector<int> planeBodies(const segment::FrameSegmentation& s, const cv::Mat& surface) {
  std::vector<std::map<int, int>> votes(s.planes.size());
  for (int v = 0; v < surface.rows; ++v)
    for (int u = 0; u < surface.cols; ++u) {
      const int l = s.segment_labels.at<int>(v, u);
      if (s.isPlane(l))
        ++votes[l][testing::MultibodyPair::bodyOfSurface(surface.at<uint16_t>(v, u))];
    }
  std::vector<int> out;
  for (const auto& m : votes) {
    int best = -1, n = -1;
    for (const auto& [id, c] : m)
      if (c > n) best = id, n = c;
    out.push_back(best);
  }
  return out;
}

struct Pipeline {
  testing::MultibodyPair pair;
  segment::FrameSegmentation seg_prev, seg_cur;
  FrameFeatures f_prev, f_cur;
  std::vector<KeypointMatch> matches;
  PlaneAssociation association;
  std::vector<int> gt_body;

  explicit Pipeline(const testing::MultibodyScene& scene) {
    pair = testing::renderMultibody(sharedRenderer(), scene);
    seg_prev = segment::segmentFrame(pair.prev.bgr, pair.prev.depth, pair.K);
    seg_cur = segment::segmentFrame(pair.cur.bgr, pair.cur.depth, pair.K);
    const FeatureExtractor extractor;
    f_prev = extractor.extract(pair.prev.bgr, pair.prev.depth, pair.K, seg_prev);
    f_cur = extractor.extract(pair.cur.bgr, pair.cur.depth, pair.K, seg_cur);
    matches = matchFeatures(f_prev, f_cur);
    association = associatePlanes(seg_prev, seg_cur, pair.K);
    gt_body = planeBodies(seg_cur, pair.cur.surface);
  }
  MultimotionResult run(const MultimotionOptions& o = {}) const {
    return segmentMultimotion(seg_prev, seg_cur, f_prev, f_cur, matches, association, o);
  }
};

double angleDeg(const SE3& a, const SE3& b) {
  return core::logSO3(a.rotation().transpose() * b.rotation()).norm() * 180.0 / M_PI;
}
double distance(const SE3& a, const SE3& b) { return (a.translation() - b.translation()).norm(); }

// Everything a failing expectation needs to be understood.
std::string describe(const Pipeline& p, const MultimotionResult& r) {
  std::string s = r.summary() + "\n";
  for (std::size_t i = 0; i < p.gt_body.size(); ++i) {
    s += "  plane " + std::to_string(i) + ": gt " + std::to_string(p.gt_body[i]) + ", " +
         std::to_string(p.seg_cur.planes[i].pixels) + " px, " + toString(r.planes[i].status) +
         ", " + std::to_string(r.planes[i].matches) + " matches, body " +
         std::to_string(r.body_of_plane[i]) + "\n";
  }
  for (const PlaneEdgeScore& e : r.edges) {
    s += "  edge " + std::to_string(e.a) + "-" + std::to_string(e.b) + " f " + std::to_string(e.f) +
         " b " + std::to_string(e.score) + "\n";
  }
  return s;
}

// Purity: every body's planes have one ground-truth body (`gt`: per plane).
void expectPureBodies(const Pipeline& p, const MultimotionResult& r, const std::vector<int>& gt) {
  for (const RigidBody& b : r.bodies) {
    const int g = gt[b.planes.front()];
    for (int i : b.planes) EXPECT_EQ(gt[i], g) << "plane " << i << "\n" << describe(p, r);
  }
}

// Completeness: all planes of ground-truth body g are in one body; returns it (or -1).
int expectCompleteBody(const Pipeline& p, const MultimotionResult& r, const std::vector<int>& gt,
                       int g) {
  int body = -1;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    if (gt[i] != g) continue;
    if (body < 0) body = r.body_of_plane[i];
    EXPECT_EQ(r.body_of_plane[i], body) << "ground-truth body " << g << " is split\n"
                                        << describe(p, r);
  }
  EXPECT_GE(body, 0) << "no plane of ground-truth body " << g;
  return body;
}

SE3 robotMotion(double forward, double yaw_deg) {
  // Camera frame: z forward, y down; the robot's yaw is a rotation about camera -y.
  return SE3(core::expSO3(Vec3(0, -yaw_deg * M_PI / 180.0, 0)), Vec3(0, 0, forward));
}

TEST(MultimotionRendered, TwoBoxesMovingDifferentlyWhileTheCameraMoves) {
  testing::MultibodyScene s = testing::twoBoxScene();
  s.camera_cur = s.camera_prev * robotMotion(0.02, 1.0);
  s.boxes[0].pose_cur = testing::moveBox(s.boxes[0].pose_prev, Vec3(0.03, 0.02, 0), 2.0);
  s.boxes[1].pose_cur = testing::moveBox(s.boxes[1].pose_prev, Vec3(-0.02, 0.0, 0), -1.0);
  const Pipeline p(s);
  ASSERT_GE(p.seg_cur.planes.size(), 6u);
  const MultimotionResult r = p.run();
  expectPureBodies(p, r, p.gt_body);
  const SE3 truth[3] = {p.pair.cameraMotion(), p.pair.egocentricMotion(0),
                        p.pair.egocentricMotion(1)};
  for (int g = 0; g < 3; ++g) {
    const int m = expectCompleteBody(p, r, p.gt_body, g);
    if (m < 0) continue;
    const RigidBody& b = r.bodies[m];
    EXPECT_TRUE(b.prior.reliable) << describe(p, r);
    EXPECT_GT(b.prior.inlier_ratio, 0.8);
    const double tol_t = g == 0 ? 0.01 : 0.02, tol_r = g == 0 ? 0.5 : 1.0;
    EXPECT_LT(distance(b.prior.T, truth[g]), tol_t) << "body of ground truth " << g;
    EXPECT_LT(angleDeg(b.prior.T, truth[g]), tol_r) << "body of ground truth " << g;
    // The bodies differ from each other far beyond these tolerances.
    for (int h = 0; h < 3; ++h) {
      if (h != g) {
        EXPECT_GT(distance(truth[g], truth[h]) + angleDeg(truth[g], truth[h]) / 50, 0.04);
      }
    }
  }
  EXPECT_EQ(r.bodies.size(), 3u) << describe(p, r);
}

TEST(MultimotionRendered, ABoxMovingOneCentimetreIsItsOwnBodyAndAStillBoxIsBackground) {
  testing::MultibodyScene s = testing::twoBoxScene();
  s.camera_cur = s.camera_prev * robotMotion(0.015, -0.5);
  s.boxes[0].pose_cur = testing::moveBox(s.boxes[0].pose_prev, Vec3(0.0, 0.01, 0), 0.0);
  const Pipeline p(s);
  const MultimotionResult r = p.run();
  // Box B stands still: it moves like the room, so it counts as room and should merge with it.
  std::vector<int> gt = p.gt_body;
  for (int& g : gt) g = g == 2 ? 0 : g;
  expectPureBodies(p, r, gt);
  const int room = expectCompleteBody(p, r, gt, 0);
  const int box = expectCompleteBody(p, r, gt, 1);
  EXPECT_NE(room, box);
  if (room >= 0 && box >= 0) {
    EXPECT_LT(distance(r.bodies[room].prior.T, p.pair.cameraMotion()), 0.01);
    EXPECT_LT(angleDeg(r.bodies[room].prior.T, p.pair.cameraMotion()), 0.5);
    EXPECT_LT(distance(r.bodies[box].prior.T, p.pair.egocentricMotion(0)), 0.02);
    EXPECT_LT(angleDeg(r.bodies[box].prior.T, p.pair.egocentricMotion(0)), 1.0);
  }
}

TEST(MultimotionRendered, EverythingStillIsOneBodyWithTheCameraMotion) {
  testing::MultibodyScene s = testing::twoBoxScene();
  s.camera_cur = s.camera_prev * robotMotion(0.03, 1.5);
  const Pipeline p(s);
  const MultimotionResult r = p.run();
  // All planes connected in E_p (every plane here: the boxes stand on the floor).
  ASSERT_EQ(r.bodies.size(), 1u) << describe(p, r);
  EXPECT_TRUE(r.bodies[0].prior.reliable);
  EXPECT_LT(distance(r.bodies[0].prior.T, p.pair.cameraMotion()), 0.01);
  EXPECT_LT(angleDeg(r.bodies[0].prior.T, p.pair.cameraMotion()), 0.5);
}

TEST(MultimotionRendered, ASinglePlaneInView) {
  testing::MultibodyScene s;
  s.room = false;
  s.wall_size = 4.0;
  s.wall_pose = SE3(core::expSO3(Vec3(0, M_PI / 2, 0)), Vec3(2.0, 0, 1.5));  // facing -x
  s.camera_prev = render::lookAt(Vec3(0.0, 0.0, 1.5), Vec3(2.0, 0.2, 1.4), Vec3::UnitZ());
  s.camera_cur = s.camera_prev * robotMotion(0.02, 1.0);
  const Pipeline p(s);
  ASSERT_EQ(p.seg_cur.planes.size(), 1u);
  const MultimotionResult r = p.run();
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_TRUE(r.edges.empty());
  EXPECT_TRUE(r.bodies[0].prior.reliable);
  EXPECT_LT(distance(r.bodies[0].prior.T, p.pair.cameraMotion()), 0.01);
  EXPECT_LT(angleDeg(r.bodies[0].prior.T, p.pair.cameraMotion()), 0.5);
}

TEST(MultimotionRendered, AnUntexturedBoxBridgesNothing) {
  // Box B is plain grey: its faces have (almost) no keypoints. Box A moves; B stands still.
  testing::MultibodyScene s = testing::twoBoxScene();
  s.boxes[1].textured = false;
  s.camera_cur = s.camera_prev * robotMotion(0.02, 0.5);
  s.boxes[0].pose_cur = testing::moveBox(s.boxes[0].pose_prev, Vec3(0.03, 0.0, 0), 1.5);
  const Pipeline p(s);
  const MultimotionResult r = p.run();
  int weak = 0;
  for (std::size_t i = 0; i < p.gt_body.size(); ++i) {
    if (p.gt_body[i] == 2) weak += r.planes[i].status != PlaneMotionStatus::kMeasured;
  }
  EXPECT_GE(weak, 1) << describe(p, r);
  // Box A stays a pure body of its own.
  const int box = expectCompleteBody(p, r, p.gt_body, 1);
  ASSERT_GE(box, 0);
  for (int i : r.bodies[box].planes) EXPECT_EQ(p.gt_body[i], 1) << describe(p, r);
  EXPECT_LT(distance(r.bodies[box].prior.T, p.pair.egocentricMotion(0)), 0.02);
  EXPECT_LT(angleDeg(r.bodies[box].prior.T, p.pair.egocentricMotion(0)), 1.0);
  // The room's body has the camera motion.
  const int room = r.body_of_plane[0];
  ASSERT_EQ(p.gt_body[0], 0);
  EXPECT_LT(distance(r.bodies[room].prior.T, p.pair.cameraMotion()), 0.01);
}

TEST(MultimotionRendered, SameBitsTwiceAndForOneOrTwoThreads) {
  testing::MultibodyScene s = testing::twoBoxScene();
  s.camera_cur = s.camera_prev * robotMotion(0.02, 1.0);
  s.boxes[0].pose_cur = testing::moveBox(s.boxes[0].pose_prev, Vec3(0.03, 0.02, 0), 2.0);
  const Pipeline p(s);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const MultimotionResult a = p.run();
  cv::setNumThreads(2);
  const MultimotionResult b = p.run();
  const MultimotionResult c = p.run();
  cv::setNumThreads(threads);
  for (const MultimotionResult* x : {&b, &c}) {
    EXPECT_EQ(a.body_of_plane, x->body_of_plane);
    ASSERT_EQ(a.bodies.size(), x->bodies.size());
    for (std::size_t i = 0; i < a.planes.size(); ++i)
      EXPECT_EQ(a.planes[i].T.matrix(), x->planes[i].T.matrix());
    for (std::size_t e = 0; e < a.edges.size(); ++e) EXPECT_EQ(a.edges[e].score, x->edges[e].score);
    for (std::size_t m = 0; m < a.bodies.size(); ++m) {
      EXPECT_EQ(a.bodies[m].prior.T.matrix(), x->bodies[m].prior.T.matrix());
      EXPECT_EQ(a.bodies[m].prior.covariance, x->bodies[m].prior.covariance);
    }
  }
}

}  // namespace
}  // namespace tessera::motion
