#include "datasets/synth/waypoint_path.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "slam/core/error.h"

namespace tessera::synth {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

PlanarPose lerpVelocity(const PlanarPose& a, const PlanarPose& b, double dt) {
  return {(b.x - a.x) / dt, (b.y - a.y) / dt, (b.yaw - a.yaw) / dt};
}

}  // namespace

WaypointPath::WaypointPath(const std::vector<Waypoint>& waypoints) {
  if (waypoints.empty()) throw core::ParameterError("waypoint path: no waypoints");
  // Expand holds into pairs of knots; `fixed` marks knots with zero velocity.
  std::vector<bool> fixed;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    if (!std::isfinite(w.t) || !std::isfinite(w.x) || !std::isfinite(w.y) ||
        !std::isfinite(w.yaw_deg) || !std::isfinite(w.hold) || w.hold < 0.0) {
      throw core::ParameterError("waypoint path: waypoint " + std::to_string(i) +
                                 " has a non-finite value or a negative hold");
    }
    if (!knots_.empty() && !(w.t > knots_.back().t)) {
      throw core::ParameterError("waypoint path: waypoint " + std::to_string(i) + " at t = " +
                                 std::to_string(w.t) + " s does not come after the previous one (" +
                                 std::to_string(knots_.back().t) + " s, hold included)");
    }
    const PlanarPose p{w.x, w.y, w.yaw_deg * kDegToRad};
    knots_.push_back({w.t, p, {}});
    fixed.push_back(w.stop || w.hold > 0.0);
    if (w.hold > 0.0) {
      knots_.push_back({w.t + w.hold, p, {}});
      fixed.push_back(true);
    }
  }
  const std::size_t n = knots_.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (k == 0 || k + 1 == n || fixed[k]) continue;  // zero velocity
    knots_[k].v = lerpVelocity(knots_[k - 1].p, knots_[k + 1].p, knots_[k + 1].t - knots_[k - 1].t);
  }
}

double WaypointPath::begin() const { return knots_.empty() ? 0.0 : knots_.front().t; }
double WaypointPath::end() const { return knots_.empty() ? 0.0 : knots_.back().t; }

std::size_t WaypointPath::segment(double t) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t,
                                   [](double value, const Knot& k) { return value < k.t; });
  const std::size_t k = static_cast<std::size_t>(it - knots_.begin());
  return std::min(k == 0 ? 0 : k - 1, knots_.size() - 2);
}

PlanarPose WaypointPath::at(double t) const {
  if (knots_.empty()) return {};
  if (t <= knots_.front().t || knots_.size() == 1) return knots_.front().p;
  if (t >= knots_.back().t) return knots_.back().p;
  const std::size_t k = segment(t);
  const Knot& a = knots_[k];
  const Knot& b = knots_[k + 1];
  const double h = b.t - a.t, s = (t - a.t) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  auto f = [&](double pa, double va, double pb, double vb) {
    return h00 * pa + h10 * h * va + h01 * pb + h11 * h * vb;
  };
  return {f(a.p.x, a.v.x, b.p.x, b.v.x), f(a.p.y, a.v.y, b.p.y, b.v.y),
          f(a.p.yaw, a.v.yaw, b.p.yaw, b.v.yaw)};
}

PlanarPose WaypointPath::velocity(double t) const {
  if (knots_.size() < 2 || t <= knots_.front().t || t >= knots_.back().t) return {};
  const std::size_t k = segment(t);
  const Knot& a = knots_[k];
  const Knot& b = knots_[k + 1];
  const double h = b.t - a.t, s = (t - a.t) / h;
  const double s2 = s * s;
  // Derivatives of the Hermite basis with respect to s, divided by h for d/dt.
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s,
               d11 = 3 * s2 - 2 * s;
  auto f = [&](double pa, double va, double pb, double vb) {
    return (d00 * pa + d01 * pb) / h + d10 * va + d11 * vb;
  };
  return {f(a.p.x, a.v.x, b.p.x, b.v.x), f(a.p.y, a.v.y, b.p.y, b.v.y),
          f(a.p.yaw, a.v.yaw, b.p.yaw, b.v.yaw)};
}

double DistanceTable::at(double t) const {
  if (d_.empty()) return 0.0;
  const double x = (t - t0_) / kStep;
  if (x <= 0.0) return d_.front();
  const std::size_t i = static_cast<std::size_t>(x);
  if (i + 1 >= d_.size()) return d_.back();
  const double f = x - static_cast<double>(i);
  return d_[i] + f * (d_[i + 1] - d_[i]);
}

}  // namespace tessera::synth
