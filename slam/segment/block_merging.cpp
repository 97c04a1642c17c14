#include "slam/segment/block_merging.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include "slam/segment/plane_thresholds.h"

namespace tessera::segment {

namespace {

using Candidate = MergeCandidate;

// A popped candidate whose true key grew by less than this factor is merged without going back
// to the heap: regions grow a little between queueing and popping, and re-queueing every such
// candidate doubled the heap traffic for an order that differs only among near-equal keys (the
// merge test itself is always exact).
constexpr float kRekeySlack = 1.25f;

// Min-heap order with a total tie-break, so equal keys pop in the same order on every run.
struct Later {
  bool operator()(const Candidate& x, const Candidate& y) const {
    if (x.mse != y.mse) return x.mse > y.mse;
    if (x.a != y.a) return x.a > y.a;
    return x.b > y.b;
  }
};

// Greedy agglomeration with lazily updated keys. The heap holds one candidate per block-graph
// edge; regions are union-find sets of blocks, so an edge always stands for the two regions its
// blocks currently belong to and adjacency never has to be stored. When a candidate reaches the
// top, the union of its two current regions is tested exactly; if its MSE grew above the next
// key it goes back with the true key, else the regions merge. Keys mostly grow as regions grow,
// so this pops in the order of the eager algorithm (re-key every neighbour after every merge)
// at a fraction of its cost: the eager version spent 10x more time in heap operations.
class Clusterer {
 public:
  Clusterer(const BlockGrid& grid, const SegmentOptions& o, MergeScratch& s)
      : grid_(grid),
        o_(o),
        merge_cos_(cosDeg(o.merge_max_angle_deg)),
        excess_min_pixels_(o.merge_excess_min_pixels * grid.block_size * grid.block_size / 100.0),
        m_(s.moments),
        sse_(s.sse),
        normal_(s.normals),
        normal_stale_(s.stale),
        parent_(s.parent),
        heap_storage_(s.heap) {}

  BlockClustering run(int min_pixels) {
    BlockClustering out;
    const int nb = grid_.cols * grid_.rows;
    m_.resize(nb);
    sse_.resize(nb);
    normal_.resize(nb);
    normal_stale_.assign(nb, 0);
    parent_.resize(nb);
    std::iota(parent_.begin(), parent_.end(), 0);
    for (int b = 0; b < nb; ++b) {
      if (grid_.status[b] != BlockStatus::kPlanar) continue;
      m_[b] = grid_.moments[b];
      sse_[b] = m_[b].n * m_[b].planeMse();
      normal_[b] = grid_.normal[b];
      ++out.initial_nodes;
    }
    // Block graph: 4-neighbours whose normals agree within the depth-dependent init angle.
    std::vector<Candidate>& initial = heap_storage_;
    initial.clear();
    for (int by = 0; by < grid_.rows; ++by) {
      for (int bx = 0; bx < grid_.cols; ++bx) {
        const int a = grid_.index(bx, by);
        if (grid_.status[a] != BlockStatus::kPlanar) continue;
        const int right = bx + 1 < grid_.cols ? a + 1 : -1;
        const int down = by + 1 < grid_.rows ? a + grid_.cols : -1;
        for (int b : {right, down}) {
          if (b < 0 || grid_.status[b] != BlockStatus::kPlanar) continue;
          const double z = 0.5 * (m_[a].sz / m_[a].n + m_[b].sz / m_[b].n);
          if (normal_[a].dot(normal_[b]) < initAngleCos(z, o_)) continue;
          ++out.initial_edges;
          double mse;
          if (acceptable(a, b, mse)) initial.push_back({static_cast<float>(mse), a, b});
        }
      }
    }
    // A binary heap over the scratch vector (std::priority_queue would own a copy).
    std::make_heap(initial.begin(), initial.end(), Later{});
    auto pop = [&] {
      std::pop_heap(initial.begin(), initial.end(), Later{});
      const Candidate c = initial.back();
      initial.pop_back();
      return c;
    };
    auto push = [&](const Candidate& c) {
      initial.push_back(c);
      std::push_heap(initial.begin(), initial.end(), Later{});
    };
    while (!initial.empty()) {
      const Candidate c = pop();
      int ra = find(c.a), rb = find(c.b);
      if (ra == rb) continue;
      if (ra > rb) std::swap(ra, rb);
      double mse;
      if (!acceptable(ra, rb, mse)) continue;
      const float key = static_cast<float>(mse);
      if (key > kRekeySlack * c.mse && !initial.empty() && key > initial.front().mse) {
        push({key, ra, rb});
        continue;
      }
      // The smaller id survives, so numbering does not depend on the merge order's details.
      m_[ra] += m_[rb];
      sse_[ra] = m_[ra].n * mse;
      normal_stale_[ra] = 1;
      parent_[rb] = ra;
      ++out.merges;
    }
    // Regions with enough support, numbered by size (ties: smallest block id first).
    std::vector<int> roots;
    for (int b = 0; b < nb; ++b) {
      if (grid_.status[b] == BlockStatus::kPlanar && find(b) == b && m_[b].n >= min_pixels) {
        roots.push_back(b);
      }
    }
    std::stable_sort(roots.begin(), roots.end(), [&](int x, int y) { return m_[x].n > m_[y].n; });
    std::vector<int> region_of_root(nb, -1);
    for (std::size_t i = 0; i < roots.size(); ++i) {
      region_of_root[roots[i]] = static_cast<int>(i);
      out.regions.push_back(m_[roots[i]]);
    }
    out.block_region.assign(nb, -1);
    for (int b = 0; b < nb; ++b) {
      if (grid_.status[b] == BlockStatus::kPlanar) out.block_region[b] = region_of_root[find(b)];
    }
    return out;
  }

