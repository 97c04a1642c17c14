#include "eval/plane_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/core/error.h"

namespace tessera::eval {
namespace {

using core::SE3;
using core::Vec3;

// 100 x 60 image: face 1 (floor, normal +y) left half, face 2 (wall, normal +z) right half.
struct TwoFaces {
  cv::Mat faces = cv::Mat(60, 100, CV_16UC1, cv::Scalar(1));
  cv::Mat inst = cv::Mat(60, 100, CV_16UC1, cv::Scalar(0));
  std::map<int, Vec3> normals{{1, Vec3::UnitY()}, {2, Vec3::UnitZ()}};
  TwoFaces() { faces.colRange(50, 100).setTo(2); }
};

PlaneMetricOptions small() {
  PlaneMetricOptions o;
  o.min_face_pixels = 1000;
  return o;
}

TEST(PlaneMetrics, PerfectSegmentationIsFullRecallAndPrecision) {
  TwoFaces s;
  cv::Mat planes(60, 100, CV_32SC1, cv::Scalar(0));
  planes.colRange(50, 100).setTo(1);
  const auto r = evaluatePlaneFrame(planes, 2, s.faces, s.inst, cv::Mat(), small(),
                                    {Vec3::UnitY(), -Vec3::UnitZ()}, s.normals);
  EXPECT_EQ(r.large_faces, 2);
  EXPECT_EQ(r.found_large_faces, 2);
  EXPECT_EQ(r.correct_planes, 2);
  EXPECT_TRUE(r.straddling.empty());
  ASSERT_EQ(r.normal_errors_deg.size(), 2u);
  EXPECT_NEAR(r.normal_errors_deg[1], 0.0, 1e-9);  // the sign of a normal is ignored
  EXPECT_EQ(r.majority_face, (std::vector<int>{1, 2}));
  EXPECT_EQ(r.majority_instance, (std::vector<int>{0, 0}));
}

TEST(PlaneMetrics, OnePlaneOverAnEdgeStraddlesAndMissesOneFace) {
  TwoFaces s;
  cv::Mat planes(60, 100, CV_32SC1, cv::Scalar(0));
  planes.colRange(0, 20).setTo(-1);  // plane: 30 columns of face 1, 50 of face 2
  const auto r = evaluatePlaneFrame(planes, 1, s.faces, s.inst, cv::Mat(), small(), {}, s.normals);
  EXPECT_EQ(r.straddling, std::vector<int>{0});
  EXPECT_EQ(r.face_of_plane, std::vector<int>{2});  // IoU 3000 / 4800 with the wall
  EXPECT_NEAR(r.iou_of_plane[0], 3000.0 / 4800.0, 1e-12);
  EXPECT_EQ(r.found_large_faces, 1);
  EXPECT_EQ(r.missed_faces, std::vector<int>{1});
}

TEST(PlaneMetrics, CoplanarFacesAreNoEdgeAndMergeWhenTheyTouch) {
  TwoFaces s;
  s.normals[2] = Vec3(0, 1, 0.01);  // nearly parallel: no edge
  cv::Mat planes(60, 100, CV_32SC1, cv::Scalar(0));
  auto r = evaluatePlaneFrame(planes, 1, s.faces, s.inst, cv::Mat(), small(), {}, s.normals);
  EXPECT_TRUE(r.straddling.empty());
  EXPECT_EQ(r.large_faces, 2);
  EXPECT_EQ(r.found_large_faces, 1);  // IoU 0.5 with each; a plane matches one face
  const std::map<int, int> groups = mergeCoplanarFaces({{1, {0, Vec3::UnitY(), 1.0}},
                                                        {2, {0, Vec3(0, 1, 0.01), 1.005}},
                                                        {3, {1, Vec3::UnitY(), 1.0}}});
  EXPECT_EQ(groups.at(2), 1);
  EXPECT_EQ(groups.at(3), 3);  // another instance
  r = evaluatePlaneFrame(planes, 1, s.faces, s.inst, cv::Mat(), small(), {}, s.normals, groups);
  EXPECT_EQ(r.large_faces, 1);
  EXPECT_EQ(r.found_large_faces, 1);
  EXPECT_NEAR(r.iou_of_plane[0], 1.0, 1e-12);
}

TEST(PlaneMetrics, DepthStepIsAnOcclusionNotAnEdge) {
  TwoFaces s;
  cv::Mat depth(60, 100, CV_32FC1, cv::Scalar(1.0f));
  depth.colRange(50, 100).setTo(2.0f);
  cv::Mat planes(60, 100, CV_32SC1, cv::Scalar(0));
  const auto r = evaluatePlaneFrame(planes, 1, s.faces, s.inst, depth, small(), {}, s.normals);
  EXPECT_TRUE(r.straddling.empty());
  depth.setTo(std::numeric_limits<float>::quiet_NaN());
  const auto none = evaluatePlaneFrame(planes, 1, s.faces, s.inst, depth, small());
  EXPECT_EQ(none.large_faces, 0);  // invalid depth counts nowhere
  EXPECT_THROW(evaluatePlaneFrame(planes, 1, s.faces.colRange(0, 10), s.inst, depth, small()),
               core::ParameterError);
}

TEST(PlaneMetrics, AssociationCounts) {
  // prev planes on faces {5, 6, 7}, cur on {6, 5, 9, 5}; cur 0 -> prev 1 (6 = 6, correct),
  // cur 1 -> prev 2 (5 vs 7, wrong), cur 2 -> prev 0 (9 vs 5, wrong), cur 3 unmatched.
  const AssociationCounts c = evaluateAssociation({1, 2, 0, -1}, {5, 6, 7}, {6, 5, 9, 5});
  EXPECT_EQ(c.matches, 3);
  EXPECT_EQ(c.correct, 1);
  EXPECT_EQ(c.matchable, 2);  // face 5: min(1, 2), face 6: min(1, 1)
  EXPECT_NEAR(c.precision(), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.recall(), 0.5, 1e-12);
  const AssociationCounts u = evaluateAssociation({0}, {-1}, {3});
  EXPECT_EQ(u.unmapped, 1);
  EXPECT_TRUE(std::isnan(u.precision()));
}

TEST(PlaneMetrics, RigidBodyPurityAndCompleteness) {
  // planes:  0 1 2 3 4 5 ; labels 0 0 1 1 1 2 ; bodies A A A B B C
  const RigidBodyCounts c = evaluateRigidBodies({0, 0, 0, 1, 1, 2}, {0, 0, 1, 1, 1, 2},
                                                {true, true, true, true, true, true});
  EXPECT_EQ(c.bodies, 3);
  EXPECT_EQ(c.pure_bodies, 2);
  EXPECT_NEAR(c.purity(), 5.0 / 6.0, 1e-12);
  EXPECT_EQ(c.moving_groups, 1);  // label 2 has one plane only
  EXPECT_NEAR(c.completeness(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.staticShare(), 1.0, 1e-12);
  EXPECT_EQ(bodyLabel({0, 1, 2}, {0, 0, 1}, {10, 10, 30}), 1);
}

TEST(PlaneMetrics, EgocentricMotionOfAStaticObjectIsTheCameraMotion) {
  const SE3 c0(Eigen::AngleAxisd(0.3, Vec3(0.2, 1, 0.1).normalized()).toRotationMatrix(),
               Vec3(1, 2, 0.5));
  const SE3 c1 =
      c0 * SE3(Eigen::AngleAxisd(0.02, Vec3::UnitY()).toRotationMatrix(), Vec3(0.01, 0, 0.03));
  const SE3 o(Eigen::AngleAxisd(1.0, Vec3::UnitZ()).toRotationMatrix(), Vec3(3, 1, 0));
  const SE3 T = egocentricMotion(c0, c1, o, o);
  const MotionError e = motionError(T, c0.inverse() * c1);
  EXPECT_LT(e.translation, 1e-12);
  EXPECT_LT(e.rotation_deg, 1e-6);
  // A moving object: T maps its current camera-frame points into the previous camera frame.
  const SE3 o1 =
      SE3(Eigen::AngleAxisd(0.05, Vec3::UnitZ()).toRotationMatrix(), Vec3(0.02, 0, 0)) * o;
  const Vec3 X(0.1, 0.2, 0.3);  // object frame
  const Vec3 cur = c1.inverse() * (o1 * X), prev = c0.inverse() * (o * X);
  EXPECT_LT((egocentricMotion(c0, c1, o, o1) * cur - prev).norm(), 1e-12);
  const MotionError m = motionError(SE3(Eigen::Matrix3d::Identity(), Vec3(0, 0.03, 0.04)), SE3());
  EXPECT_NEAR(m.translation, 0.05, 1e-12);
}

}  // namespace
}  // namespace tessera::eval
