// Cost of stages 3-4 per frame on rendered 640x480 pairs: the per-plane motions (eq. 2), the
// whole multimotion segmentation (eq. 3 alternation, grouping, RANSAC priors) and the priors
// alone. Scenes (argument "boxes"): 0 = the two-box scene of the tests (8 planes), 3 and 6 =
// the room corner with 3 / 6 boxes (13 / 18 planes), the camera and some boxes moving; 30 planes
// do not fit into one rendered VGA view at PEAC's 3000 px minimum, so BM_MultimotionSynthetic
// adds 30 synthetic planes. Segmentation, features and matching run once in the setup (other
// stages with their own benchmarks). The ms of each step of the last run are counters
// (MultimotionTimings of that run); the summary of the first run goes to stderr.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <tuple>

#include "slam/motion/feature_matching.h"
#include "slam/motion/multimotion.h"
#include "slam/motion/plane_association.h"
#include "slam/motion/plane_baseline.h"
#include "slam/motion/plane_features.h"
#include "slam/render/look_at.h"
#include "tests/motion/multibody_scene.h"
#include "tests/motion/synthetic_planes.h"

namespace {

using tessera::core::SE3;
using tessera::core::Vec3;
namespace motion = tessera::motion;
namespace testing = tessera::testing;

struct Frame {
  testing::MultibodyPair pair;
  tessera::segment::FrameSegmentation seg_prev, seg_cur;
  motion::FrameFeatures f_prev, f_cur;
  std::vector<motion::KeypointMatch> matches;
  motion::PlaneAssociation association;
  std::vector<motion::PlaneObservation> observations;
};

// The room seen from near a corner (two walls and the floor) with `boxes` boxes on the floor in
// a fan 1.9-3.8 m from the camera, every other one moving (2 cm and 1.5 deg per frame); the
// camera moves 2 cm forward and turns 0.9 deg. 0 boxes: the two-box scene of the tests.
testing::MultibodyScene sceneWith(int boxes) {
  if (boxes == 0) {
    testing::MultibodyScene s = testing::twoBoxScene();
    s.camera_cur = s.camera_prev * SE3(Eigen::AngleAxisd(0.015, Vec3::UnitY()).toRotationMatrix(),
                                       Vec3(0.0, 0.0, 0.02));
    s.boxes[0].pose_cur = testing::moveBox(s.boxes[0].pose_prev, Vec3(0.03, 0.02, 0), 2.0);
    s.boxes[1].pose_cur = testing::moveBox(s.boxes[1].pose_prev, Vec3(-0.02, 0.0, 0), -1.0);
    return s;
  }
  testing::MultibodyScene s;
  std::mt19937 rng(static_cast<unsigned>(boxes));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3 eye(-2.3, -1.6, 1.6), target(1.2, 0.6, 0.5);
  const Vec3 ahead = Vec3(target.x() - eye.x(), target.y() - eye.y(), 0).normalized();
  const Vec3 left = Vec3::UnitZ().cross(ahead).normalized();
  for (int k = 0; k < boxes; ++k) {
    testing::SceneBox b;
    const bool stacked = k % 3 == 2;  // every third box on top of the previous one
    const double h = 0.35 + 0.35 * u(rng);
    b.size = Vec3(0.5 + 0.4 * u(rng), 0.5 + 0.4 * u(rng), h);
    Vec3 c;
    if (stacked) {
      const testing::SceneBox& below = s.boxes.back();
      c = below.pose_prev.translation() + Vec3(0, 0, below.size.z() / 2 + h / 2);
    } else {
      const double bearing = -0.45 + 0.9 * (k + 0.5) / boxes;
      c = eye + (2.0 + 1.8 * u(rng)) * (std::cos(bearing) * ahead + std::sin(bearing) * left);
      c.z() = h / 2;
    }
    b.pose_prev = SE3(Eigen::AngleAxisd(3.0 * u(rng), Vec3::UnitZ()).toRotationMatrix(), c);
    b.pose_cur = k % 2 ? testing::moveBox(b.pose_prev, Vec3(0.02, -0.015, 0), 1.5) : b.pose_prev;
    s.boxes.push_back(b);
  }
  s.camera_prev = tessera::render::lookAt(eye, target, Vec3::UnitZ());
  s.camera_cur = s.camera_prev * SE3(Eigen::AngleAxisd(0.015, Vec3::UnitY()).toRotationMatrix(),
                                     Vec3(0.0, 0.0, 0.02));
  return s;
}

const Frame& frameWith(int boxes) {
  static std::map<int, std::unique_ptr<Frame>> cache;
  auto& slot = cache[boxes];
  if (!slot) {
    static tessera::render::Renderer renderer;
    slot = std::make_unique<Frame>();
    Frame& f = *slot;
    f.pair = testing::renderMultibody(renderer, sceneWith(boxes));
    f.seg_prev = tessera::segment::segmentFrame(f.pair.prev.bgr, f.pair.prev.depth, f.pair.K);
    f.seg_cur = tessera::segment::segmentFrame(f.pair.cur.bgr, f.pair.cur.depth, f.pair.K);
    const motion::FeatureExtractor extractor;
    f.f_prev = extractor.extract(f.pair.prev.bgr, f.pair.prev.depth, f.pair.K, f.seg_prev);
    f.f_cur = extractor.extract(f.pair.cur.bgr, f.pair.cur.depth, f.pair.K, f.seg_cur);
    f.matches = motion::matchFeatures(f.f_prev, f.f_cur);
    f.association = motion::associatePlanes(f.seg_prev, f.seg_cur, f.pair.K);
    f.observations = motion::buildPlaneObservations(f.seg_prev, f.seg_cur, f.f_prev, f.f_cur,
                                                    f.matches, f.association, {});
  }
  return *slot;
}

void sceneCounters(benchmark::State& state, const Frame& f) {
  state.counters["planes"] = static_cast<double>(f.seg_cur.planes.size());
  state.counters["edges"] = static_cast<double>(f.seg_cur.plane_graph.edges.size());
  state.counters["matches"] = static_cast<double>(f.matches.size());
}

void BM_PlaneMotions(benchmark::State& state) {
  const Frame& f = frameWith(static_cast<int>(state.range(0)));
  const bool parallel = state.range(1) != 0;
  for (auto _ : state) {
    auto m = motion::estimatePlaneMotions(f.observations, {}, {}, parallel);
    benchmark::DoNotOptimize(m.data());
  }
  sceneCounters(state, f);
}

void BM_Multimotion(benchmark::State& state) {
  const Frame& f = frameWith(static_cast<int>(state.range(0)));
  motion::MultimotionOptions o;
  o.parallel = state.range(1) != 0;
  motion::MultimotionResult r;
  for (auto _ : state) {
    r = motion::segmentMultimotion(f.seg_prev, f.seg_cur, f.f_prev, f.f_cur, f.matches,
                                   f.association, o);
    benchmark::DoNotOptimize(r.bodies.data());
  }
  sceneCounters(state, f);
  state.counters["bodies"] = static_cast<double>(r.bodies.size());
  state.counters["t_steps"] = r.t_steps;
  state.counters["ms_observations"] = r.timings.observations_ms;
  state.counters["ms_planes"] = r.timings.plane_motion_ms;
  state.counters["ms_joint"] = r.timings.joint_ms;
  state.counters["ms_grouping"] = r.timings.grouping_ms;
  state.counters["ms_priors"] = r.timings.priors_ms;
  state.counters["ms_total"] = r.timings.total_ms;
  static std::map<int, bool> printed;
  if (!printed[static_cast<int>(state.range(0)) * 2 + o.parallel]) {
    printed[static_cast<int>(state.range(0)) * 2 + o.parallel] = true;
    std::fprintf(stderr, "%d boxes, parallel %d:\n%s\n", static_cast<int>(state.range(0)),
                 o.parallel ? 1 : 0, r.summary().c_str());
  }
}

// The RANSAC priors of the bodies of a finished segmentation, alone.
void BM_RigidBodyPriors(benchmark::State& state) {
  const Frame& f = frameWith(static_cast<int>(state.range(0)));
  const motion::MultimotionResult r = motion::segmentMultimotion(
      f.observations, f.seg_cur.plane_graph, motion::MultimotionOptions{});
  const motion::MotionPrior weak = motion::weakMotionPrior({});
  int keypoints = 0;
  for (auto _ : state) {
    keypoints = 0;
    for (std::size_t m = 0; m < r.bodies.size(); ++m) {
      std::vector<const motion::PlaneObservation*> planes;
      for (int i : r.bodies[m].planes) planes.push_back(&f.observations[i]);
      const motion::RigidBodyPrior p =
          motion::estimateRigidBodyPrior(planes, r.planes[r.bodies[m].planes.front()].T, weak,
                                         motion::bodySeed(1, static_cast<int>(m)), {}, {});
      keypoints += p.keypoints;
      benchmark::DoNotOptimize(p.T);
    }
  }
  sceneCounters(state, f);
  state.counters["bodies"] = static_cast<double>(r.bodies.size());
  state.counters["keypoints"] = keypoints;
}

// 30 planes: five copies of a floor + wall + two two-faced boxes, the boxes of each copy moving
// differently, floors chained across copies; 40 keypoint matches on each floor and wall and 15
// on each box face, 700 in all (a VGA frame with 1000 ORB features gives 400-500 matches).
void BM_MultimotionSynthetic(benchmark::State& state) {
  std::mt19937 rng(7);
  std::vector<motion::PlaneObservation> obs;
  tessera::segment::RegionGraph graph;
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  auto patch = [](const Vec3& c, const Vec3& a, const Vec3& b, double h) {
    testing::Patch p;
    p.centre = c;
    p.axis_u = a;
    p.axis_v = b;
    p.half_u = p.half_v = h;
    return p;
  };
  const SE3 Tc = testing::motionOf(0.01, 0, 0.02, 0, 1, 0);
  for (int copy = 0; copy < 5; ++copy) {
    const SE3 Ta = testing::motionOf(0.02 * copy, 0, 0, 0, 0.5 * copy, 0) * Tc;
    const SE3 Tb = testing::motionOf(0, 0, -0.01 * copy, 0, 0, 0) * Tc;
    testing::SyntheticOptions big, box;
    big.keypoints = 40;
    box.keypoints = 15;
    const int base = static_cast<int>(obs.size());
    const std::vector<std::pair<testing::Patch, SE3>> planes{
        {patch(Vec3(0, 0.8, 2.6), X, Z, 1.0), Tc},
        {patch(Vec3(0, -0.2, 3.6), X, Y, 1.0), Tc},
        {patch(Vec3(-0.6, 0.4, 2.0), X, Y, 0.4), Ta},
        {patch(Vec3(-0.2, 0.4, 2.4), Z, Y, 0.4), Ta},
        {patch(Vec3(0.8, 0.45, 2.2), X, Y, 0.35), Tb},
        {patch(Vec3(0.45, 0.45, 2.55), Z, Y, 0.35), Tb}};
    for (std::size_t k = 0; k < planes.size(); ++k) {
      obs.push_back(testing::syntheticObservation(
          planes[k].first, planes[k].second, base + static_cast<int>(k), k < 2 ? big : box, rng));
    }
    for (const auto& [a, b] :
         std::vector<std::pair<int, int>>{{0, 1}, {0, 2}, {0, 3}, {2, 3}, {0, 4}, {0, 5}, {4, 5}}) {
      graph.edges.push_back({base + a, base + b, 100, 0.0, 2.0});
    }
    if (copy > 0) graph.edges.push_back({base - 6, base, 100, 0.0, 2.0});
  }
  graph.nodes = static_cast<int>(obs.size());
  std::sort(graph.edges.begin(), graph.edges.end(),
            [](const auto& x, const auto& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  motion::MultimotionOptions o;
  o.parallel = state.range(0) != 0;
  motion::MultimotionResult r;
  for (auto _ : state) {
    r = motion::segmentMultimotion(obs, graph, o);
    benchmark::DoNotOptimize(r.bodies.data());
  }
  state.counters["planes"] = static_cast<double>(obs.size());
  state.counters["edges"] = static_cast<double>(graph.edges.size());
  state.counters["bodies"] = static_cast<double>(r.bodies.size());
  state.counters["ms_planes"] = r.timings.plane_motion_ms;
  state.counters["ms_joint"] = r.timings.joint_ms;
  state.counters["ms_priors"] = r.timings.priors_ms;
}

// The long baseline (plane_baseline.h) of the current frame against the previous one standing
// in as the reference two frames back (pushed twice): per-plane matching, the keypoint solves
// and the pair statistics, what MultimotionOptions::baseline_frames adds to a frame.
void BM_PlaneBaseline(benchmark::State& state) {
  const Frame& f = frameWith(static_cast<int>(state.range(0)));
  const bool parallel = state.range(1) != 0;
  std::vector<int> ids_prev(f.seg_prev.planes.size()), ids_cur(f.seg_cur.planes.size());
  for (std::size_t j = 0; j < ids_prev.size(); ++j) ids_prev[j] = static_cast<int>(j);
  for (std::size_t i = 0; i < ids_cur.size(); ++i) {
    const int p = f.association.prev_of_cur[i];
    ids_cur[i] = p >= 0 ? p : static_cast<int>(ids_prev.size() + i);  // unmatched: a new id
  }
  motion::PlaneBaseline baseline(10);
  baseline.push(f.seg_prev, f.f_prev, ids_prev, SE3());
  baseline.push(f.seg_prev, f.f_prev, ids_prev, SE3());
  motion::PlaneBaseline::Comparison c;
  for (auto _ : state) {
    c = baseline.compare(f.seg_cur, f.f_cur, ids_cur, f.pair.cameraMotion(), {}, {}, parallel);
    benchmark::DoNotOptimize(c.pairs.planes());
  }
  sceneCounters(state, f);
  state.counters["baseline_matches"] = c.matches;
}

// Args: scene (boxes), parallel (0/1): the three scenes in parallel, the largest also serial.
void sceneArgs(benchmark::internal::Benchmark* b) {
  b->Args({0, 1})->Args({3, 1})->Args({6, 1})->Args({6, 0});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_PlaneMotions)->Apply(sceneArgs);
BENCHMARK(BM_Multimotion)->Apply(sceneArgs);
BENCHMARK(BM_PlaneBaseline)->Apply(sceneArgs);
BENCHMARK(BM_RigidBodyPriors)->Arg(0)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MultimotionSynthetic)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
