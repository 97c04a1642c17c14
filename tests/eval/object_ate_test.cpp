// Object ATE on generated trajectories: invariance to the estimate's world frame and object
// origin, tracked parts, the anchoring formula by hand, the tracked fraction, and errors.
#include "eval/object_ate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/core/error.h"

namespace tessera::eval {
namespace {

using core::SE3;
using core::Trajectory;
using core::Vec3;
using core::Vec6;

constexpr double kT0 = 10.0;
constexpr double kDt = 1.0 / 30.0;
constexpr int kFrames = 60;

double frameStamp(int k) { return kT0 + k * kDt; }

SE3 twist(double a, double b, double c, double d, double e, double f) {
  Vec6 xi;
  xi << a, b, c, d, e, f;
  return SE3::exp(xi);
}

// Ground truth: a camera sweeping the scene and an object sliding and turning on a table.
SE3 gtCamera(int k) {
  const double s = k * kDt;
  return twist(0.3 * std::sin(s), 0.1 * s, 1.2 + 0.05 * std::cos(2 * s), 0.1 * s, 0.2, 0.05 * s);
}
SE3 gtObject(int k) {
  const double s = k * kDt;
  return twist(0.5 + 0.2 * s, 0.3 * std::sin(s), 0.7, 0.0, 0.0, 0.8 * s);
}

// The estimate lives in another world (x_gt = W x_est) and uses another object origin B.
const SE3 kWorld = twist(0.4, -1.0, 0.2, 0.3, -0.2, 1.1);
const SE3 kOrigin = twist(0.05, 0.1, -0.2, 0.5, 0.1, -0.3);

Trajectory gtCameraTrajectory() {
  Trajectory t;
  for (int k = 0; k < kFrames; ++k) t.push_back(frameStamp(k), gtCamera(k));
  return t;
}
Trajectory gtObjectTrajectory() {
  Trajectory t;
  for (int k = 0; k < kFrames; ++k) t.push_back(frameStamp(k), gtObject(k));
  return t;
}
Trajectory estCameraTrajectory(const SE3& world) {
  Trajectory t;
  for (int k = 0; k < kFrames; ++k) t.push_back(frameStamp(k), world.inverse() * gtCamera(k));
  return t;
}
bool tracked(int k) { return k < 20 || (k >= 25 && k < 40) || k >= 45; }

// Perfect estimated object poses at the tracked frames, in the estimate's world and origin.
Trajectory estObjectTrajectory(const SE3& world, const SE3& origin) {
  Trajectory t;
  for (int k = 0; k < kFrames; ++k) {
    if (tracked(k)) t.push_back(frameStamp(k), world.inverse() * gtObject(k) * origin);
  }
  return t;
}

ObjectAteInput perfectInput(const SE3& world = kWorld, const SE3& origin = kOrigin) {
  ObjectAteInput in;
  in.gt_camera = gtCameraTrajectory();
  in.est_camera = estCameraTrajectory(world);
  in.gt_objects[3] = gtObjectTrajectory();
  in.gt_objects[8] = gtObjectTrajectory();  // never matched
  in.est_objects[12] = estObjectTrajectory(world, origin);
  in.est_to_gt[12] = 3;
  return in;
}

TEST(ObjectAte, PerfectEstimateInAnotherWorldAndOriginHasZeroErrorPerPart) {
  const ObjectAteResult r = computeObjectAte(perfectInput());
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_EQ(r.unmatched_gt, (std::vector<int>{8}));
  const ObjectAteEntry& e = r.objects[0];
  EXPECT_EQ(e.est_id, 12);
  EXPECT_EQ(e.gt_id, 3);
  ASSERT_EQ(e.parts.size(), 3u);
  EXPECT_EQ(e.evaluated_parts, 3u);
  const std::size_t sizes[] = {20, 15, 15};
  const int firsts[] = {0, 25, 45};
  for (std::size_t p = 0; p < 3; ++p) {
    SCOPED_TRACE("part " + std::to_string(p));
    const ObjectAtePart& part = e.parts[p];
    EXPECT_TRUE(part.evaluated);
    EXPECT_EQ(part.poses, sizes[p]);
    EXPECT_EQ(part.ate.stats.count, sizes[p]);
    EXPECT_EQ(part.first_stamp, frameStamp(firsts[p]));
    EXPECT_EQ(part.reference_stamp, frameStamp(firsts[p]));
    EXPECT_EQ(part.alignment, "se3");
    EXPECT_LT(part.ate.stats.rmse, 1e-9);
    // The anchor undoes the different object origin.
    EXPECT_LT((part.anchor.matrix() - kOrigin.inverse().matrix()).norm(), 1e-12);
  }
  EXPECT_LT(e.max_rmse, 1e-9);
  // GT moves in every frame but the first (no previous frame); 10 of frames 1..59 are gaps.
  EXPECT_EQ(e.visible_moving_frames, 59u);
  EXPECT_EQ(e.tracked_frames, 49u);
  EXPECT_DOUBLE_EQ(e.tracked_fraction, 49.0 / 59.0);
}

TEST(ObjectAte, AlignNoneNeedsTheSameWorld) {
  ObjectAteOptions opt;
  opt.align = AlignMode::kNone;
  const ObjectAteResult same = computeObjectAte(perfectInput(SE3()), opt);
  EXPECT_EQ(same.objects[0].parts[1].alignment, "none");
  EXPECT_LT(same.objects[0].max_rmse, 1e-9);
  // In another world the unaligned comparison shows the world offset (|t_W| is about 1.1 m).
  const ObjectAteResult other = computeObjectAte(perfectInput(), opt);
  EXPECT_GT(other.objects[0].max_rmse, 0.5);
}

TEST(ObjectAte, ConstantOffsetAfterTheReferenceFrame) {
  // Part 2 (frames 25..39) is off by 3 cm in every frame after its reference frame: with the
  // same world and no alignment each of those 14 poses errs by exactly 0.03 m.
  ObjectAteInput in = perfectInput(SE3(), kOrigin);
  const SE3 offset(core::Mat3::Identity(), Vec3(0.0, 0.03, 0.0));
  Trajectory est;
  for (const auto& p : in.est_objects[12]) {
    const bool shifted = p.stamp > frameStamp(25) + 1e-9 && p.stamp < frameStamp(40);
    est.push_back(p.stamp, shifted ? offset * p.pose : p.pose);
  }
  in.est_objects[12] = est;
  ObjectAteOptions opt;
  opt.align = AlignMode::kNone;
  const ObjectAteEntry e = computeObjectAte(in, opt).objects[0];
  EXPECT_LT(e.parts[0].ate.stats.rmse, 1e-9);
  EXPECT_NEAR(e.parts[1].ate.stats.rmse, 0.03 * std::sqrt(14.0 / 15.0), 1e-12);
  EXPECT_NEAR(e.parts[1].ate.stats.max, 0.03, 1e-12);
  EXPECT_NEAR(e.parts[1].ate.stats.min, 0.0, 1e-12);
  EXPECT_LT(e.parts[2].ate.stats.rmse, 1e-9);
  EXPECT_EQ(e.max_rmse, e.parts[1].ate.stats.rmse);
}

TEST(ObjectAte, GapsSplitIntoParts) {
  const Trajectory frames = gtCameraTrajectory();
  const std::vector<Trajectory> parts =
      splitTrackedParts(estObjectTrajectory(SE3(), SE3()), frames);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].back().stamp, frameStamp(19));
  EXPECT_EQ(parts[1].front().stamp, frameStamp(25));
  EXPECT_EQ(parts[2].size(), 15u);

