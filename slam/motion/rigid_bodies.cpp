#include "slam/motion/rigid_bodies.h"

#include <algorithm>
#include <iterator>
#include <map>
#include <numeric>
#include <tuple>

#include "slam/core/error.h"

namespace tessera::motion {

namespace {

// Union-find whose root is always the smallest index of its set: the result cannot depend on
// the order of the unions.
class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace

PlaneGrouping groupPlanes(int P, const std::vector<PlaneEdgeScore>& edges,
                          const std::vector<bool>& measured, double threshold, double weak_margin,
                          const MergeCheck& check) {
  if (static_cast<int>(measured.size()) != P) {
    throw core::ParameterError("groupPlanes: measured has the wrong size");
  }
  for (const PlaneEdgeScore& e : edges) {
    if (e.a < 0 || e.b < 0 || e.a >= P || e.b >= P || e.a == e.b) {
      throw core::ParameterError("groupPlanes: edge with an invalid plane index");
    }
  }
  DisjointSets sets(P);
  // 1. Measured planes: connected components of the merged edges, most similar pairs first.
  std::vector<const PlaneEdgeScore*> merged;
  for (const PlaneEdgeScore& e : edges) {
    if (e.score > threshold && measured[e.a] && measured[e.b]) merged.push_back(&e);
  }
  std::sort(merged.begin(), merged.end(), [](const PlaneEdgeScore* x, const PlaneEdgeScore* y) {
    return std::tie(x->f, x->a, x->b) < std::tie(y->f, y->a, y->b);
  });
  std::vector<std::vector<int>> members(P);  // of each root
  for (int i = 0; i < P; ++i) members[i] = {i};
  for (const PlaneEdgeScore* e : merged) {
    const int ra = sets.find(e->a), rb = sets.find(e->b);
    if (ra == rb) continue;
    if (check && !check(members[ra], members[rb])) continue;
    sets.unite(ra, rb);
    const int root = sets.find(ra), other = root == ra ? rb : ra;
    std::vector<int> joined;
    std::merge(members[ra].begin(), members[ra].end(), members[rb].begin(), members[rb].end(),
               std::back_inserter(joined));
    members[root] = std::move(joined);
    members[other].clear();
  }
  // 2. Each weak plane joins the body of its best measured neighbour, (f, -border, index)
  //    smallest, when every other candidate body's best f is weak_margin higher.
  using Key = std::tuple<double, int, int>;       // (f, -border, measured neighbour)
  std::vector<std::map<int, Key>> candidates(P);  // weak plane -> body root -> best key
  for (const PlaneEdgeScore& e : edges) {
    if (!(e.score > threshold) || measured[e.a] == measured[e.b]) continue;
    const int weak = measured[e.a] ? e.b : e.a;
    const int strong = measured[e.a] ? e.a : e.b;
    const Key key{e.f, -e.border, strong};
    auto [it, inserted] = candidates[weak].emplace(sets.find(strong), key);
    if (!inserted && key < it->second) it->second = key;
  }
  std::vector<int> attached(P, -1);
  for (int i = 0; i < P; ++i) {
    if (measured[i] || candidates[i].empty()) continue;
    const Key* best = nullptr;
    for (const auto& [root, key] : candidates[i]) {
      if (!best || key < *best) best = &key;
    }
    bool clear = true;
    for (const auto& [root, key] : candidates[i]) {
      if (&key != best && std::get<0>(key) - std::get<0>(*best) < weak_margin) clear = false;
    }
    if (clear) attached[i] = std::get<2>(*best);
  }
  // 3. The remaining weak planes: components among themselves.
  for (const PlaneEdgeScore& e : edges) {
    if (e.score > threshold && !measured[e.a] && !measured[e.b] && attached[e.a] < 0 &&
        attached[e.b] < 0) {
      sets.unite(e.a, e.b);
    }
  }
  PlaneGrouping g;
  g.body_of_plane.assign(P, -1);
  std::vector<int> body_of_root(P, -1);
  for (int i = 0; i < P; ++i) {
    const int root = sets.find(attached[i] >= 0 ? attached[i] : i);
    // Planes are visited in ascending order, so bodies are created in the order of their
    // smallest plane and every body's list is ascending.
    if (body_of_root[root] < 0) {
      body_of_root[root] = static_cast<int>(g.bodies.size());
      g.bodies.emplace_back();
    }
    g.bodies[body_of_root[root]].push_back(i);
  }
  for (std::size_t b = 0; b < g.bodies.size(); ++b) {
    for (int i : g.bodies[b]) g.body_of_plane[i] = static_cast<int>(b);
  }
  return g;
}

}  // namespace tessera::motion
