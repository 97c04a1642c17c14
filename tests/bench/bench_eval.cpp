// ATE + RPE on the fr2/desk pair (20957 ground-truth poses, 2893 estimated), the benchmark the
// TUM scripts take ~17 s and evo 0.74 s for (ATE alone). Run: build/bin/bench_eval
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "datasets/tum_trajectory.h"
#include "eval/ate.h"
#include "eval/rpe.h"

namespace {

std::string dataPath(const std::string& rel) {
  const char* env = std::getenv("TESSERA_DATA");
  const std::string dir = env && *env ? env : TESSERA_SHARED_DATA_DIR;
  return dir + "/" + rel;
}

struct Pair {
  tessera::core::Trajectory gt, est;
  bool ok = false;
  Pair() {
    const std::string g = dataPath("trajectories/fr2_desk_groundtruth.txt");
    const std::string e = dataPath("trajectories/fr2_desk_ORB.txt");
    if (!std::filesystem::exists(g) || !std::filesystem::exists(e)) return;
    gt = tessera::datasets::readTumTrajectory(g);
    est = tessera::datasets::readTumTrajectory(e);
    ok = true;
  }
};

const Pair& pair() {
  static const Pair p;
  return p;
}

void skipIfMissing(benchmark::State& state) {
  if (!pair().ok) state.SkipWithError("shared data trajectories/fr2_desk_*.txt not found (set TESSERA_DATA)");
}

void BM_ReadBothFiles(benchmark::State& state) {
  skipIfMissing(state);
  for (auto _ : state) {
    auto g = tessera::datasets::readTumTrajectory(dataPath("trajectories/fr2_desk_groundtruth.txt"));
    auto e = tessera::datasets::readTumTrajectory(dataPath("trajectories/fr2_desk_ORB.txt"));
    benchmark::DoNotOptimize(g.size() + e.size());
  }
}

void BM_AteTum(benchmark::State& state) {
  skipIfMissing(state);
  for (auto _ : state) benchmark::DoNotOptimize(tessera::eval::computeAte(pair().gt, pair().est).stats.rmse);
}

void BM_AteEvo(benchmark::State& state) {
  skipIfMissing(state);
  tessera::eval::AteOptions o;
  o.mode = tessera::eval::Mode::kEvo;
  for (auto _ : state) benchmark::DoNotOptimize(tessera::eval::computeAte(pair().gt, pair().est, o).stats.rmse);
}

void BM_RpeTum1s(benchmark::State& state) {
  skipIfMissing(state);
  for (auto _ : state) benchmark::DoNotOptimize(tessera::eval::computeRpe(pair().gt, pair().est).trans.rmse);
}

void BM_AtePlusRpeIncludingFileReading(benchmark::State& state) {
  skipIfMissing(state);
  for (auto _ : state) {
    auto g = tessera::datasets::readTumTrajectory(dataPath("trajectories/fr2_desk_groundtruth.txt"));
    auto e = tessera::datasets::readTumTrajectory(dataPath("trajectories/fr2_desk_ORB.txt"));
    benchmark::DoNotOptimize(tessera::eval::computeAte(g, e).stats.rmse +
                             tessera::eval::computeRpe(g, e).trans.rmse);
  }
}

BENCHMARK(BM_ReadBothFiles)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AteTum)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AteEvo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RpeTum1s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AtePlusRpeIncludingFileReading)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
