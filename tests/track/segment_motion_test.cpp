// Each plane's own dense motion (track::estimateSegmentMotions), on the rendered pair with one
// large box moving 4 cm and 1.5 deg while the camera moves 2 cm and 0.6 deg: every plane of the
// room and of the box recovers its own body's motion from one common start.
#include "slam/track/segment_motion.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <opencv2/core/utility.hpp>

#include "slam/core/error.h"
#include "tests/track/track_scene.h"

namespace tessera::track {
namespace {

using core::SE3;
using testing::rotationErrorDeg;
using testing::translationError;

const testing::TrackCase& bigBox() {
  static const testing::TrackCase c =
      testing::makeTrackCase(testing::sharedRenderer(), testing::bigBoxScene());
  return c;
}

std::vector<SegmentMotion> run(const testing::TrackCase& c) {
  const int P = static_cast<int>(c.seg.planes.size());
  // Start at the camera's motion for all: the box's planes must move away from it.
  const std::vector<SE3> start(static_cast<size_t>(P), c.pair.cameraMotion());
  return estimateSegmentMotions(c.prev, c.cur, c.seg.segment_labels, P, start, TrackOptions{});
}

TEST(SegmentMotions, EveryPlaneFindsItsOwnBodysMotion) {
  const testing::TrackCase& c = bigBox();
  const std::vector<SegmentMotion> m = run(c);
  int checked = 0, box = 0;
  for (size_t i = 0; i < m.size(); ++i) {
    const int body = c.gt_body[i];
    if (body < 0 || c.seg.planes[i].pixels < 5000) continue;
    ASSERT_TRUE(m[i].valid) << "plane " << i;
    const SE3 truth = body == 0 ? c.pair.cameraMotion() : c.pair.egocentricMotion(body - 1);
    const SE3 other = body == 0 ? c.pair.egocentricMotion(0) : c.pair.cameraMotion();
    // Defaults (3 Gauss-Newton steps on levels 2 and 1, 160x120 finest): the box face ends
    // 8.0 mm short of its 4 cm motion (on level 0 as well: 6.1 mm; with 10 steps 0.2 mm), the
    // wall behind it 3.6 mm off, the smaller room planes beside the box 8-11 mm (leaving their
    // border pixels out did not remove it). PlaneMotionOptions' floors and the merge test have
    // to live with that; docs/motion.md "Session 9".
    const double et = translationError(m[i].T, truth), er = rotationErrorDeg(m[i].T, truth);
    EXPECT_LT(et, 0.012) << "plane " << i << " body " << body;  // 3.6-10.7 mm
    EXPECT_LT(er, 0.25) << "plane " << i << " body " << body;   // 0.06-0.22 deg
    if (c.seg.planes[i].pixels >= 50000) {
      // The box face (191k px) and the wall (77k px): each far nearer its own body's motion
      // than the other body's (27 and 23 mm away).
      EXPECT_LT(et, 0.009) << "plane " << i;
      EXPECT_LT(3.0 * et, translationError(m[i].T, other)) << "plane " << i << " body " << body;
    }
    // The information is symmetric positive definite (the planes constrain all 6 dof here or
    // leave some to the caller's regulariser, never negative).
    EXPECT_LT((m[i].information - m[i].information.transpose()).norm(),
              1e-9 * m[i].information.norm());
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<core::Mat6>(m[i].information).eigenvalues()(0),
              -1e-6 * m[i].information.norm());
    ++checked;
    box += body > 0;
  }
  EXPECT_GE(checked, 4);
  EXPECT_GE(box, 1);  // the box's large face (its others are below 5000 px here)
}

TEST(SegmentMotions, MoreStepsConvergeAndStopEarly) {
  // With steps to spare the box face gets to its 4 cm motion (the defaults leave 8 mm), and
  // the levels end once no plane moves: 60 allowed steps per level give the same bits as 80.
  const testing::TrackCase& c = bigBox();
  const int P = static_cast<int>(c.seg.planes.size());
  const std::vector<SE3> start(static_cast<size_t>(P), c.pair.cameraMotion());
  SegmentMotionOptions so;
  so.coarsest_iterations = so.iterations = 60;
  const std::vector<SegmentMotion> a =
      estimateSegmentMotions(c.prev, c.cur, c.seg.segment_labels, P, start, TrackOptions{}, so);
  so.coarsest_iterations = so.iterations = 80;
  const std::vector<SegmentMotion> b =
      estimateSegmentMotions(c.prev, c.cur, c.seg.segment_labels, P, start, TrackOptions{}, so);
  ASSERT_EQ(a.size(), b.size());
  int box = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].T.matrix() == b[i].T.matrix()) << i;
    if (c.gt_body[i] == 1 && c.seg.planes[i].pixels >= 50000) {
      EXPECT_LT(translationError(a[i].T, c.pair.egocentricMotion(0)), 0.002) << "plane " << i;
      ++box;
    }
  }
  EXPECT_EQ(box, 1);
}

