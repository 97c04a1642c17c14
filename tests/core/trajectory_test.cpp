#include "slam/core/trajectory.h"

#include <gtest/gtest.h>

#include "slam/core/error.h"

namespace tessera::core {
namespace {

SE3 at(double x) { return SE3(Mat3::Identity(), Vec3(x, 0, 0)); }

TEST(Trajectory, FromUnsortedSortsAndLaterDuplicateWins) {
  const Trajectory t = Trajectory::fromUnsorted({{3.0, at(3)}, {1.0, at(1)}, {2.0, at(2)}, {1.0, at(10)}});
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.stamps(), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(t[0].pose.translation().x(), 10.0);
}

TEST(Trajectory, PushBackRequiresIncreasingStamps) {
  Trajectory t;
  t.push_back(1.0, at(0));
  EXPECT_THROW(t.push_back(1.0, at(0)), ParameterError);
  EXPECT_THROW(t.push_back(0.5, at(0)), ParameterError);
}

TEST(Trajectory, ClosestIndex) {
  const Trajectory t = Trajectory::fromUnsorted({{1.0, at(1)}, {2.0, at(2)}, {4.0, at(4)}});
  EXPECT_EQ(t.closestIndex(-5.0), 0u);
  EXPECT_EQ(t.closestIndex(1.4), 0u);
  EXPECT_EQ(t.closestIndex(1.5), 0u);  // tie: the earlier one
  EXPECT_EQ(t.closestIndex(1.6), 1u);
  EXPECT_EQ(t.closestIndex(3.5), 2u);
  EXPECT_EQ(t.closestIndex(9.0), 2u);
  EXPECT_EQ(t.closestIndexWithin(2.05, 0.05).value(), 1u);
  EXPECT_FALSE(t.closestIndexWithin(2.06, 0.05).has_value());
}

TEST(Trajectory, InterpolateInsideGapsAndOutside) {
  const Trajectory t = Trajectory::fromUnsorted({{1.0, at(1)}, {2.0, at(2)}, {4.0, at(4)}});
  EXPECT_NEAR(t.interpolate(1.25, 1.0)->translation().x(), 1.25, 1e-12);
  EXPECT_EQ(t.interpolate(2.0, 0.1)->translation().x(), 2.0);
  EXPECT_FALSE(t.interpolate(3.0, 1.0).has_value());  // neighbours 2 s apart
  EXPECT_FALSE(t.interpolate(0.5, 1.0).has_value());
  EXPECT_FALSE(t.interpolate(4.5, 1.0).has_value());
}

TEST(Trajectory, TransformedAppliesLeftAndRight) {
  const Trajectory t = Trajectory::fromUnsorted({{1.0, at(1)}});
  const SE3 L(Mat3::Identity(), Vec3(0, 1, 0)), R(Mat3::Identity(), Vec3(0, 0, 1));
  EXPECT_EQ(t.transformed(L, R)[0].pose.translation(), Vec3(1, 1, 1));
}

}  // namespace
}  // namespace tessera::core