  // Object poses between the same two frames (a faster object clock) stay in one part, and a
  // pose 1e-6 s off its frame stamp (rounding in a file) is still that frame.
  Trajectory dense;
  dense.push_back(frameStamp(0), SE3());
  dense.push_back(frameStamp(0) + 0.5 * kDt, SE3());
  dense.push_back(frameStamp(1) + 1e-6, SE3());
  dense.push_back(frameStamp(3), SE3());
  const std::vector<Trajectory> p2 = splitTrackedParts(dense, frames);
  ASSERT_EQ(p2.size(), 2u);
  EXPECT_EQ(p2[0].size(), 3u);
  EXPECT_TRUE(splitTrackedParts(Trajectory(), frames).empty());
}

TEST(ObjectAte, AnchorFormulaByHandOnTwoPoses) {
  const core::Mat3 rz90 = core::expSO3(Vec3(0, 0, M_PI / 2));
  const SE3 est_obj_f(core::Mat3::Identity(), Vec3(1, 0, 0));
  const SE3 est_cam_f(rz90, Vec3::Zero());
  const SE3 gt_cam_f(core::Mat3::Identity(), Vec3(0, 0, 1));
  const SE3 gt_obj_f(core::Mat3::Identity(), Vec3(0, 2, 0));
  // GTCam^-1 GTObj = T(0, 2, -1); EstCam * that = (Rz90, (-2, 0, -1)); EstObj^-1 * that =
  // (Rz90, (-3, 0, -1)).
  const SE3 c = coFusionAnchor(est_obj_f, est_cam_f, gt_cam_f, gt_obj_f);
  EXPECT_LT((c.rotation() - rz90).norm(), 1e-15);
  EXPECT_LT((c.translation() - Vec3(-3, 0, -1)).norm(), 1e-15);

  ObjectAteInput in;
  in.gt_camera.push_back(1.0, gt_cam_f);
  in.est_camera.push_back(1.0, est_cam_f);
  in.est_camera.push_back(2.0, est_cam_f);
  in.gt_objects[1].push_back(1.0, gt_obj_f);
  in.gt_objects[1].push_back(2.0, SE3(core::Mat3::Identity(), Vec3(1, 2, 0.5)));
  in.est_objects[4].push_back(1.0, est_obj_f);
  in.est_objects[4].push_back(2.0, SE3(core::Mat3::Identity(), Vec3(1, 1, 0)));
  in.est_to_gt[4] = 1;
  const ObjectAtePart part = computeObjectAte(in).objects[0].parts.at(0);
  EXPECT_LT((part.anchor.matrix() - c.matrix()).norm(), 1e-15);
  // 2 pairs: no SE(3) fit; the worlds are related by GTCam(f) EstCam(f)^-1 = (Rz-90, (0, 0, 1)).
  // Converted pose 2: T(1, 1, 0) * C = (Rz90, (-2, 1, -1)) -> in the GT world (1, 2, 0), which
  // is 0.5 m from the GT position (1, 2, 0.5); pose 1 maps exactly onto GT.
  EXPECT_EQ(part.alignment, "camera");
  ASSERT_EQ(part.ate.errors.size(), 2u);
  EXPECT_NEAR(part.ate.errors[0], 0.0, 1e-15);
  EXPECT_NEAR(part.ate.errors[1], 0.5, 1e-15);
  EXPECT_NEAR(part.ate.stats.rmse, std::sqrt(0.125), 1e-15);
}

