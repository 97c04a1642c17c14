// Throughput of the synthetic sequence generator at 640x480: whole frames (render, sensor
// model, PNG encoding and writing of rgb, depth, mask and surface images, on all cores) for two
// presets, and the per-frame cost of each stage alone. The scene set-up (textures, meshes, the
// GL context) is timed separately: it is paid once per sequence.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>

#include "datasets/synth/fast_random.h"
#include "datasets/synth/generator.h"
#include "datasets/synth/presets.h"
#include "datasets/synth/scene_model.h"
#include "datasets/synth/sensor_model.h"
#include "datasets/synth/sequence_writer.h"
#include "slam/render/renderer.h"

namespace {

namespace synth = tessera::synth;
namespace render = tessera::render;

std::string benchDir(const std::string& tag) {
  return (std::filesystem::temp_directory_path() /
          ("tessera-bench-synth-" + tag + "-" + std::to_string(::getpid())))
      .string();
}

// Frames per second of the whole generator, set-up excluded (manual time = generation time
// minus set-up); `setup_s` reports the set-up. 60 frames per iteration.
void BM_GenerateVga(benchmark::State& state, const std::string& preset, bool sensor) {
  synth::Scene scene = synth::makePreset(preset);
  scene.sensor_enabled = sensor;
  const std::string dir = benchDir(preset);
  double setup = 0.0;
  int frames = 0;
  for (auto _ : state) {
    synth::GeneratorOptions opt;
    opt.out_dir = dir;
    opt.frames = 60;
    const synth::GenerationResult r = synth::generateSequence(scene, opt);
    state.SetIterationTime(r.seconds - r.setup_seconds);
    setup += r.setup_seconds;
    frames += r.frames;
  }
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["setup_s"] = setup / static_cast<double>(state.iterations());
  std::filesystem::remove_all(dir);
}
BENCHMARK_CAPTURE(BM_GenerateVga, push_clear, std::string("push-clear"), true)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK_CAPTURE(BM_GenerateVga, walking, std::string("walking"), true)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK_CAPTURE(BM_GenerateVga, push_clear_ideal, std::string("push-clear"), false)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

/// One rendered VGA frame of push-clear at t = 5 s.
struct Frame {
  synth::Scene scene = synth::makePreset("push-clear");
  synth::SceneModel model{scene, 0};
  render::Renderer renderer;
  std::vector<render::MeshInstance> instances;
  render::RenderOutput out;
  Frame() {
    model.instancesAt(5.0, instances);
    renderer.renderInto(instances, model.cameraPose(5.0), model.intrinsics(), {}, out);
  }
};

Frame& frame() {
  static Frame f;
  return f;
}

void BM_RenderVga(benchmark::State& state) {
  Frame& f = frame();
  for (auto _ : state) {
    f.model.instancesAt(5.0, f.instances);
    f.renderer.renderInto(f.instances, f.model.cameraPose(5.0), f.model.intrinsics(), {}, f.out);
    benchmark::DoNotOptimize(f.out.depth.data);
  }
}
BENCHMARK(BM_RenderVga)->Unit(benchmark::kMillisecond)->UseRealTime();

// The sensor model on one frame: depth (lateral jitter, shadows, axial noise, quantisation,
// range) and colour (exposure gain, noise); the copies of the ideal images are included.
void BM_SensorModelVga(benchmark::State& state) {
  Frame& f = frame();
  synth::SensorOptions o;
  o.grazing_dropout = false;  // the generator's normals are not part of the sensor model
  const synth::SensorModel sensor(o);
  std::uint64_t seed = 1;
  cv::Mat depth, rgb;
  for (auto _ : state) {
    f.out.depth.copyTo(depth);
    f.out.rgb.copyTo(rgb);
    sensor.applyDepth(depth, cv::Mat(), f.model.intrinsics(), seed);
    sensor.applyColour(rgb, seed + 1, 1.01);
    seed += 2;
    benchmark::DoNotOptimize(depth.data);
  }
}
BENCHMARK(BM_SensorModelVga)->Unit(benchmark::kMillisecond);

// Cost of one standard normal variate: the old std::normal_distribution on mt19937_64 against
// the ziggurat on SplitMix64 (fast_random.h).
void BM_NormalStd(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  double sum = 0.0;
  for (auto _ : state) sum += normal(rng);
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_NormalStd);
void BM_NormalZiggurat(benchmark::State& state) {
  synth::SplitMix64 rng(1);
  const synth::Ziggurat normal;
  double sum = 0.0;
  for (auto _ : state) sum += normal(rng);
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_NormalZiggurat);

// The four PNGs of a frame at compression state.range(0): -1 = synth::kPngFast (SUB filter,
// zlib level 1, RLE), 1 = zlib level 1 with libpng's adaptive filters (the former default).
void BM_PngEncodeVga(benchmark::State& state) {
  Frame& f = frame();
  cv::Mat rgb = f.out.rgb.clone();
  synth::SensorModel().applyColour(rgb, 1, 1.0);  // noisy like a generated frame
  cv::Mat depth = f.out.depth.clone(), depth16;
  synth::SensorModel().applyDepth(depth, cv::Mat(), f.model.intrinsics(), 2);
  depth.convertTo(depth16, CV_16U, 5000.0);
  std::vector<uchar> buf;
  const int level = static_cast<int>(state.range(0));
  const std::vector<int> params = level == synth::kPngFast
                                      ? std::vector<int>{}
                                      : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, level};
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const cv::Mat* m : {&rgb, &depth16, &f.out.instance, &f.out.surface}) {
      cv::imencode(".png", *m, buf, params);
      bytes += buf.size();
    }
  }
  state.counters["kB_per_frame"] = static_cast<double>(bytes) / 1024.0;
}
BENCHMARK(BM_PngEncodeVga)->Arg(synth::kPngFast)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
