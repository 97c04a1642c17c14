#include "slam/core/trajectory.h"

#include <algorithm>
#include <cmath>

#include "slam/core/error.h"

namespace tessera::core {

Trajectory Trajectory::fromUnsorted(std::vector<StampedPose> poses) {
  // Stable sort keeps file order among equal stamps, so the last of a run is the later line.
  const auto by_stamp = [](const StampedPose& a, const StampedPose& b) { return a.stamp < b.stamp; };
  if (!std::is_sorted(poses.begin(), poses.end(), by_stamp)) {
    std::stable_sort(poses.begin(), poses.end(), by_stamp);
  }
  Trajectory t;
  t.poses_.reserve(poses.size());
  for (const auto& p : poses) {
    if (!t.poses_.empty() && t.poses_.back().stamp == p.stamp) {
      t.poses_.back() = p;
    } else {
      t.poses_.push_back(p);
    }
  }
  return t;
}

void Trajectory::push_back(const StampedPose& p) {
  if (!poses_.empty() && !(p.stamp > poses_.back().stamp)) {
    throw ParameterError("Trajectory::push_back: stamps must increase strictly");
  }
  poses_.push_back(p);
}

std::vector<double> Trajectory::stamps() const {
  std::vector<double> s(poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) s[i] = poses_[i].stamp;
  return s;
}

std::size_t Trajectory::closestIndex(double t) const {
  auto it = std::lower_bound(poses_.begin(), poses_.end(), t,
                             [](const StampedPose& p, double v) { return p.stamp < v; });
  if (it == poses_.begin()) return 0;
  if (it == poses_.end()) return poses_.size() - 1;
  const std::size_t hi = static_cast<std::size_t>(it - poses_.begin());
  const std::size_t lo = hi - 1;
  return (std::abs(poses_[hi].stamp - t) < std::abs(poses_[lo].stamp - t)) ? hi : lo;
}

std::optional<std::size_t> Trajectory::closestIndexWithin(double t, double max_difference) const {
  if (poses_.empty()) return std::nullopt;
  const std::size_t i = closestIndex(t);
  if (std::abs(poses_[i].stamp - t) <= max_difference) return i;
  return std::nullopt;
}

std::optional<SE3> Trajectory::interpolate(double t, double max_gap) const {
  if (poses_.empty() || t < poses_.front().stamp || t > poses_.back().stamp) return std::nullopt;
  auto it = std::lower_bound(poses_.begin(), poses_.end(), t,
                             [](const StampedPose& p, double v) { return p.stamp < v; });
  if (it->stamp == t) return it->pose;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  if (b.stamp - a.stamp > max_gap) return std::nullopt;
  return core::interpolate(a.pose, b.pose, (t - a.stamp) / (b.stamp - a.stamp));
}

Trajectory Trajectory::transformed(const SE3& left, const SE3& right) const {
  Trajectory out;
  out.poses_.reserve(poses_.size());
  for (const auto& p : poses_) out.poses_.push_back({p.stamp, left * p.pose * right});
  return out;
}

}  // namespace tessera::core
