#include "slam/segment/region_graph.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "slam/core/error.h"

namespace tessera::segment {

namespace {

// Collects border pairs per unordered label pair, then reduces each pair's gaps to a median.
struct Pair {
  int edge;
  float gap;
  float depth;
};

}  // namespace

struct GraphScratch::Buffers {
  std::vector<std::vector<std::pair<int, int>>> first;
  std::vector<std::pair<int, int>> ends;
  std::vector<Pair> pairs;
  std::vector<int> offset, fill;
  std::vector<float> gaps;
  std::vector<double> depth_sum;
};

GraphScratch::GraphScratch() : buffers(std::make_unique<Buffers>()) {}
GraphScratch::~GraphScratch() = default;
GraphScratch::GraphScratch(GraphScratch&&) noexcept = default;
GraphScratch& GraphScratch::operator=(GraphScratch&&) noexcept = default;

namespace {

class EdgeCollector {
 public:
  EdgeCollector(int nodes, GraphScratch::Buffers& b)
      : first_(b.first), ends_(b.ends), pairs_(b.pairs), b_(b) {
    if (static_cast<int>(first_.size()) < nodes) first_.resize(nodes);
    for (int i = 0; i < nodes; ++i) first_[i].clear();
    ends_.clear();
    pairs_.clear();
  }

  void add(int a, int b, float gap, float depth) {
    if (a > b) std::swap(a, b);
    pairs_.push_back({edgeId(a, b), gap, depth});
  }

  // Edges sorted by (a, b), each with its border count, median gap and mean depth.
  std::vector<RegionEdge> finish() {
    const int ne = static_cast<int>(ends_.size());
    // Counting sort of the pairs by edge id, then a median per contiguous run.
    std::vector<int>& offset = b_.offset;
    offset.assign(ne + 1, 0);
    for (const Pair& p : pairs_) ++offset[p.edge + 1];
    for (int e = 0; e < ne; ++e) offset[e + 1] += offset[e];
    std::vector<float>& gaps = b_.gaps;
    gaps.resize(pairs_.size());
    std::vector<double>& depth_sum = b_.depth_sum;
    depth_sum.assign(ne, 0.0);
    std::vector<int>& fill = b_.fill;
    fill.assign(offset.begin(), offset.end() - 1);
    for (const Pair& p : pairs_) {
      gaps[fill[p.edge]++] = p.gap;
      depth_sum[p.edge] += p.depth;
    }
    std::vector<RegionEdge> edges(ne);
    for (int e = 0; e < ne; ++e) {
      RegionEdge& r = edges[e];
      r.a = ends_[e].first;
      r.b = ends_[e].second;
      r.border = offset[e + 1] - offset[e];
      float* begin = gaps.data() + offset[e];
      float* mid = begin + r.border / 2;
      std::nth_element(begin, mid, begin + r.border);
      r.median_gap = *mid;
      r.mean_depth = depth_sum[e] / r.border;
    }
    std::sort(edges.begin(), edges.end(), [](const RegionEdge& x, const RegionEdge& y) {
      return x.a != y.a ? x.a < y.a : x.b < y.b;
    });
    return edges;
  }

 private:
  // Each node keeps the (neighbour, edge id) list of its larger neighbours: a few entries, so a
  // linear search beats hashing.
  int edgeId(int a, int b) {
    for (const auto& [nb, id] : first_[a]) {
      if (nb == b) return id;
    }
    const int id = static_cast<int>(ends_.size());
    first_[a].push_back({b, id});
    ends_.push_back({a, b});
    return id;
  }

