#include "slam/motion/plane_baseline.h"

#include <cstring>
#include <string>
#include <unordered_map>

#include "slam/core/error.h"
#include "slam/core/stopwatch.h"
#include "slam/motion/feature_matching.h"
#include "slam/motion/plane_association.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_observations.h"

namespace tessera::motion {

namespace {

// The given rows of a descriptor matrix, in that order (a byte copy per row: Mat::row headers
// cost more than the 32 bytes they copy).
cv::Mat rowsOf(const cv::Mat& descriptors, const std::vector<int>& rows) {
  cv::Mat out(static_cast<int>(rows.size()), descriptors.cols, descriptors.type());
  const std::size_t bytes = descriptors.cols * descriptors.elemSize();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::memcpy(out.ptr(static_cast<int>(r)), descriptors.ptr(rows[r]), bytes);
  }
  return out;
}

// The keypoints on planes (the baseline compares planes only; half of a kitchen frame's
// keypoints are on super-pixels), with their per-plane lists.
FrameFeatures planarFeatures(const FrameFeatures& f, std::size_t planes) {
  FrameFeatures out;
  std::vector<int> keep;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (f.segment[k] >= 0 && static_cast<std::size_t>(f.segment[k]) < planes) {
      keep.push_back(static_cast<int>(k));
    }
  }
  out.descriptors = rowsOf(f.descriptors, keep);
  out.per_plane.resize(planes);
  for (std::size_t r = 0; r < keep.size(); ++r) {
    const std::size_t k = static_cast<std::size_t>(keep[r]);
    out.keypoints.push_back(f.keypoints[k]);
    out.points.push_back(f.points[k]);
    out.covariances.push_back(f.covariances[k]);
    out.segment.push_back(f.segment[k]);
    out.per_plane[static_cast<std::size_t>(f.segment[k])].push_back(static_cast<int>(r));
  }
  return out;
}

}  // namespace

PlaneBaseline::PlaneBaseline(int frames) : frames_(frames) {
  if (frames < 2) {
    throw core::ParameterError("PlaneBaseline: frames must be >= 2, got " + std::to_string(frames));
  }
}

const core::SE3* PlaneBaseline::referencePose() const {
  return ring_.size() >= 2 ? &ring_.front().pose : nullptr;
}

void PlaneBaseline::push(const segment::FrameSegmentation& seg, const FrameFeatures& features,
                         const std::vector<int>& plane_ids, const core::SE3& pose) {
  if (plane_ids.size() != seg.planes.size()) {
    throw core::ParameterError("PlaneBaseline::push: " + std::to_string(plane_ids.size()) +
                               " plane ids for " + std::to_string(seg.planes.size()) + " planes");
  }
  Frame f;
  f.planes.planes = seg.planes;
  f.features = planarFeatures(features, seg.planes.size());
  f.ids = plane_ids;
  f.pose = pose;
  ring_.push_back(std::move(f));
  while (static_cast<int>(ring_.size()) > frames_) ring_.pop_front();
}

PlaneBaseline::Comparison PlaneBaseline::compare(
    const segment::FrameSegmentation& cur, const FrameFeatures& cur_features,
    const std::vector<int>& plane_ids, const std::optional<core::SE3>& T_ref_cur,
    const MatchOptions& matching, const PlaneMotionOptions& options, bool parallel) const {
  core::Stopwatch watch;
  Comparison out;
  if (plane_ids.size() != cur.planes.size()) {
    throw core::ParameterError("PlaneBaseline::compare: " + std::to_string(plane_ids.size()) +
                               " plane ids for " + std::to_string(cur.planes.size()) + " planes");
  }
  // Age 1 would repeat the consecutive pair's test.
  if (ring_.size() < 2) return out;
  const Frame& ref = ring_.front();
  out.age = static_cast<int>(ring_.size());
  const FrameFeatures planar = planarFeatures(cur_features, cur.planes.size());
  // The reference plane of every current plane: the one with the same persistent id.
  std::unordered_map<int, int> ref_of_id;
  for (std::size_t j = 0; j < ref.ids.size(); ++j) ref_of_id[ref.ids[j]] = static_cast<int>(j);
  PlaneAssociation assoc;
  assoc.prev_of_cur.assign(cur.planes.size(), -1);
  assoc.jaccard.assign(cur.planes.size(), 0.0);
  std::vector<KeypointMatch> matches;
  for (std::size_t i = 0; i < cur.planes.size(); ++i) {
    const auto it = ref_of_id.find(plane_ids[i]);
    if (it == ref_of_id.end()) continue;
    // Keypoints only, no plane term: over k frames a segment's extent changes (it grows,
    // shrinks, fuses with a neighbour for some frames), and the plane parameters of a fused
    // segment are not its surface's (the reason of PlaneMotionOptions::min_plane_term_jaccard
    // between consecutive frames). Measured with the plane term (session 25, docs/motion.md):
    // the same separation of the slow starter, lower completeness and static share.
    assoc.prev_of_cur[i] = it->second;
    assoc.jaccard[i] = 0.0;
    const std::vector<int>& mine = planar.per_plane[i];
    const std::vector<int>& theirs = ref.features.per_plane[static_cast<std::size_t>(it->second)];
    if (mine.empty() || theirs.empty()) continue;
    FrameFeatures a, b;  // descriptors only: all the matcher reads
    a.descriptors = rowsOf(ref.features.descriptors, theirs);
    b.descriptors = rowsOf(planar.descriptors, mine);
    for (const KeypointMatch& m : matchFeatures(a, b, matching)) {
      matches.push_back({theirs[static_cast<std::size_t>(m.prev)],
                         mine[static_cast<std::size_t>(m.cur)], m.distance});
    }
  }
  out.matches = static_cast<int>(matches.size());
  const core::Mat3 R = T_ref_cur ? T_ref_cur->rotation() : core::Mat3::Identity();
  const std::vector<PlaneObservation> obs =
      buildPlaneObservations(ref.planes, cur, ref.features, planar, matches, assoc, options, R);
  const std::vector<PlaneMotion> motions = estimatePlaneMotions(obs, options, T_ref_cur, parallel);
  out.pairs = RelativeMotionHistory::update(nullptr, obs, motions, 0.0, R, options, parallel);
  out.ms = watch.lap();
  return out;
}

}  // namespace tessera::motion
