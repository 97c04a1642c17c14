#pragma once
// Persistent track ids of the dynamic planar rigid bodies, for the label images (docs/labels.md:
// 1..65533 = a dynamic planar object). A body's id follows its planes: every plane carries a
// persistent id (motion::PlaneIdTracker, from plane association between consecutive frames), and
// a dynamic body takes the track id its dynamic planes had, by pixel-weighted vote. This keeps
// one id while a box is seen moving, through changes of its plane set (a face appears, another
// is lost), and when it stops and restarts (the plane keeps its id while it is matched). Stage 7
// (object tracking with re-identification) will replace it; this is the labelling rule until then.
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace tessera::system {

class BodyTrackIds {
 public:
  /// Per current plane: persistent plane id, body index (-1 = no body: the plane is its own
  /// body), dynamic flag and pixel count. Returns the track id per plane (0 for static planes).
  /// Bodies are served by decreasing dynamic pixel count; a body whose voted id was already
  /// taken this frame, or that has no vote, gets a new id. Ids run 1..65533 and then saturate at
  /// 65533 (65534 is reserved for dynamic non-planar pixels). Deterministic.
  std::vector<int> update(const std::vector<int>& plane_ids, const std::vector<int>& body_of_plane,
                          const std::vector<bool>& plane_dynamic,
                          const std::vector<int>& plane_pixels);

  /// Ids handed out so far.
  int count() const { return next_ - 1; }

 private:
  std::unordered_map<int, int> track_of_plane_id_;
  int next_ = 1;
};

}  // namespace tessera::system
