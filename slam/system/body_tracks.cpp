#include "slam/system/body_tracks.h"

#include <algorithm>
#include <map>
#include <set>

#include "slam/core/error.h"

namespace tessera::system {

namespace {
constexpr int kLastTrackId = 65533;
}

std::vector<int> BodyTrackIds::update(const std::vector<int>& plane_ids,
                                      const std::vector<int>& body_of_plane,
                                      const std::vector<bool>& plane_dynamic,
                                      const std::vector<int>& plane_pixels) {
  const std::size_t n = plane_ids.size();
  if (body_of_plane.size() != n || plane_dynamic.size() != n || plane_pixels.size() != n) {
    throw core::ParameterError("BodyTrackIds::update: per-plane vectors differ in size");
  }
  // Group the dynamic planes by body; a plane without a body is a group of its own (keyed below
  // every body index so the keys never collide).
  std::map<long, std::vector<int>> groups;
  for (std::size_t i = 0; i < n; ++i) {
    if (!plane_dynamic[i]) continue;
    const long key = body_of_plane[i] >= 0 ? body_of_plane[i] : -1 - static_cast<long>(i);
    groups[key].push_back(static_cast<int>(i));
  }
  struct Group {
    std::vector<int> planes;
    long pixels = 0;
    long key = 0;
  };
  std::vector<Group> order;
  for (auto& [key, planes] : groups) {
    Group g;
    g.key = key;
    g.planes = planes;
    for (int p : planes) g.pixels += plane_pixels[p];
    order.push_back(std::move(g));
  }
  std::stable_sort(order.begin(), order.end(), [](const Group& a, const Group& b) {
    return a.pixels != b.pixels ? a.pixels > b.pixels : a.key < b.key;
  });

  std::vector<int> track(n, 0);
  std::set<int> taken;
  for (const Group& g : order) {
    std::map<int, long> votes;
    for (int p : g.planes) {
      const auto it = track_of_plane_id_.find(plane_ids[p]);
      if (it != track_of_plane_id_.end()) votes[it->second] += plane_pixels[p];
    }
    int id = 0;
    long best = -1;
    for (const auto& [candidate, weight] : votes) {  // ascending id: ties go to the older id
      if (taken.count(candidate) == 0 && weight > best) {
        best = weight;
        id = candidate;
      }
    }
    if (id == 0) {
      id = std::min(next_, kLastTrackId);
      if (next_ <= kLastTrackId) ++next_;
    }
    taken.insert(id);
    for (int p : g.planes) {
      track[p] = id;
      track_of_plane_id_[plane_ids[p]] = id;
    }
  }
  return track;
}

}  // namespace tessera::system
