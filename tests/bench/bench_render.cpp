// Cost of one synthetic frame: a room (floor, ceiling, walls), three textured boxes and a capsule
// person, rendered offscreen and all four buffers (colour, depth, instance, surface) read back.
// Real time is reported because llvmpipe rasterises on its own worker threads.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "slam/render/look_at.h"
#include "slam/render/mesh_builders.h"
#include "slam/render/renderer.h"

namespace {

using tessera::core::SE3;
using tessera::core::Vec3;
namespace render = tessera::render;

// Deterministic value-noise-like texture (a hash per 4x4 cell plus a gradient), enough texture
// detail to exercise bilinear sampling everywhere.
cv::Mat makeTexture(int size, std::uint32_t seed) {
  cv::Mat t(size, size, CV_8UC3);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      std::uint32_t h = (static_cast<std::uint32_t>(x / 4) * 73856093u) ^
                        (static_cast<std::uint32_t>(y / 4) * 19349663u) ^ seed;
      h ^= h >> 13;
      h *= 0x5bd1e995u;
      h ^= h >> 15;
      t.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(h & 0xFF), static_cast<uchar>((h >> 8) & 0xFF),
                    static_cast<uchar>((x + y) / 2 % 256));
    }
  }
  return t;
}

std::vector<render::MeshInstance> makeRoomScene() {
  std::vector<render::MeshInstance> scene;
  render::Mesh room = render::makeBox(Vec3(8, 6, 3), 1, 1.0, true);
  room.texture = makeTexture(512, 1);
  scene.push_back({std::make_shared<const render::Mesh>(std::move(room)),
                   SE3(tessera::core::Mat3::Identity(), Vec3(0, 0, 1.5)), 1});
  const Vec3 sizes[3] = {Vec3(0.6, 0.4, 0.5), Vec3(0.8, 0.6, 0.9), Vec3(0.5, 0.5, 1.2)};
  const Vec3 places[3] = {Vec3(1.5, 0.6, 0.25), Vec3(2.2, -1.0, 0.45), Vec3(0.8, -2.0, 0.6)};
  for (int k = 0; k < 3; ++k) {
    render::Mesh box = render::makeBox(sizes[k], static_cast<std::uint16_t>(10 + 6 * k), 0.3);
    box.texture = makeTexture(256, 100u + static_cast<std::uint32_t>(k));
    scene.push_back({std::make_shared<const render::Mesh>(std::move(box)),
                     SE3(Eigen::AngleAxisd(0.4 * k, Vec3::UnitZ()).matrix(), places[k]),
                     static_cast<std::uint16_t>(2 + k)});
  }
  render::Mesh person = render::makeCapsule(0.22, 1.75);
  person.base_color_bgr = cv::Vec3b(60, 80, 150);
  scene.push_back({std::make_shared<const render::Mesh>(std::move(person)),
                   SE3(tessera::core::Mat3::Identity(), Vec3(1.0, 0.0, 0.875)), 5});
  return scene;
}

void renderRoom(benchmark::State& state, double scale, bool empty = false) {
  render::Renderer renderer;
  const auto scene = empty ? std::vector<render::MeshInstance>{} : makeRoomScene();
  const tessera::core::Intrinsics K = tessera::core::Intrinsics().scaled(scale);
  const SE3 T_world_camera =
      render::lookAt(Vec3(-3, 0.5, 1.3), Vec3(1.5, -0.5, 0.7), Vec3::UnitZ());
  render::RenderOutput out;
  renderer.renderInto(scene, T_world_camera, K, render::RenderOptions{}, out);  // upload, JIT
  for (auto _ : state) {
    renderer.renderInto(scene, T_world_camera, K, render::RenderOptions{}, out);
    benchmark::DoNotOptimize(out.depth.data);
  }
  state.counters["px"] = static_cast<double>(K.width) * K.height;
}

void BM_RenderRoomVGA(benchmark::State& state) { renderRoom(state, 1.0); }
void BM_RenderRoomQVGA(benchmark::State& state) { renderRoom(state, 0.5); }
// Fixed cost of a frame: clearing the target and reading the four buffers back.
void BM_RenderEmptyVGA(benchmark::State& state) { renderRoom(state, 1.0, true); }

// Creating a Renderer (context + shader compile) is a one-off cost per generator; measured so
// nobody creates one per frame.
void BM_RendererCreate(benchmark::State& state) {
  for (auto _ : state) {
    render::Renderer renderer;
    benchmark::DoNotOptimize(&renderer);
  }
}

BENCHMARK(BM_RenderRoomVGA)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderRoomQVGA)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderEmptyVGA)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RendererCreate)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
