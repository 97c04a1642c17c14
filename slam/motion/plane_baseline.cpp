#include "slam/motion/plane_baseline.h"

#include <cstring>
#include <string>
#include <unordered_map>

#include "slam/core/error.h"
#include "slam/motion/feature_matching.h"
#include "slam/motion/plane_association.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_observations.h"

namespace tessera::motion {

namespace {

// The keypoints on planes (the baseline compares planes only; half of a kitchen frame's
// keypoints are on super-pixels), grouped by plane in FrameFeatures::per_plane's order: each
// plane's descriptors are then one contiguous row range, matched without copying.
FrameFeatures planarFeatures(const FrameFeatures& f, std::size_t planes) {
  if (f.per_plane.size() != planes) {
    throw core::ParameterError("PlaneBaseline: features list keypoints for " +
                               std::to_string(f.per_plane.size()) + " planes, the frame has " +
                               std::to_string(planes));
  }
  std::size_t n = 0;
  for (const std::vector<int>& list : f.per_plane) n += list.size();
  FrameFeatures out;
  out.descriptors.create(static_cast<int>(n), f.descriptors.cols, f.descriptors.type());
  out.per_plane.resize(planes);
  const std::size_t bytes = f.descriptors.cols * f.descriptors.elemSize();
  for (std::size_t p = 0; p < planes; ++p) {
    for (int k : f.per_plane[p]) {
      const std::size_t q = static_cast<std::size_t>(k);
      const int r = static_cast<int>(out.keypoints.size());
      std::memcpy(out.descriptors.ptr(r), f.descriptors.ptr(k), bytes);
      out.keypoints.push_back(f.keypoints[q]);
      out.points.push_back(f.points[q]);
      out.covariances.push_back(f.covariances[q]);
      out.segment.push_back(static_cast<int>(p));
      out.per_plane[p].push_back(r);
    }
  }
  return out;
}

// The descriptor rows of one plane's keypoints (contiguous, see planarFeatures).
cv::Mat planeRows(const FrameFeatures& f, const std::vector<int>& list) {
  return f.descriptors.rowRange(list.front(), list.back() + 1);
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
  // The reference plane of every current plane: the one with the same persistent id; each
  // plane's keypoints are matched against that plane's only.
  std::unordered_map<int, int> ref_of_id;
  for (std::size_t j = 0; j < ref.ids.size(); ++j) ref_of_id[ref.ids[j]] = static_cast<int>(j);
  PlaneAssociation assoc;
  assoc.prev_of_cur.assign(cur.planes.size(), -1);
  std::vector<KeypointMatch> matches;
  for (std::size_t i = 0; i < cur.planes.size(); ++i) {
    const auto it = ref_of_id.find(plane_ids[i]);
    if (it == ref_of_id.end()) continue;
    assoc.prev_of_cur[i] = it->second;
    const std::vector<int>& mine = planar.per_plane[i];
    const std::vector<int>& theirs = ref.features.per_plane[static_cast<std::size_t>(it->second)];
    if (mine.empty() || theirs.empty()) continue;
    const std::vector<KeypointMatch> m =
        matchDescriptors(planeRows(ref.features, theirs), planeRows(planar, mine), matching);
    for (const KeypointMatch& k : m) {
      matches.push_back({theirs.front() + k.prev, mine.front() + k.cur, k.distance});
    }
  }
  out.matches = static_cast<int>(matches.size());
  const core::Mat3 R = T_ref_cur ? T_ref_cur->rotation() : core::Mat3::Identity();
  std::vector<PlaneObservation> obs =
      buildPlaneObservations(ref.planes, cur, ref.features, planar, matches, assoc, options, R);
  // Keypoints only, no plane term: over k frames a segment's extent changes (it grows, shrinks,
  // fuses with a neighbour for some frames), and the plane parameters of a fused segment are
  // not its surface's (between consecutive frames PlaneMotionOptions::min_plane_term_jaccard
  // guards against that). Measured with the plane term (session 25, docs/motion.md): the same
  // separation of the slow starter, lower completeness and static share.
  for (PlaneObservation& o : obs) {
    o.plane_term.reset();
    o.status = classifyObservation(o, options);
  }
  const std::vector<PlaneMotion> motions = estimatePlaneMotions(obs, options, T_ref_cur, parallel);
  out.pairs = RelativeMotionHistory::update(nullptr, obs, motions, 0.0, R, options, parallel);
  return out;
}

}  // namespace tessera::motion