TEST(ObjectAte, TrackedFractionCountsVisibleMovingFrames) {
  ObjectAteInput in = perfectInput();
  // The object rests until frame 10 and is hidden from frame 50 on.
  Trajectory gt;
  for (int k = 0; k < kFrames; ++k) gt.push_back(frameStamp(k), gtObject(std::max(k, 10)));
  in.gt_objects[3] = gt;
  for (int k = 0; k < kFrames; ++k) {
    FrameVisibility v;
    v.stamp = frameStamp(k) + 0.004;  // mask stamps a few ms off, as in TUM sequences
    if (k < 50) v.ids = {1, 3};
    in.visibility.push_back(v);
  }
  const ObjectAteEntry e = computeObjectAte(in).objects[0];
  // Visible and moving: frames 11..49 (39). Tracked among them: 11..19, 25..39, 45..49.
  EXPECT_EQ(e.visible_moving_frames, 39u);
  EXPECT_EQ(e.tracked_frames, 9u + 15u + 5u);
  EXPECT_DOUBLE_EQ(e.tracked_fraction, 29.0 / 39.0);
}

TEST(ObjectAte, PartWithoutGroundTruthIsNotEvaluated) {
  ObjectAteInput in = perfectInput();
  Trajectory gt;
  for (int k = 0; k < 40; ++k) gt.push_back(frameStamp(k), gtObject(k));
  in.gt_objects[3] = gt;  // no ground truth for the last part
  const ObjectAteEntry e = computeObjectAte(in).objects[0];
  ASSERT_EQ(e.parts.size(), 3u);
  EXPECT_FALSE(e.parts[2].evaluated);
  EXPECT_NE(e.parts[2].note.find("no frame of the part"), std::string::npos);
  EXPECT_EQ(e.evaluated_parts, 2u);
  EXPECT_LT(e.max_rmse, 1e-9);
}

TEST(ObjectAte, NoMatchesMeansEveryGtObjectUnmatched) {
  ObjectAteInput in = perfectInput();
  in.est_to_gt.clear();
  const ObjectAteResult r = computeObjectAte(in);
  EXPECT_TRUE(r.objects.empty());
  EXPECT_EQ(r.unmatched_gt, (std::vector<int>{3, 8}));
}

TEST(ObjectAte, Errors) {
  ObjectAteInput in = perfectInput();
  ObjectAteOptions sim3;
  sim3.align = AlignMode::kSim3;
  EXPECT_THROW(computeObjectAte(in, sim3), core::ParameterError);
  in.est_to_gt[99] = 3;
  try {
    computeObjectAte(in);
    FAIL() << "no error";
  } catch (const core::ParameterError& e) {
    EXPECT_STREQ(e.what(), "object ATE: estimated object 99 is matched but has no trajectory");
  }
  in = perfectInput();
  in.est_to_gt[12] = 5;
  EXPECT_THROW(computeObjectAte(in), core::ParameterError);
  in = perfectInput();
  in.est_camera = Trajectory();
  EXPECT_THROW(computeObjectAte(in), core::ParameterError);
}

}  // namespace
}  // namespace tessera::eval
