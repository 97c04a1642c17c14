#include "slam/map/keyframe_reference.h"

#include "slam/core/error.h"

namespace tessera::map {

KeyframeReference::KeyframeReference(int max_frames) : max_frames_(max_frames) {
  if (max_frames < 1) throw core::ParameterError("KeyframeReference: max_frames must be >= 1");
}

RefinementResult KeyframeReference::refine(RefinementInput in, const core::SE3& reference_pose,
                                           core::SE3& T_prev_cur, const MapOptions& mo,
                                           const track::TrackOptions& o) const {
  if (!valid_) {
    RefinementResult none;
    none.T_prev_cur = T_prev_cur;
    none.message = "no keyframe";
    return none;
  }
  const core::SE3 chain = chainTo(reference_pose);
  in.model = &level_;
  in.initial = chain * T_prev_cur;
  if (in.odometry) in.odometry = chain * *in.odometry;
  in.frame_chain = chain;
  RefinementResult r = refineAgainstModel(in, mo, o);
  if (r.applied) T_prev_cur = core::SE3::fromMatrix((chain.inverse() * r.T_prev_cur).matrix());
  r.T_prev_cur = T_prev_cur;
  return r;
}

core::SE3 KeyframeReference::chainTo(const core::SE3& reference_pose) const {
  return core::SE3::fromMatrix((pose_.inverse() * reference_pose).matrix());
}

void KeyframeReference::advance(const track::PyramidLevel& cur, const core::SE3& pose,
                                bool measured, bool refined) {
  ++age_;
  if (!measured && valid_) return;  // (the first frame is unmeasured and starts the chain)
  if (valid_ && refined && age_ < max_frames_) return;
  level_ = cur;
  pose_ = pose;
  valid_ = true;
  age_ = 0;
}

}  // namespace tessera::map
