// Stage 6 (the background surfel map) on real VGA frames (7-Scenes kitchen; skipped when the data
// is absent): a map fused from 30 frames at their ground-truth poses, then the three per-frame
// operations of a run: render the prediction at a pose, refine the next frame against it, fuse a
// frame. Counters: surfels (stable), the refinement's error against the ground truth (mm, deg)
// and its exposure gain; argument = OpenCV threads. Run: build/bin/bench_map
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <string>
#include <vector>

#include "datasets/tum_sequence.h"
#include "slam/map/model_alignment.h"
#include "slam/map/surfel_map.h"

namespace {

using namespace tessera;

struct Kitchen {
  std::vector<track::FramePyramid> pyramids;
  std::vector<core::SE3> poses;
  map::SurfelMap map;
  bool ok = false;
};

const Kitchen& kitchen() {
  static const Kitchen k = [] {
    Kitchen out;
    const char* env = std::getenv("TESSERA_DATA");
    const std::string dir = env && *env ? env : TESSERA_SHARED_DATA_DIR;
    const std::string path = dir + "/7scenes-kitchen-1000";
    if (!std::filesystem::exists(path)) return out;
    const datasets::TumSequence seq(path);
    const track::TrackOptions o;
    for (std::size_t i = 0; i < 32 && i < seq.size(); ++i) {
      const datasets::TumFrame f = seq.loadFrame(i);
      if (!f.groundtruth) return out;
      out.pyramids.push_back(track::FramePyramid::build(f.rgb, f.depth, seq.intrinsics().K, o));
      out.poses.push_back(*f.groundtruth);
    }
    for (int i = 0; i < 30; ++i) {
      const track::PyramidLevel& L = out.pyramids[static_cast<std::size_t>(i)].level(0);
      out.map.fuse(L, out.poses[static_cast<std::size_t>(i)],
                   cv::Mat(L.depth.size(), CV_32FC1, cv::Scalar(1.0f)), i);
    }
    out.ok = out.pyramids.size() == 32;
    return out;
  }();
  return k;
}

// The kitchen map, or nullptr after marking the benchmark skipped.
const Kitchen* kitchenOrSkip(benchmark::State& state) {
  const Kitchen& k = kitchen();
  if (k.ok) return &k;
  state.SkipWithError("7scenes-kitchen-1000 not found (set TESSERA_DATA)");
  return nullptr;
}

// OpenCV's thread count for one benchmark (the argument), restored afterwards.
class Threads {
 public:
  explicit Threads(int n) : saved_(cv::getNumThreads()) { cv::setNumThreads(n); }
  ~Threads() { cv::setNumThreads(saved_); }
  Threads(const Threads&) = delete;
  Threads& operator=(const Threads&) = delete;

 private:
  int saved_;
};

void BM_MapRenderKitchen(benchmark::State& state) {
  const Kitchen* kp = kitchenOrSkip(state);
  if (!kp) return;
  const Kitchen& k = *kp;
  const Threads threads(static_cast<int>(state.range(0)));
  const core::Intrinsics& K = k.pyramids[30].level(0).K;
  for (auto _ : state) benchmark::DoNotOptimize(k.map.render(k.poses[29], K));
  state.counters["surfels"] = static_cast<double>(k.map.surfels().size());
  state.counters["stable"] = k.map.stableCount();
}

void BM_MapRefineKitchen(benchmark::State& state) {
  const Kitchen* kp = kitchenOrSkip(state);
  if (!kp) return;
  const Kitchen& k = *kp;
  const Threads threads(static_cast<int>(state.range(0)));
  const track::TrackOptions o;
  const track::PyramidLevel& cur = k.pyramids[30].level(0);
  const map::Prediction p = k.map.render(k.poses[29], cur.K);
  const track::PyramidLevel model = track::buildLevel(p.grey, p.depth, cur.K, o);
  const core::SE3 truth = k.poses[29].inverse() * k.poses[30];
  map::RefinementInput in;
  in.model = &model;
  in.cur = &cur;
  in.static_labels = cv::Mat(cur.depth.size(), CV_32SC1, cv::Scalar(0));
  in.initial =
      core::SE3::exp((core::Vec6() << 0.004, -0.003, 0.002, 0.002, -0.003, 0.001).finished()) *
      truth;
  map::RefinementResult r;
  for (auto _ : state) r = map::refineAgainstModel(in, map::MapOptions{}, o);
  const core::SE3 e = truth.inverse() * r.T_prev_cur;
  state.counters["err_mm"] = e.translation().norm() * 1000;
  state.counters["err_deg"] = e.log().tail<3>().norm() * 180.0 / M_PI;
  state.counters["gain"] = r.gain;
  state.counters["applied"] = r.applied;
  state.counters["iterations"] = r.iterations;
}

void BM_MapFuseKitchen(benchmark::State& state) {
  const Kitchen* kp = kitchenOrSkip(state);
  if (!kp) return;
  const Kitchen& k = *kp;
  const Threads threads(static_cast<int>(state.range(0)));
  const track::PyramidLevel& L = k.pyramids[31].level(0);
  const cv::Mat w(L.depth.size(), CV_32FC1, cv::Scalar(1.0f));
  for (auto _ : state) {
    state.PauseTiming();
    map::SurfelMap m = k.map;
    state.ResumeTiming();
    benchmark::DoNotOptimize(m.fuse(L, k.poses[31], w, 31));
  }
}

}  // namespace

BENCHMARK(BM_MapRenderKitchen)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MapRefineKitchen)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MapFuseKitchen)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
