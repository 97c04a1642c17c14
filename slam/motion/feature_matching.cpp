#include "slam/motion/feature_matching.h"

#include <opencv2/core/hal/hal.hpp>

namespace tessera::motion {

namespace {

struct Best {
  int index = -1;
  int d1 = 1 << 30;  // best distance
  int d2 = 1 << 30;  // second best
};

void offer(Best& best, int d, int index) {
  if (d < best.d1) {
    best.d2 = best.d1;
    best.d1 = d;
    best.index = index;
  } else if (d < best.d2) {
    best.d2 = d;
  }
}

// One pass over all descriptor pairs gives the best and second-best partner of every row of `a`
// (in `b`) and of every row of `b` (in `a`); ties go to the lower index.
void bestMatches(const cv::Mat& a, const cv::Mat& b, std::vector<Best>& of_a, std::vector<Best>& of_b) {
  of_a.assign(a.rows, Best{});
  of_b.assign(b.rows, Best{});
  for (int i = 0; i < a.rows; ++i) {
    const uchar* da = a.ptr<uchar>(i);
    for (int j = 0; j < b.rows; ++j) {
      const int d = cv::hal::normHamming(da, b.ptr<uchar>(j), a.cols);
      offer(of_a[i], d, j);
      offer(of_b[j], d, i);
    }
  }
}

}  // namespace

std::vector<KeypointMatch> matchFeatures(const FrameFeatures& prev, const FrameFeatures& cur,
                                         const MatchOptions& opt) {
  std::vector<KeypointMatch> matches;
  if (prev.descriptors.empty() || cur.descriptors.empty()) return matches;
  std::vector<Best> fwd, bwd;
  bestMatches(cur.descriptors, prev.descriptors, fwd, bwd);
  for (int i = 0; i < static_cast<int>(fwd.size()); ++i) {
    const Best& b = fwd[i];
    if (b.index < 0 || b.d1 > opt.max_hamming) continue;
    if (b.d2 < (1 << 30) && b.d1 >= opt.ratio * b.d2) continue;
    if (opt.cross_check && bwd[b.index].index != i) continue;
    matches.push_back({b.index, i, b.d1});
  }
  return matches;
}

}  // namespace tessera::motion
