#include "slam/motion/plane_baseline.h"

#include <string>
#include <unordered_map>

#include "slam/core/error.h"
#include "slam/core/stopwatch.h"
#include "slam/motion/feature_matching.h"
#include "slam/motion/plane_association.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_observations.h"

namespace tessera::motion {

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
  f.features = features;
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
  // Age 1 would repeat the consecutive pair's test.
  if (ring_.size() < 2) return out;
  if (plane_ids.size() != cur.planes.size()) {
    throw core::ParameterError("PlaneBaseline::compare: " + std::to_string(plane_ids.size()) +
                               " plane ids for " + std::to_string(cur.planes.size()) + " planes");
  }
  const Frame& ref = ring_.front();
  out.age = static_cast<int>(ring_.size());
  // The reference plane of every current plane: the one with the same persistent id.
  std::unordered_map<int, int> ref_of_id;
  for (std::size_t j = 0; j < ref.ids.size(); ++j) ref_of_id[ref.ids[j]] = static_cast<int>(j);
  PlaneAssociation assoc;
  assoc.prev_of_cur.assign(cur.planes.size(), -1);
  assoc.jaccard.assign(cur.planes.size(), 0.0);
  for (std::size_t i = 0; i < cur.planes.size(); ++i) {
    const auto it = ref_of_id.find(plane_ids[i]);
    if (it == ref_of_id.end()) continue;
    assoc.prev_of_cur[i] = it->second;
    assoc.jaccard[i] = 1.0;  // tracked over the ring: the plane term applies
  }
  const std::vector<KeypointMatch> matches = matchFeatures(ref.features, cur_features, matching);
  out.matches = static_cast<int>(matches.size());
  const core::Mat3 R = T_ref_cur ? T_ref_cur->rotation() : core::Mat3::Identity();
  const std::vector<PlaneObservation> obs = buildPlaneObservations(
      ref.planes, cur, ref.features, cur_features, matches, assoc, options, R);
  const std::vector<PlaneMotion> motions = estimatePlaneMotions(obs, options, T_ref_cur, parallel);
  out.pairs = RelativeMotionHistory::update(nullptr, obs, motions, 0.0, R, options, parallel);
  out.ms = watch.lap();
  return out;
}

}  // namespace tessera::motion
