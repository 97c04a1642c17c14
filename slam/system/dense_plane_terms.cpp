#include "slam/system/dense_plane_terms.h"

#include "slam/track/segment_motion.h"

namespace tessera::system {

int attachDensePlaneTerms(std::vector<motion::PlaneObservation>& obs,
                          const track::FramePyramid& prev, const track::FramePyramid& cur,
                          const segment::FrameSegmentation& seg, const core::SE3& initial,
                          const motion::PlaneMotionOptions& options,
                          const track::TrackOptions& track_options) {
  if (!(options.dense_weight > 0.0)) return 0;
  const int P = static_cast<int>(seg.planes.size());
  // Plane pixels only: segment_labels holds planes 0..P-1, then super-pixels.
  const std::vector<core::SE3> start(static_cast<std::size_t>(P), initial);
  track::SegmentMotionOptions so;
  so.coarsest_level = std::min(so.coarsest_level, std::min(prev.levels(), cur.levels()) - 1);
  const std::vector<track::SegmentMotion> motions =
      track::estimateSegmentMotions(prev, cur, seg.segment_labels, P, start, track_options, so);
  int attached = 0;
  for (int i = 0; i < P && i < static_cast<int>(obs.size()); ++i) {
    motion::PlaneObservation& o = obs[static_cast<std::size_t>(i)];
    o.dense.reset();
    const track::SegmentMotion& m = motions[static_cast<std::size_t>(i)];
    if (m.valid) o.dense = motion::makeDenseMotionTerm(m.T, m.information, options);
    if (o.dense) ++attached;
    o.status = motion::classifyObservation(o, options);
  }
  return attached;
}

}  // namespace tessera::system
