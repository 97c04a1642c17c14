// The per-frame pipeline (slam/system) end to end, per stage: a synthetic preset at VGA with
// its odometry prior (push-clear, 40 frames, two moving stacks and a person) and real frames
// (7-Scenes kitchen, TUM fr1/desk 9 frames; skipped with a message when absent). One benchmark
// iteration = one frame; the System runs over the frames in order and starts afresh at the end
// of the sequence (outside the timing), so every iteration is a steady-state frame t >= 1.
// Counters: mean ms per stage per frame. BM_Features*: stage 2a alone (CPU column), keypoints per
// frame. BM_RepeatedFrameCheck: what skip_repeated_frames adds per frame. Run:
// build/bin/bench_pipeline
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <string>
#include <vector>

#include "datasets/synth/generator.h"
#include "datasets/synth/presets.h"
#include "datasets/tum_sequence.h"
#include "datasets/tum_trajectory.h"
#include "slam/motion/plane_features.h"
#include "slam/segment/frame_segmenter.h"
#include "slam/system/repeated_frame.h"
#include "slam/system/system.h"

namespace {

using namespace tessera;

struct Sequence {
  std::vector<datasets::TumFrame> frames;
  std::vector<core::SE3> prior;  // empty for real data
  core::Intrinsics K;
  std::string missing;  // why the sequence is not available
};

std::string dataPath(const std::string& rel) {
  const char* env = std::getenv("TESSERA_DATA");
  const std::string dir = env && *env ? env : TESSERA_SHARED_DATA_DIR;
  return dir + "/" + rel;
}

const Sequence& synthetic() {
  static const Sequence s = [] {
    Sequence q;
    synth::Scene scene = synth::makePreset("push-clear");
    synth::GeneratorOptions opt;
    opt.out_dir = (std::filesystem::temp_directory_path() / "tessera-bench-pipeline").string();
    opt.frames = 40;
    synth::generateSequence(scene, opt);
    const datasets::TumSequence seq(opt.out_dir);
    for (std::size_t i = 0; i < seq.size(); ++i) q.frames.push_back(seq.loadFrame(i));
    for (const auto& p : datasets::readTumTrajectory(opt.out_dir + "/prior/drift-0.07.txt")) {
      q.prior.push_back(p.pose);
    }
    q.K = seq.intrinsics().K;
    return q;
  }();
  return s;
}

const Sequence& real(const std::string& folder, std::size_t max_frames) {
  static std::map<std::string, Sequence> cache;
  auto it = cache.find(folder);
  if (it != cache.end()) return it->second;
  Sequence& q = cache[folder];
  const std::string path = dataPath(folder);
  if (!std::filesystem::exists(path)) {
    q.missing = path + " not found (set TESSERA_DATA)";
    return q;
  }
  const datasets::TumSequence seq(path);
  for (std::size_t i = 0; i < std::min(seq.size(), max_frames); ++i) {
    q.frames.push_back(seq.loadFrame(i));
  }
  q.K = seq.intrinsics().K;
  return q;
}

void runPipeline(benchmark::State& state, const Sequence& s, system::Variant variant) {
  if (!s.missing.empty()) {
    state.SkipWithError(s.missing.c_str());
    return;
  }
  system::SystemOptions o;
  o.variant = variant;
  std::unique_ptr<system::System> slam;
  std::size_t next = 0;
  auto feed = [&](std::size_t i) {
    system::FrameInput in;
    in.bgr = s.frames[i].rgb;
    in.depth = s.frames[i].depth;
    in.stamp = s.frames[i].stamp;
    if (!s.prior.empty()) in.odometry = s.prior[i];
    return slam->track(in);
  };
  std::map<std::string, double> sums;
  std::size_t frames = 0;
  for (auto _ : state) {
    if (!slam || next == s.frames.size()) {
      state.PauseTiming();
      slam = std::make_unique<system::System>(o, s.K);
      feed(0);
      next = 1;
      state.ResumeTiming();
    }
    const system::FrameResult r = feed(next++);
    for (const auto& [name, ms] : r.timings.named()) sums[name] += ms;
    ++frames;
  }
  for (const auto& [name, sum] : sums)
    state.counters[name + "_ms"] = sum / std::max<std::size_t>(frames, 1);
}

void BM_Synthetic(benchmark::State& state, system::Variant v) {
  runPipeline(state, synthetic(), v);
}
void BM_Kitchen(benchmark::State& state, system::Variant v) {
  runPipeline(state, real("7scenes-kitchen-1000", 60), v);
}
void BM_Fr1Desk(benchmark::State& state, system::Variant v) {
  runPipeline(state, real("tum-fr1-desk-9", 9), v);
}

// Stage 2a alone (FeatureExtractor::extract = the ORB pass + attach) on every frame of a
// sequence, segmented once outside the timing; one OpenCV thread, so the CPU column is the
// stage's own cost, which a loaded machine inflates far less than the wall time.
void runFeatures(benchmark::State& state, const Sequence& s) {
  if (!s.missing.empty()) {
    state.SkipWithError(s.missing.c_str());
    return;
  }
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  segment::FrameSegmenter segmenter;
  std::vector<segment::FrameSegmentation> segs(s.frames.size());
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    segmenter.segment(s.frames[i].rgb, s.frames[i].depth, s.K, segs[i]);
  }
  const motion::FeatureExtractor extractor;
  std::size_t i = 0, keypoints = 0, n = 0;
  for (auto _ : state) {
    const datasets::TumFrame& f = s.frames[i % s.frames.size()];
    const motion::FrameFeatures features =
        extractor.extract(f.rgb, f.depth, s.K, segs[i % s.frames.size()]);
    benchmark::DoNotOptimize(features.keypoints.data());
    keypoints += features.size();
    ++n;
    ++i;
  }
  state.counters["keypoints"] = n ? static_cast<double>(keypoints) / n : 0;
  cv::setNumThreads(threads);
}

