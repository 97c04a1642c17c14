#pragma once
// Smooth planar trajectories through timed waypoints: piecewise cubic Hermite (C1: position and
// velocity continuous), Catmull-Rom velocities at pass-through waypoints, zero velocity at
// stops, holds, the start and the end. Before the first waypoint the path waits at it; after the
// last it stays there.
#include <vector>

#include "datasets/synth/scene.h"

namespace tessera::synth {

/// A planar pose: position on the floor (m) and heading (rad, not wrapped).
struct PlanarPose {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

class WaypointPath {
 public:
  WaypointPath() = default;
  /// Throws core::ParameterError for an empty list, non-finite values, negative holds or times
  /// that do not increase (t_{i+1} > t_i + hold_i).
  explicit WaypointPath(const std::vector<Waypoint>& waypoints);

  bool empty() const { return knots_.empty(); }
  PlanarPose at(double t) const;
  /// Time derivative of at(t): m/s, m/s, rad/s.
  PlanarPose velocity(double t) const;
  /// Time of the first and last knot (the last waypoint's t + hold).
  double begin() const;
  double end() const;

 private:
  struct Knot {
    double t;
    PlanarPose p;
    PlanarPose v;
  };
  /// Index k of the segment [knots_[k], knots_[k + 1]] containing t (t inside the knot range).
  std::size_t segment(double t) const;
  std::vector<Knot> knots_;
};

/// Distance travelled along a path since time t0, tabulated once (trapezoid rule on a fixed
/// 200 Hz grid, independent of the frame rate) so that a gait phase is the same whatever frames
/// are rendered.
class DistanceTable {
 public:
  DistanceTable() = default;
  /// `speed(t)` in m/s, sampled on [t0, t1].
  template <class SpeedFn>
  DistanceTable(double t0, double t1, SpeedFn speed) : t0_(t0) {
    const int n = static_cast<int>((t1 - t0) / kStep) + 2;
    d_.resize(static_cast<std::size_t>(n), 0.0);
    double prev = speed(t0);
    for (int i = 1; i < n; ++i) {
      const double s = speed(t0 + i * kStep);
      d_[static_cast<std::size_t>(i)] =
          d_[static_cast<std::size_t>(i - 1)] + 0.5 * (prev + s) * kStep;
      prev = s;
    }
  }
  /// Metres travelled at time t (clamped to the table's range).
  double at(double t) const;

 private:
  static constexpr double kStep = 1.0 / 200.0;
  double t0_ = 0.0;
  std::vector<double> d_;
};

}  // namespace tessera::synth
