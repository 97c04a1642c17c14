#pragma once
// Stamped poses and trajectories. Stamps are float64 seconds (TUM stamps such as
// 1305031453.359684 need all 53 bits); poses are camera-to-world unless a caller says otherwise.
#include <cstddef>
#include <optional>
#include <vector>

#include "slam/core/se3.h"

namespace tessera::core {

struct StampedPose {
  double stamp = 0.0;
  SE3 pose;
};

/// A trajectory: poses strictly increasing in stamp (the invariant every metric relies on).
class Trajectory {
 public:
  Trajectory() = default;
  /// Sorts by stamp; for equal stamps the later element wins (the TUM readers' dict semantics).
  static Trajectory fromUnsorted(std::vector<StampedPose> poses);

  /// Appends a pose; throws core::ParameterError unless stamp > back().stamp.
  void push_back(const StampedPose& p);
  void push_back(double stamp, const SE3& pose) { push_back(StampedPose{stamp, pose}); }

  std::size_t size() const { return poses_.size(); }
  bool empty() const { return poses_.empty(); }
  const StampedPose& operator[](std::size_t i) const { return poses_[i]; }
  const StampedPose& front() const { return poses_.front(); }
  const StampedPose& back() const { return poses_.back(); }
  const std::vector<StampedPose>& poses() const { return poses_; }
  std::vector<StampedPose>::const_iterator begin() const { return poses_.begin(); }
  std::vector<StampedPose>::const_iterator end() const { return poses_.end(); }

  std::vector<double> stamps() const;
  /// Index of the pose whose stamp is closest to t (ties: the earlier one). Requires !empty().
  std::size_t closestIndex(double t) const;
  /// Closest pose within max_difference seconds (inclusive), if any.
  std::optional<std::size_t> closestIndexWithin(double t, double max_difference) const;
  /// Pose at time t by interpolation between the neighbours (slerp + linear); nullopt outside
  /// [front, back] or when the neighbours are more than max_gap seconds apart.
  std::optional<SE3> interpolate(double t, double max_gap) const;

  /// Returns T * pose * U for every pose (change of world frame on the left, of body on the right).
  Trajectory transformed(const SE3& left, const SE3& right = SE3()) const;

 private:
  std::vector<StampedPose> poses_;
};

}  // namespace tessera::core
