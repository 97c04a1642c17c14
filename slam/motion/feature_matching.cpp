#include "slam/motion/feature_matching.h"

#include <cstdint>
#include <cstring>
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
// (in `b`) and of every row of `b` (in `a`); ties go to the lower index. 32-byte ORB rows are
// compared as four 64-bit words (cv::hal::normHamming per pair costs a call and a generic loop);
// other widths go through normHamming.
__attribute__((always_inline)) inline void bestMatchesImpl(const cv::Mat& a, const cv::Mat& b,
                                                           std::vector<Best>& of_a,
                                                           std::vector<Best>& of_b) {
  of_a.assign(a.rows, Best{});
  of_b.assign(b.rows, Best{});
  if (a.cols == 32) {
    std::vector<std::uint64_t> wb(static_cast<std::size_t>(b.rows) * 4);
    for (int j = 0; j < b.rows; ++j)
      std::memcpy(&wb[static_cast<std::size_t>(j) * 4], b.ptr<uchar>(j), 32);
    for (int i = 0; i < a.rows; ++i) {
      std::uint64_t wa[4];
      std::memcpy(wa, a.ptr<uchar>(i), 32);
      Best& bi = of_a[i];
      const std::uint64_t* w = wb.data();
      for (int j = 0; j < b.rows; ++j, w += 4) {
        const int d = __builtin_popcountll(wa[0] ^ w[0]) + __builtin_popcountll(wa[1] ^ w[1]) +
                      __builtin_popcountll(wa[2] ^ w[2]) + __builtin_popcountll(wa[3] ^ w[3]);
        offer(bi, d, j);
        offer(of_b[j], d, i);
      }
    }
    return;
  }
  for (int i = 0; i < a.rows; ++i) {
    const uchar* da = a.ptr<uchar>(i);
    for (int j = 0; j < b.rows; ++j) {
      const int d = cv::hal::normHamming(da, b.ptr<uchar>(j), a.cols);
      offer(of_a[i], d, j);
      offer(of_b[j], d, i);
    }
  }
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
__attribute__((target("popcnt"))) void bestMatchesPopcnt(const cv::Mat& a, const cv::Mat& b,
                                                         std::vector<Best>& of_a,
                                                         std::vector<Best>& of_b) {
  bestMatchesImpl(a, b, of_a, of_b);
}
#endif

void bestMatches(const cv::Mat& a, const cv::Mat& b, std::vector<Best>& of_a,
                 std::vector<Best>& of_b) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  static const bool has_popcnt = __builtin_cpu_supports("popcnt");
  if (has_popcnt) {
    bestMatchesPopcnt(a, b, of_a, of_b);
    return;
  }
#endif
  bestMatchesImpl(a, b, of_a, of_b);
}

}  // namespace

std::vector<KeypointMatch> matchFeatures(const FrameFeatures& prev, const FrameFeatures& cur,
                                         const MatchOptions& opt) {
  return matchDescriptors(prev.descriptors, cur.descriptors, opt);
}

std::vector<KeypointMatch> matchDescriptors(const cv::Mat& prev, const cv::Mat& cur,
                                            const MatchOptions& opt) {
  std::vector<KeypointMatch> matches;
  if (prev.empty() || cur.empty()) return matches;
  std::vector<Best> fwd, bwd;
  bestMatches(cur, prev, fwd, bwd);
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