void BM_FeaturesSynthetic(benchmark::State& state) { runFeatures(state, synthetic()); }
void BM_FeaturesKitchen(benchmark::State& state) {
  runFeatures(state, real("7scenes-kitchen-1000", 60));
}

// What skip_repeated_frames costs per frame: RepeatedFrameDetector::next as System::track calls
// it (the colour and depth comparisons against the previous input frame and the copies that
// keep it). Equal images (the worst case: every byte compared) and alternating different ones
// (the usual case: the first row differs).
void BM_RepeatedFrameCheck(benchmark::State& state, bool equal) {
  const Sequence& s = synthetic();
  system::RepeatedFrameDetector repeats;
  std::size_t i = 0;
  for (auto _ : state) {
    const datasets::TumFrame& f = s.frames[equal ? 0 : i++ % 2];
    benchmark::DoNotOptimize(repeats.next(f.rgb, f.depth));
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_RepeatedFrameCheck, equal, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_RepeatedFrameCheck, different, false)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FeaturesSynthetic)->Unit(benchmark::kMillisecond)->Iterations(80);
BENCHMARK(BM_FeaturesKitchen)->Unit(benchmark::kMillisecond)->Iterations(120);

using tessera::system::Variant;
BENCHMARK_CAPTURE(BM_Synthetic, ours_prior, Variant::kOursPrior)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(39);
BENCHMARK_CAPTURE(BM_Synthetic, dense_static, Variant::kDenseStatic)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(39);
BENCHMARK_CAPTURE(BM_Synthetic, sf_like, Variant::kSfLike)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(39);
BENCHMARK_CAPTURE(BM_Synthetic, opencv_rgbd, Variant::kOpenCvRgbd)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(39);
BENCHMARK_CAPTURE(BM_Synthetic, opencv_rgbdicp, Variant::kOpenCvRgbdIcp)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(39);
BENCHMARK_CAPTURE(BM_Kitchen, ours, Variant::kOurs)->Unit(benchmark::kMillisecond)->Iterations(59);
BENCHMARK_CAPTURE(BM_Kitchen, opencv_rgbd, Variant::kOpenCvRgbd)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(59);
BENCHMARK_CAPTURE(BM_Fr1Desk, ours, Variant::kOurs)->Unit(benchmark::kMillisecond)->Iterations(8);
BENCHMARK_CAPTURE(BM_Fr1Desk, opencv_rgbd, Variant::kOpenCvRgbd)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(8);

BENCHMARK_MAIN();