  std::vector<std::vector<std::pair<int, int>>>& first_;
  std::vector<std::pair<int, int>>& ends_;
  std::vector<Pair>& pairs_;
  GraphScratch::Buffers& b_;
};

float distance3(const cv::Vec3f& p, const cv::Vec3f& q) {
  const cv::Vec3f d = p - q;
  return std::sqrt(d.dot(d));
}

void checkLabels(const cv::Mat& labels, const OrganizedCloud& cloud) {
  if (labels.type() != CV_32SC1 || labels.size() != cloud.xyz.size()) {
    throw core::ParameterError("segment: label image must be CV_32SC1 of the cloud's size");
  }
}

}  // namespace

std::vector<std::vector<int>> RegionGraph::adjacency() const {
  std::vector<std::vector<int>> adj(nodes);
  for (const RegionEdge& e : edges) {
    adj[e.a].push_back(e.b);
    adj[e.b].push_back(e.a);
  }
  for (auto& a : adj) std::sort(a.begin(), a.end());
  return adj;
}

const RegionEdge* RegionGraph::find(int a, int b) const {
  if (a > b) std::swap(a, b);
  const auto it = std::lower_bound(edges.begin(), edges.end(), std::pair{a, b},
                                   [](const RegionEdge& e, const std::pair<int, int>& k) {
                                     return e.a != k.first ? e.a < k.first : e.b < k.second;
                                   });
  return it != edges.end() && it->a == a && it->b == b ? &*it : nullptr;
}

RegionGraph buildPlaneGraph(const cv::Mat& labels, int num_planes, const OrganizedCloud& cloud,
                            const SegmentOptions& o, GraphScratch* scratch) {
  checkLabels(labels, cloud);
  const int w = labels.cols, h = labels.rows;
  const int gap = o.planeGraphGapFor(w);
  GraphScratch local;
  EdgeCollector col(num_planes, *(scratch ? scratch : &local)->buffers);
  auto pair = [&](int a, int u, int v, int uu, int vv) {
    const cv::Vec3f& p = cloud.at(u, v);
    const cv::Vec3f& q = cloud.at(uu, vv);
    col.add(a, labels.ptr<int>(vv)[uu], distance3(p, q), 0.5f * (p[2] + q[2]));
  };
  for (int v = 0; v < h; ++v) {
    const int* l = labels.ptr<int>(v);
    const int* below = v + 1 < h ? labels.ptr<int>(v + 1) : nullptr;
    for (int u = 0; u < w; ++u) {
      const int a = l[u];
      if (a < 0) continue;
      // The first plane pixel to the right, at most `gap` non-plane pixels away (the common
      // case, the same plane right next to it, costs one comparison).
      if (u + 1 < w && l[u + 1] != a) {
        for (int k = 1; k <= gap + 1 && u + k < w; ++k) {
          const int b = l[u + k];
          if (b < 0) continue;
          if (b != a) pair(a, u, v, u + k, v);
          break;
        }
      }
      if (below && below[u] != a) {
        for (int k = 1; k <= gap + 1 && v + k < h; ++k) {
          const int b = labels.ptr<int>(v + k)[u];
          if (b < 0) continue;
          if (b != a) pair(a, u, v, u, v + k);
          break;
        }
      }
    }
  }
  RegionGraph g;
  g.nodes = num_planes;
  for (const RegionEdge& e : col.finish()) {
    if (e.border >= o.plane_graph_min_border &&
        e.median_gap < o.plane_graph_gap_abs + o.plane_graph_gap_rel * e.mean_depth) {
      g.edges.push_back(e);
    }
  }
  return g;
}

RegionGraph buildSuperpixelGraph(const cv::Mat& labels, int num_superpixels,
                                 const OrganizedCloud& cloud, GraphScratch* scratch) {
  checkLabels(labels, cloud);
  const int w = labels.cols, h = labels.rows;
  GraphScratch local;
  EdgeCollector col(num_superpixels, *(scratch ? scratch : &local)->buffers);
  for (int v = 0; v < h; ++v) {
    const int* l = labels.ptr<int>(v);
    const int* below = v + 1 < h ? labels.ptr<int>(v + 1) : nullptr;
    for (int u = 0; u < w; ++u) {
      const int a = l[u];
      if (a < 0) continue;
      if (u + 1 < w && l[u + 1] >= 0 && l[u + 1] != a) {
        const cv::Vec3f& p = cloud.at(u, v);
        const cv::Vec3f& q = cloud.at(u + 1, v);
        col.add(a, l[u + 1], distance3(p, q), 0.5f * (p[2] + q[2]));
      }
      if (below && below[u] >= 0 && below[u] != a) {
        const cv::Vec3f& p = cloud.at(u, v);
        const cv::Vec3f& q = cloud.at(u, v + 1);
        col.add(a, below[u], distance3(p, q), 0.5f * (p[2] + q[2]));
      }
    }
  }
  RegionGraph g;
  g.nodes = num_superpixels;
  g.edges = col.finish();
  return g;
}

}  // namespace tessera::segment