 private:
  int find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }

  // Normal of a region (a root), re-fitted only when asked after a merge changed it.
  const core::Vec3& normal(int r) {
    if (normal_stale_[r]) {
      normal_[r] = m_[r].normal(m_[r].planeMse());
      normal_stale_[r] = 0;
    }
    return normal_[r];
  }

  // The merge test on two roots (mergeAcceptable, with the roots' cached normals).
  bool acceptable(int a, int b, double& mse) {
    return mergeAcceptable(m_[a], sse_[a], normal(a), m_[b], sse_[b], normal(b), o_, merge_cos_,
                           excess_min_pixels_, mse);
  }

  const BlockGrid& grid_;
  const SegmentOptions& o_;
  const double merge_cos_;
  const double excess_min_pixels_;  // merge_excess_min_pixels scaled with the block area
  std::vector<PlaneMoments>& m_;    // per root: moments of the region
  std::vector<double>& sse_;        // per root: n * MSE of the region
  std::vector<core::Vec3>& normal_;
  std::vector<std::uint8_t>& normal_stale_;
  std::vector<int>& parent_;  // union-find over blocks
  std::vector<Candidate>& heap_storage_;
};

}  // namespace

// PEAC's merge test plus ours (block_merging.h).
bool mergeAcceptable(const PlaneMoments& ma, double sse_a, const core::Vec3& na,
                     const PlaneMoments& mb, double sse_b, const core::Vec3& nb,
                     const SegmentOptions& o, double merge_cos, double excess_min_pixels,
                     double& mse) {
  if (na.dot(nb) < merge_cos && normalDetermined(ma, sse_a, o) && normalDetermined(mb, sse_b, o)) {
    return false;
  }
  const PlaneMoments m = ma + mb;
  mse = m.planeMse();
  const double z = m.sz / m.n;
  if (mse > mseThreshold(z, o.mse_sigma, o.mse_eps_merge)) return false;
  if (o.merge_excess_noise_k < 0.0) return true;
  // Small regions are left to T_mse: their excess is dominated by structured noise, and a
  // refused candidate never comes back, so refusing early fragments flat surfaces.
  if (std::min(ma.n, mb.n) < excess_min_pixels) return true;
  const double excess = m.n * mse - sse_a - sse_b;
  const double n_eff = ma.n * mb.n / m.n;
  const double sigma = o.mse_sigma * z * z + o.mse_eps_init;
  const double k = o.merge_excess_noise_k;
  const double noise = 3.0 * k * k * sigma * sigma;
  const double floor = o.merge_excess_rms + o.merge_excess_rms_rel * z * z;
  if (excess <= n_eff * floor * floor + noise) return true;
  // The residual a curved surface adds grows with its curvature times the square of its extent
  // across the curvature; the union's smaller in-plane variance measures that extent (a strip
  // of a cylinder is narrow across its axis).
  const double tau = floor + o.merge_max_curvature * smallerInPlaneVariance(m, mse);
  return excess <= n_eff * tau * tau + noise;
}

// SegmentOptions::merge_angle_min_conditioning: the in-plane spread of the region dominates its
// plane-fit residual, so its normal means something.
bool normalDetermined(const PlaneMoments& m, double sse, const SegmentOptions& o) {
  const double min_ratio = o.merge_angle_min_conditioning;
  if (min_ratio <= 0.0) return true;
  const double mse = sse / m.n;
  return smallerInPlaneVariance(m, mse) >= min_ratio * mse;
}

// The middle eigenvalue of the covariance, given the smallest (lambda): the other two are the
// roots of x^2 - (trace - lambda) x + (M2 - lambda (trace - lambda)), M2 the sum of the
// principal 2x2 minors.
double smallerInPlaneVariance(const PlaneMoments& m, double lambda) {
  const core::Mat3 c = m.covariance();
  const double t = c.trace() - lambda;
  const double m2 = c(0, 0) * c(1, 1) - c(0, 1) * c(0, 1) + c(0, 0) * c(2, 2) - c(0, 2) * c(0, 2) +
                    c(1, 1) * c(2, 2) - c(1, 2) * c(1, 2);
  const double p = m2 - lambda * t;
  return std::max(0.0, 0.5 * (t - std::sqrt(std::max(0.0, t * t - 4.0 * p))));
}

BlockClustering clusterBlocks(const BlockGrid& grid, int min_pixels, const SegmentOptions& o,
                              MergeScratch* scratch) {
  MergeScratch local;
  return Clusterer(grid, o, scratch ? *scratch : local).run(min_pixels);
}

}  // namespace tessera::segment
