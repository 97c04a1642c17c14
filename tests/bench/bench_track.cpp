// Stage 5 (joint tracking and static/dynamic segmentation) on rendered pairs and on consecutive
// real VGA frames (7-Scenes kitchen, TUM fr1/desk; skipped when the data is absent). The solver
// runs at QVGA with 5 levels. Counters: median ms of the pyramid build (one frame), of the whole
// solve and of every level (l0 = finest), Gauss-Newton iterations, and the error of the
// estimated motion against the ground truth (mm, deg), the static share. Run:
// build/bin/bench_track [TESSERA_TRACK_OPTIONS=options.yaml]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <opencv2/core/utility.hpp>
#include <string>
#include <vector>

#include "datasets/tum_sequence.h"
#include "slam/core/stopwatch.h"
#include "slam/segment/frame_segmenter.h"
#include "slam/track/dense_residuals.h"
#include "slam/track/depth_smoothing.h"
#include "slam/track/joint_tracker.h"
#include "slam/track/segment_motion.h"
#include "tests/track/track_scene.h"

namespace {

using namespace tessera;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Pair {
  track::FramePyramid prev, cur;
  cv::Mat bgr_cur, depth_cur;
  core::Intrinsics K;
  segment::FrameSegmentation seg;
  core::SE3 truth;  // T_prev_cur
  track::SegmentPriors priors;
  std::optional<core::SE3> odometry;
};

std::string dataPath(const std::string& rel) {
  const char* env = std::getenv("TESSERA_DATA");
  const std::string dir = env && *env ? env : TESSERA_SHARED_DATA_DIR;
  return dir + "/" + rel;
}

// Consecutive frame pairs spread over a sequence, prepared once.
const std::vector<Pair>& realPairs(const std::string& folder) {
  static std::map<std::string, std::vector<Pair>> cache;
  auto it = cache.find(folder);
  if (it != cache.end()) return it->second;
  std::vector<Pair>& out = cache[folder];
  const std::string path = dataPath(folder);
  if (!std::filesystem::exists(path)) return out;
  const datasets::TumSequence seq(path);
  const track::TrackOptions o;
  segment::FrameSegmenter segmenter;
  const std::size_t n = seq.size();
  const std::size_t count = std::min<std::size_t>(6, n - 1);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = k * (n - 2) / std::max<std::size_t>(1, count - 1);
    const datasets::TumFrame a = seq.loadFrame(i), b = seq.loadFrame(i + 1);
    Pair p;
    p.K = seq.intrinsics().K;
    p.prev = track::FramePyramid::build(a.rgb, a.depth, p.K, o);
    p.cur = track::FramePyramid::build(b.rgb, b.depth, p.K, o);
    p.bgr_cur = b.rgb;
    p.depth_cur = b.depth;
    p.seg = segmenter.segment(b.rgb, b.depth, p.K);
    if (a.groundtruth && b.groundtruth) p.truth = a.groundtruth->inverse() * *b.groundtruth;
    out.push_back(std::move(p));
  }
  return out;
}

const std::vector<Pair>& renderedPairs(bool big_box) {
  static std::map<bool, std::vector<Pair>> cache;
  auto it = cache.find(big_box);
  if (it != cache.end()) return it->second;
  std::vector<Pair>& out = cache[big_box];
  testing::MultibodyScene scene = big_box ? testing::bigBoxScene() : testing::twoBoxScene();
  if (!big_box) {
    scene.camera_cur =
        scene.camera_prev *
        core::SE3::exp((core::Vec6() << 0.015, -0.008, 0.012, 0.006, 0.012, -0.004).finished());
  }
  const testing::TrackCase c = testing::makeTrackCase(testing::sharedRenderer(), scene);
  Pair p;
  p.prev = c.prev;
  p.cur = c.cur;
  p.bgr_cur = c.pair.cur.bgr;
  p.depth_cur = c.pair.cur.depth;
  p.K = c.pair.K;
  p.seg = c.seg;
  p.truth = c.pair.cameraMotion();
  if (big_box) {
    p.priors = c.priors();
    p.odometry =
        core::SE3::exp((core::Vec6() << 0.004, 0.003, -0.003, 0.003, -0.004, 0.002).finished()) *
        p.truth;
  }
  out.push_back(std::move(p));
  return out;
}

