// The "moving" ground-truth rule of the static/dynamic IoU: which objects stand still at a
// stamp (eval/object_motion.h), and that resting ids change only the binary IoU.
#include "eval/object_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eval/segmentation.h"

namespace tessera::eval {
namespace {

core::SE3 at(double x, double yaw_deg = 0.0) {
  const double a = yaw_deg * M_PI / 180.0;
  core::Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return core::SE3(R, core::Vec3(x, 0, 0));
}

// Object 1 stands still for stamps 0..3, moves 1 cm per step from 3 to 6, then stops.
// Object 2 only turns, 0.1 deg per step from stamp 2 on. Object 3 moves below the thresholds.
std::map<int, core::Trajectory> objects() {
  std::map<int, core::Trajectory> o;
  const double x1[] = {0, 0, 0, 0, 0.01, 0.02, 0.03, 0.03, 0.03};
  for (int k = 0; k < 9; ++k) {
    o[1].push_back(k, at(x1[k]));
    o[2].push_back(k, at(0.5, k < 2 ? 0.0 : 0.1 * (k - 2)));
    o[3].push_back(k, at(1.0 + 4e-4 * k, 0.04 * k));
  }
  return o;
}

TEST(ObjectMotion, RestingWhenNeitherNeighbouringStepMoves) {
  const auto o = objects();
  EXPECT_EQ(restingObjects(o, 0.0), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(restingObjects(o, 1.0), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(restingObjects(o, 2.0), (std::vector<int>{1, 3}));  // 2 turns on the step 2 -> 3
  // Stamp 3: the step 3 -> 4 moves, so the first frame of a motion already counts as moving.
  EXPECT_EQ(restingObjects(o, 3.0), (std::vector<int>{3}));
  EXPECT_EQ(restingObjects(o, 6.0), (std::vector<int>{3}));  // the step 5 -> 6 moved
  // Stamp 7: object 1 stopped (steps 6 -> 7 -> 8 repeat the pose); 2 keeps turning.
  EXPECT_EQ(restingObjects(o, 7.0), (std::vector<int>{1, 3}));
  EXPECT_EQ(restingObjects(o, 8.0), (std::vector<int>{1, 3}));  // last sample: one step only
}

TEST(ObjectMotion, StampToleranceAndThresholds) {
  const auto o = objects();
  EXPECT_EQ(restingObjects(o, 0.015), (std::vector<int>{1, 2, 3}));  // within 0.02 s
  EXPECT_TRUE(restingObjects(o, 0.5).empty());                       // no sample near: dynamic
  ObjectMotionOptions strict;
  strict.min_translation = 1e-4;
  strict.min_rotation_deg = 0.01;
  EXPECT_EQ(restingObjects(o, 0.0, strict), (std::vector<int>{1, 2}));  // 3 now moves
  std::map<int, core::Trajectory> with_empty = o;
  with_empty[4] = core::Trajectory();
  EXPECT_EQ(restingObjects(with_empty, 0.0), (std::vector<int>{1, 2, 3}));
}

TEST(ObjectMotion, RestingIdsChangeOnlyTheBinaryIou) {
  cv::Mat gt(1, 4, CV_16UC1), pred(1, 4, CV_16UC1);
  const std::uint16_t g[] = {0, 1, 2, 2}, p[] = {0, 0, 5, 5};
  for (int c = 0; c < 4; ++c) {
    gt.at<std::uint16_t>(0, c) = g[c];
    pred.at<std::uint16_t>(0, c) = p[c];
  }
  SegmentationFrame f;
  f.name = "f";
  f.gt = gt;
  f.pred = pred;
  const SegmentationResult all = computeSegmentation({f});
  EXPECT_DOUBLE_EQ(all.dynamic_iou_pooled, 2.0 / 3.0);  // object 1 missed
  f.resting_ids = {1};
  const SegmentationResult moving = computeSegmentation({f});
  EXPECT_DOUBLE_EQ(moving.dynamic_iou_pooled, 1.0);  // the resting object is static now
  f.resting_ids = {2};
  EXPECT_DOUBLE_EQ(computeSegmentation({f}).dynamic_iou_pooled, 0.0);
  // The per-object IoU still sees every instance.
  EXPECT_EQ(moving.gt_ids, all.gt_ids);
  EXPECT_DOUBLE_EQ(moving.iou(0, 1), all.iou(0, 1));
}

}  // namespace
}  // namespace tessera::eval