TEST(SegmentMotions, AnAlternativeStartIsTakenOnlyWhereThePixelsPreferIt) {
  // Every plane is offered its own body's true motion, and the large wall also a start 10 cm
  // off: the box face takes the truth and ends nearer to it than from the camera's motion; the
  // wall refuses the bad start and ends exactly where it ends without alternatives.
  const testing::TrackCase& c = bigBox();
  const int P = static_cast<int>(c.seg.planes.size());
  const std::vector<SE3> start(static_cast<size_t>(P), c.pair.cameraMotion());
  std::vector<std::optional<SE3>> alt(static_cast<size_t>(P));
  int wall = -1, face = -1;
  for (int i = 0; i < P; ++i) {
    const int body = c.gt_body[static_cast<size_t>(i)];
    if (body < 0 || c.seg.planes[static_cast<size_t>(i)].pixels < 50000) continue;
    if (body == 0) {
      wall = i;
      alt[static_cast<size_t>(i)] =
          SE3::exp((core::Vec6() << 0.1, 0, 0, 0, 0, 0).finished()) * c.pair.cameraMotion();
    } else {
      face = i;
      alt[static_cast<size_t>(i)] = c.pair.egocentricMotion(body - 1);
    }
  }
  ASSERT_GE(wall, 0);
  ASSERT_GE(face, 0);
  const std::vector<SegmentMotion> plain = run(c);
  const std::vector<SegmentMotion> with = estimateSegmentMotions(
      c.prev, c.cur, c.seg.segment_labels, P, start, TrackOptions{}, {}, alt);
  const SE3 box = c.pair.egocentricMotion(0);
  EXPECT_LT(translationError(with[static_cast<size_t>(face)].T, box),
            0.5 * translationError(plain[static_cast<size_t>(face)].T, box));
  EXPECT_TRUE(with[static_cast<size_t>(wall)].T.matrix() ==
              plain[static_cast<size_t>(wall)].T.matrix());
  EXPECT_THROW(
      estimateSegmentMotions(c.prev, c.cur, c.seg.segment_labels, P, start, TrackOptions{}, {},
                             std::vector<std::optional<SE3>>(static_cast<size_t>(P + 1))),
      core::ParameterError);
}

TEST(SegmentMotions, SameBitsForAnyThreadCount) {
  const testing::TrackCase& c = bigBox();
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const std::vector<SegmentMotion> a = run(c);
  cv::setNumThreads(2);
  const std::vector<SegmentMotion> b = run(c);
  cv::setNumThreads(saved);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].valid, b[i].valid);
    EXPECT_TRUE(a[i].T.matrix() == b[i].T.matrix()) << i;
    EXPECT_TRUE(a[i].information == b[i].information) << i;
  }
}

TEST(SegmentMotions, BadArgumentsAreRefused) {
  const testing::TrackCase& c = bigBox();
  const int P = static_cast<int>(c.seg.planes.size());
  EXPECT_THROW(estimateSegmentMotions(c.prev, c.cur, c.seg.segment_labels, P,
                                      std::vector<SE3>(static_cast<size_t>(P + 1)), TrackOptions{}),
               core::ParameterError);
  SegmentMotionOptions so;
  so.coarsest_level = c.prev.levels();
  EXPECT_THROW(estimateSegmentMotions(c.prev, c.cur, c.seg.segment_labels, P,
                                      std::vector<SE3>(static_cast<size_t>(P)), TrackOptions{}, so),
               core::ParameterError);
  // No segments: nothing to do, nothing thrown.
  EXPECT_TRUE(
      estimateSegmentMotions(c.prev, c.cur, c.seg.segment_labels, 0, {}, TrackOptions{}).empty());
}

}  // namespace
}  // namespace tessera::track
