#include "slam/segment/plane_fragments.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace tessera::segment {

int absorbPlaneFragments(const OrganizedCloud& cloud, const BlockGrid& grid, RefinedLabels& refined,
                         int max_pixels, FragmentScratch* scratch) {
  FragmentScratch local;
  FragmentScratch& sc = scratch ? *scratch : local;
  if (max_pixels <= 0) return 0;
  const int w = cloud.width(), h = cloud.height();
  cv::Mat& labels = refined.labels;
  // Block column and row of every pixel column and row, for the near-plane lookup.
  std::vector<int> block_col(w), block_row(h);
  for (int u = 0; u < w; ++u) block_col[u] = std::min(u / grid.block_size, grid.cols - 1);
  for (int v = 0; v < h; ++v) block_row[v] = std::min(v / grid.block_size, grid.rows - 1);
  // Unlabelled pixels of blocks with no plane block nearby belong to pieces that reach at least
  // a block away from any plane pixel, so they are never a small enclosed speck: they stop a
  // flood instead of being flooded, which keeps the cost to the pixels near planes.
  auto nearPlane = [&](int u, int v) {
    return refined.near_plane[block_row[v] * grid.cols + block_col[u]] != 0;
  };
  auto valid = [&](int u, int v) { return cloud.z.ptr<float>(v)[u] > 0.0f; };
  std::vector<int>& piece_of = sc.piece_of;  // 0 = not visited, else piece id
  piece_of.assign(static_cast<std::size_t>(w) * h, 0);
  std::vector<std::pair<int, int>>& piece = sc.piece;
  std::vector<std::pair<int, int>>& stack = sc.stack;
  int next_piece = 0, absorbed = 0;
  for (int v = 0; v < h; ++v) {
    const int* lrow = labels.ptr<int>(v);
    const float* zrow = cloud.z.ptr<float>(v);
    int* prow = piece_of.data() + static_cast<std::size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      if (lrow[u] >= 0 || !(zrow[u] > 0.0f) || prow[u]) continue;
      const int id = ++next_piece;
      prow[u] = id;
      if (!nearPlane(u, v)) continue;
      // Flood the piece; it qualifies while it meets exactly one plane and nothing else.
      int plane = -1;
      bool enclosed = true;
      piece.clear();
      stack.assign(1, {u, v});
      while (!stack.empty() && enclosed) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        piece.push_back({x, y});
        if (static_cast<int>(piece.size()) > max_pixels) {
          enclosed = false;
          break;
        }
        const std::pair<int, int> nbr[4] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
        for (const auto& [nx, ny] : nbr) {
          if (nx < 0 || ny < 0 || nx >= w || ny >= h || !valid(nx, ny)) continue;
          const int l = labels.ptr<int>(ny)[nx];
          int& p = piece_of[static_cast<std::size_t>(ny) * w + nx];
          if (l >= 0) {
            if (plane == -1) plane = l;
            if (plane != l) enclosed = false;
          } else if (p == 0) {
            p = id;
            if (nearPlane(nx, ny)) {
              stack.push_back({nx, ny});
            } else {
              enclosed = false;
            }
          } else if (p != id) {
            enclosed = false;  // touches another, non-qualifying piece
          }
        }
      }
      if (!enclosed || plane < 0) continue;
      PlaneMoments& m = refined.moments[plane];
      for (const auto& [x, y] : piece) {
        labels.ptr<int>(y)[x] = plane;
        const cv::Vec3f& q = cloud.at(x, y);
        m.add(q[0], q[1], q[2]);
      }
      absorbed += static_cast<int>(piece.size());
    }
  }
  return absorbed;
}

}  // namespace tessera::segment