void runTrack(benchmark::State& state, const std::vector<Pair>& pairs, bool estimate_gamma) {
  // Argument: OpenCV threads (1: the CPU column is the whole work; 2: the target machine).
  const int threads_before = cv::getNumThreads();
  cv::setNumThreads(static_cast<int>(state.range(0)));
  struct Restore {
    int n;
    ~Restore() { cv::setNumThreads(n); }
  } restore{threads_before};
  if (pairs.empty()) {
    state.SkipWithError("data folder not found (set TESSERA_DATA)");
    return;
  }
  // TESSERA_TRACK_OPTIONS=file.yaml runs the benchmark with other solver options (tuning).
  const char* yaml = std::getenv("TESSERA_TRACK_OPTIONS");
  track::TrackOptions o =
      yaml && *yaml ? track::TrackOptions::fromYaml(yaml) : track::TrackOptions();
  o.estimate_gamma = estimate_gamma;
  track::JointTracker tracker(o);
  std::vector<double> total, pyramid, gn, terr, rerr, share;
  std::vector<std::vector<double>> levels(static_cast<size_t>(o.pyramid_levels));
  std::size_t k = 0;
  for (auto _ : state) {
    const Pair& p = pairs[k++ % pairs.size()];
    core::Stopwatch sw;
    const track::FramePyramid built = track::FramePyramid::build(p.bgr_cur, p.depth_cur, p.K, o);
    pyramid.push_back(sw.lap());
    benchmark::DoNotOptimize(built.levels());
    track::TrackInput in;
    in.prev = &p.prev;
    in.cur = &p.cur;
    in.segmentation = &p.seg;
    in.priors = p.priors;
    in.odometry = p.odometry;
    in.initial = p.odometry ? *p.odometry : core::SE3();
    const track::TrackResult r = tracker.track(in);
    total.push_back(r.timings.total_ms);
    for (size_t l = 0; l < levels.size() && l < r.timings.level_ms.size(); ++l) {
      levels[l].push_back(r.timings.level_ms[l]);
    }
    gn.push_back(r.gauss_newton_iterations);
    share.push_back(r.static_share);
    terr.push_back(testing::translationError(r.T_prev_cur, p.truth) * 1000.0);
    rerr.push_back(testing::rotationErrorDeg(r.T_prev_cur, p.truth));
  }
  state.counters["pyramid_ms"] = median(pyramid);
  state.counters["track_ms"] = median(total);
  for (size_t l = 0; l < levels.size(); ++l) {
    state.counters["l" + std::to_string(l) + "_ms"] = median(levels[l]);
  }
  state.counters["gn_iter"] = median(gn);
  state.counters["t_err_mm"] = median(terr);
  state.counters["r_err_deg"] = median(rerr);
  state.counters["static_share"] = median(share);
}

void BM_TrackRenderedStatic(benchmark::State& s) { runTrack(s, renderedPairs(false), true); }
void BM_TrackRenderedBigBox(benchmark::State& s) { runTrack(s, renderedPairs(true), true); }
void BM_Track7ScenesKitchen(benchmark::State& s) {
  runTrack(s, realPairs("7scenes-kitchen-1000"), true);
}
void BM_TrackTumFr1Desk(benchmark::State& s) { runTrack(s, realPairs("tum-fr1-desk-9"), true); }
void BM_DenseStatic7ScenesKitchen(benchmark::State& s) {
  runTrack(s, realPairs("7scenes-kitchen-1000"), false);
}
void BM_DenseStaticTumFr1Desk(benchmark::State& s) {
  runTrack(s, realPairs("tum-fr1-desk-9"), false);
}

BENCHMARK(BM_TrackRenderedStatic)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_TrackRenderedBigBox)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Track7ScenesKitchen)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_TrackTumFr1Desk)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_DenseStatic7ScenesKitchen)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);
BENCHMARK(BM_DenseStaticTumFr1Desk)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

namespace {
// One Gauss-Newton pass (warp, residuals, Jacobians, normal equations) over the finest level.
void BM_NormalEquationsPassQvga(benchmark::State& state) {
  const auto& pairs = renderedPairs(false);
  const track::TrackOptions o;
  const auto& p = pairs[0];
  const cv::Mat labels;
  const track::LevelPixels px =
      track::collectPixels(p.prev.level(0), p.cur.level(0), labels, false, o);
  track::Residuals r;
  const int threads = cv::getNumThreads();
  cv::setNumThreads(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const track::NormalEquations ne =
        track::normalEquations(px, p.prev.level(0), p.truth, 0.1, {}, o, &r);
    benchmark::DoNotOptimize(ne.H(0, 0));
  }
  cv::setNumThreads(threads);
  state.counters["pixels"] = px.size();
}
BENCHMARK(BM_NormalEquationsPassQvga)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Residuals only (the gamma step's pass), one thread.
void BM_ResidualPassQvga(benchmark::State& state) {
  const auto& p = renderedPairs(false)[0];
  const track::TrackOptions o;
  const track::LevelPixels px =
      track::collectPixels(p.prev.level(0), p.cur.level(0), cv::Mat(), false, o);
  track::Residuals r;
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  for (auto _ : state) {
    track::computeResiduals(px, p.prev.level(0), p.truth, o, r);
    benchmark::DoNotOptimize(r.geometric.data());
  }
  cv::setNumThreads(threads);
}
BENCHMARK(BM_ResidualPassQvga)->Unit(benchmark::kMillisecond);

// The alignment's depth denoising of one QVGA finest level (track::smoothDepthPairs at the
// default radius), 1 and 2 threads.
void BM_DepthSmoothingQvga(benchmark::State& state) {
  const auto& p = renderedPairs(false)[0];
  const track::TrackOptions o;
  const cv::Mat& depth = p.cur.level(0).depth;
  const int threads = cv::getNumThreads();
  cv::setNumThreads(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const cv::Mat s =
        track::smoothDepthPairs(depth, o.depth_smooth_radius, o.depth_merge_abs, o.depth_merge_rel);
    benchmark::DoNotOptimize(s.data);
  }
  cv::setNumThreads(threads);
}
BENCHMARK(BM_DepthSmoothingQvga)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// Stage 3's dense evidence: every plane's own dense motion (track::estimateSegmentMotions with
// its defaults, levels 2-1), on the rendered big-box pair; argument: OpenCV threads.
void BM_SegmentMotionsBigBox(benchmark::State& state) {
  const auto& p = renderedPairs(true)[0];
  const int P = static_cast<int>(p.seg.planes.size());
  const std::vector<core::SE3> start(static_cast<size_t>(P), p.truth);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const std::vector<track::SegmentMotion> m = track::estimateSegmentMotions(
        p.prev, p.cur, p.seg.segment_labels, P, start, track::TrackOptions{});
    benchmark::DoNotOptimize(m.data());
  }
  cv::setNumThreads(threads);
  state.counters["planes"] = P;
}
BENCHMARK(BM_SegmentMotionsBigBox)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
