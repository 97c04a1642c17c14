#include "slam/system/dense_plane_terms.h"

#include <algorithm>

#include "slam/track/segment_motion.h"

namespace tessera::system {

void attachDensePlaneTerms(std::vector<motion::PlaneObservation>& obs,
                           const track::FramePyramid& prev, const track::FramePyramid& cur,
                           const segment::FrameSegmentation& seg, const core::SE3& initial,
                           const motion::PlaneMotionOptions& options,
                           const track::TrackOptions& track_options,
                           const std::vector<std::optional<core::SE3>>* previous) {
  if (!(options.dense_weight > 0.0)) return;
  const int P = static_cast<int>(seg.planes.size());
  // Plane pixels only: segment_labels holds planes 0..P-1, then super-pixels.
  const std::vector<core::SE3> start(static_cast<std::size_t>(P), initial);
  // A pyramid shallower than the default levels (TrackOptions::pyramid_levels < 3) runs on
  // the levels it has.
  track::SegmentMotionOptions so;
  so.coarsest_level = std::min(so.coarsest_level, std::min(prev.levels(), cur.levels()) - 1);
  so.finest_level = std::min(so.finest_level, so.coarsest_level);
  so.coarsest_iterations = options.dense_coarsest_iterations;
  so.iterations = options.dense_iterations;
  std::vector<std::optional<core::SE3>> alternatives;
  if (options.dense_previous_start && previous) {
    alternatives.resize(static_cast<std::size_t>(P));
    for (int i = 0; i < P && i < static_cast<int>(obs.size()); ++i) {
      const int j = obs[static_cast<std::size_t>(i)].prev_plane;
      if (j >= 0 && j < static_cast<int>(previous->size())) {
        alternatives[static_cast<std::size_t>(i)] = (*previous)[static_cast<std::size_t>(j)];
      }
    }
  }
  const std::vector<track::SegmentMotion> motions = track::estimateSegmentMotions(
      prev, cur, seg.segment_labels, P, start, track_options, so, alternatives);
  for (int i = 0; i < P && i < static_cast<int>(obs.size()); ++i) {
    motion::PlaneObservation& o = obs[static_cast<std::size_t>(i)];
    const track::SegmentMotion& m = motions[static_cast<std::size_t>(i)];
    if (m.valid) o.dense = motion::makeDenseMotionTerm(m.T, m.information, options);
    o.status = motion::classifyObservation(o, options);
  }
}

std::vector<std::optional<core::SE3>> denseMotions(const motion::MultimotionResult& result) {
  std::vector<std::optional<core::SE3>> out(result.planes.size());
  for (std::size_t i = 0; i < result.planes.size(); ++i) {
    if (result.planes[i].dense) out[i] = result.planes[i].dense->T;
  }
  return out;
}

motion::MultimotionResult segmentMultimotionWithDense(
    const segment::FrameSegmentation& prev, const segment::FrameSegmentation& cur,
    const motion::FrameFeatures& prev_features, const motion::FrameFeatures& cur_features,
    const std::vector<motion::KeypointMatch>& matches, const motion::PlaneAssociation& association,
    const motion::MultimotionOptions& options, const std::optional<core::SE3>& motion_prior,
    const DenseEvidence* dense, const motion::RelativeMotionHistory* history,
    const motion::RelativeMotionHistory* baseline, const motion::StatisticScales& scales) {
  motion::ObservationHook hook;
  if (dense && dense->prev && dense->cur && dense->track_options) {
    hook = [&](std::vector<motion::PlaneObservation>& obs) {
      attachDensePlaneTerms(obs, *dense->prev, *dense->cur, cur, dense->initial, options.plane,
                            *dense->track_options, dense->previous);
    };
  }
  return motion::segmentMultimotion(prev, cur, prev_features, cur_features, matches, association,
                                    options, motion_prior, hook, history, baseline, scales);
}

}  // namespace tessera::system
