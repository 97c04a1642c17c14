#pragma once
// Stage 2c: which plane of the previous frame each plane of the current frame is (METHOD.md):
// candidates have normals within 10 deg and are within 0.1 m of each other's plane; among them
// the largest Jaccard index of the two pixel masks wins. With a motion prior the previous
// planes and masks are first moved into the current camera frame.
#include <optional>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/motion/motion_options.h"
#include "slam/segment/frame_segmentation.h"

namespace tessera::motion {

struct PlaneAssociation {
  /// For every current plane: index of the previous plane, or -1 (a new or unmatched plane).
  std::vector<int> prev_of_cur;
  /// Jaccard index of each accepted match (0 for unmatched).
  std::vector<double> jaccard;
  double ms = 0;
};

/// A plane n.x + d = 0 expressed in another frame: with x_b = T_ba x_a, returns the plane in b.
segment::Plane transformPlane(const segment::Plane& p, const core::SE3& T_ba);

/// Associates the planes of `cur` with those of `prev`. `T_cur_prev` (optional) maps previous
/// camera-frame points into the current camera frame (a motion prior, e.g. odometry); without
/// it the frames are compared as if the camera had not moved, which at 30 Hz is what the paper
/// does. `prev_depth` is needed only with a prior (to warp the previous masks). Matches are
/// one-to-one, accepted greedily by decreasing Jaccard index. Deterministic.
PlaneAssociation associatePlanes(const segment::FrameSegmentation& prev,
                                 const segment::FrameSegmentation& cur, const core::Intrinsics& K,
                                 const AssociationOptions& options = {},
                                 const std::optional<core::SE3>& T_cur_prev = std::nullopt,
                                 const cv::Mat& prev_depth = cv::Mat());

/// Persistent plane ids over a sequence: a matched plane keeps the id of its previous plane, an
/// unmatched one gets the next free id. For overlays and for tracking bodies over time.
class PlaneIdTracker {
 public:
  /// Call once per frame in order; for the first frame pass association = nullptr (all new).
  const std::vector<int>& update(const PlaneAssociation* association, std::size_t num_planes);
  const std::vector<int>& ids() const { return ids_; }

 private:
  std::vector<int> ids_;
  int next_ = 0;
};

}  // namespace tessera::motion
