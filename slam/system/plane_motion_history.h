#pragma once
// Multi-frame evidence of motion per plane track. One frame pair rarely separates a box moving
// 3-10 mm per frame from the static world: stage 4's per-frame body motions are accurate to a few
// millimetres, about the box's displacement (docs/track.md, "Which IoU"). Over a window of W
// frames the displacement of a moving plane grows like W while the noise of the accumulated
// estimate grows like sqrt(W), so the accumulated displacement of each plane (keyed by its
// persistent plane id) in the world frame is a much stronger test than the frame pair, both
// ways: a plane that stayed put for W frames is evidence for static, one that moved is dynamic.
//
// Per frame k and plane with a measured body motion T_b (egocentric, T_prev_cur) and the
// solver's camera motion T_c, the plane's own motion in the world is
//   M_k = C_{k-1} T_c T_b^-1 C_{k-1}^-1      (identity for a static plane),
// and its accumulated motion over the window A = M_k ... M_{k-W+1}. The statistic is the
// Mahalanobis norm of the displacement of the plane's centroid p, p - A^-1 p, against the sum of
// the per-frame displacement covariances (the body covariance propagated to p, plus a floor).
#include <deque>
#include <unordered_map>
#include <vector>

#include "slam/core/se3.h"

namespace tessera::system {

struct PlaneMotionHistoryOptions {
  /// Frames accumulated (0.5 s at 30 Hz: a box at 10 cm/s moves 5 cm, 4x the accumulated
  /// noise of 2.5 mm per frame; a window much longer mixes a stop with the motion before it).
  int window = 15;
  /// Standard deviation floor of one frame's centroid displacement, m (stage 4's measured
  /// per-frame accuracy on rendered and real pairs, docs/motion.md: 1-4 mm).
  double sigma_floor = 0.0025;
};

class PlaneMotionHistory {
 public:
  explicit PlaneMotionHistory(const PlaneMotionHistoryOptions& o = {}) : opt_(o) {}

  struct Observation {
    int plane_id = -1;         ///< persistent id (motion::PlaneIdTracker)
    core::SE3 T_body;          ///< the body's egocentric motion prior, T_prev_cur
    core::Mat6 covariance;     ///< of xi in exp(xi) T_body (zero: not measured, skipped)
    core::Vec3 centroid_prev;  ///< plane centroid in the previous camera frame, m
  };
  /// Frame k: C_prev = camera-to-world pose of frame k-1, T_c = the solved T_prev_cur. Planes
  /// not observed this frame lose their history (the chain of displacements is broken).
  void update(const std::vector<Observation>& planes, const core::SE3& C_prev,
              const core::SE3& T_c);

  struct Evidence {
    int frames = 0;             ///< frames accumulated (0: no history)
    double d2 = 0.0;            ///< Mahalanobis norm^2 of the accumulated displacement (3 dof)
    double displacement = 0.0;  ///< |p - A^-1 p|, m
  };
  /// Evidence for the plane with this id, its centroid now at `centroid_world`.
  Evidence evidence(int plane_id, const core::Vec3& centroid_world) const;

 private:
  struct Step {
    core::SE3 M;     ///< the plane's motion in the world frame this step
    core::Mat3 cov;  ///< displacement covariance, world frame
  };
  PlaneMotionHistoryOptions opt_;
  std::unordered_map<int, std::deque<Step>> steps_;
};

}  // namespace tessera::system
