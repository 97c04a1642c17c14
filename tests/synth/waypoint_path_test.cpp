#include "datasets/synth/waypoint_path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/core/error.h"

namespace tessera::synth {
namespace {

const std::vector<Waypoint> kPath = {{0.0, 0.0, 0.0, 0.0, 0.0, false},
                                     {2.0, 1.0, 0.5, 45.0, 0.0, false},
                                     {4.0, 2.0, 2.0, 90.0, 1.5, false},
                                     {7.0, 0.0, 3.0, 180.0, 0.0, false}};

TEST(WaypointPath, PassesThroughEveryWaypointAtItsTime) {
  const WaypointPath p(kPath);
  for (const Waypoint& w : kPath) {
    const PlanarPose q = p.at(w.t);
    EXPECT_NEAR(q.x, w.x, 1e-12);
    EXPECT_NEAR(q.y, w.y, 1e-12);
    EXPECT_NEAR(q.yaw, w.yaw_deg * M_PI / 180.0, 1e-12);
  }
}

TEST(WaypointPath, HoldsStayStillAndRestartSmoothly) {
  const WaypointPath p(kPath);
  for (double t = 4.0; t <= 5.5; t += 0.25) {
    EXPECT_NEAR(p.at(t).x, 2.0, 1e-12) << t;
    EXPECT_NEAR(p.at(t).y, 2.0, 1e-12) << t;
  }
  // Zero velocity on arrival, during the hold and at departure; moving again after it.
  EXPECT_NEAR(std::hypot(p.velocity(3.9999).x, p.velocity(3.9999).y), 0.0, 1e-3);
  EXPECT_NEAR(std::hypot(p.velocity(5.5001).x, p.velocity(5.5001).y), 0.0, 1e-3);
  EXPECT_GT(std::hypot(p.velocity(6.0).x, p.velocity(6.0).y), 0.1);
}

TEST(WaypointPath, IsC1ContinuousAtPassThroughWaypoints) {
  const WaypointPath p(kPath);
  const double e = 1e-6;
  const PlanarPose before = p.velocity(2.0 - e), after = p.velocity(2.0 + e);
  EXPECT_NEAR(before.x, after.x, 1e-4);
  EXPECT_NEAR(before.y, after.y, 1e-4);
  EXPECT_NEAR(before.yaw, after.yaw, 1e-4);
  // Catmull-Rom: the velocity at the waypoint is the chord of its neighbours.
  EXPECT_NEAR(before.x, (2.0 - 0.0) / 4.0, 1e-4);
  // velocity() is the derivative of at().
  for (double t : {0.7, 2.6, 6.1}) {
    const double h = 1e-5;
    EXPECT_NEAR(p.velocity(t).x, (p.at(t + h).x - p.at(t - h).x) / (2 * h), 1e-5) << t;
    EXPECT_NEAR(p.velocity(t).y, (p.at(t + h).y - p.at(t - h).y) / (2 * h), 1e-5) << t;
  }
}

TEST(WaypointPath, WaitsBeforeTheFirstAndStaysAfterTheLast) {
  const WaypointPath p(kPath);
  EXPECT_NEAR(p.at(-3.0).x, 0.0, 1e-12);
  EXPECT_NEAR(p.at(100.0).x, 0.0, 1e-12);
  EXPECT_NEAR(p.at(100.0).y, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.end(), 7.0);
  const WaypointPath single({{1.0, 2.0, 3.0, 10.0, 0.0, false}});
  EXPECT_NEAR(single.at(5.0).y, 3.0, 1e-12);
}

TEST(WaypointPath, StopGivesZeroVelocityWithoutHold) {
  std::vector<Waypoint> w = kPath;
  w[1].stop = true;
  const WaypointPath p(w);
  EXPECT_NEAR(std::hypot(p.velocity(2.0 - 1e-6).x, p.velocity(2.0 - 1e-6).y), 0.0, 1e-4);
}

TEST(WaypointPath, RejectsTimesThatDoNotIncrease) {
  std::vector<Waypoint> w = kPath;
  w[3].t = 5.0;  // before the hold at t = 4 ends (5.5)
  EXPECT_THROW(WaypointPath{w}, core::ParameterError);
  EXPECT_THROW(WaypointPath{std::vector<Waypoint>{}}, core::ParameterError);
}

TEST(DistanceTable, IntegratesSpeed) {
  const DistanceTable d(0.0, 10.0, [](double t) { return 0.5 * t; });
  EXPECT_NEAR(d.at(4.0), 0.25 * 16.0, 1e-6);
  EXPECT_NEAR(d.at(-1.0), 0.0, 1e-12);
  EXPECT_NEAR(d.at(20.0), d.at(10.0), 0.05);  // clamped (the table ends one 5 ms step late)
}

}  // namespace
}  // namespace tessera::synth
