// Stage 1 (planes, super-pixels, graphs) on real VGA frames of the three shared data folders,
// against PCL's OrganizedMultiPlaneSegmentation (with IntegralImageNormalEstimation) and
// OpenCV's rgbd::RgbdPlane (with RgbdNormals) on the same frames, in the same run.
// Counters: median ms per stage over the iterations (the time column is the mean), the fastest
// total, planes found and the share of valid pixels they cover. `total` = stage 1 (`segment`)
// plus ORB per plane (`orb`), issue 4's budget, one after the other (Tessera/) or with the ORB
// pass beside the segmenter as the pipeline runs it (TesseraBesideOrb/, wall time). Run:
// build/bin/bench_segment
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <map>
#include <string>
#include <vector>

#include "datasets/tum_sequence.h"
#include "slam/core/stopwatch.h"
#include "slam/motion/plane_features.h"
#include "slam/segment/frame_segmenter.h"

#ifdef TESSERA_HAVE_OPENCV_RGBD
#include <opencv2/rgbd.hpp>
#endif
#ifdef TESSERA_HAVE_PCL
#include <pcl/features/integral_image_normal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#endif

namespace {

using tessera::core::Stopwatch;

struct Frame {
  cv::Mat bgr, depth;
  tessera::core::Intrinsics K;
  int valid = 0;
};

std::string dataPath(const std::string& rel) {
  const char* env = std::getenv("TESSERA_DATA");
  const std::string dir = env && *env ? env : TESSERA_SHARED_DATA_DIR;
  return dir + "/" + rel;
}

// A few frames spread over each sequence, decoded once.
const std::vector<Frame>& frames(const std::string& folder) {
  static std::map<std::string, std::vector<Frame>> cache;
  auto it = cache.find(folder);
  if (it != cache.end()) return it->second;
  std::vector<Frame>& out = cache[folder];
  const std::string path = dataPath(folder);
  if (!std::filesystem::exists(path)) return out;
  const tessera::datasets::TumSequence seq(path);
  const std::size_t n = seq.size();
  for (std::size_t k = 0; k < 5; ++k) {
    const tessera::datasets::TumFrame f = seq.loadFrame(k * (n - 1) / 4);
    Frame fr{f.rgb, f.depth, seq.intrinsics().K, cv::countNonZero(f.depth > 0.0f)};
    out.push_back(fr);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Per-iteration samples, reported as medians (ms) and means (counts, shares).
struct Samples {
  std::map<std::string, std::vector<double>> ms;
  double planes = 0, covered = 0, extra = 0;
  int n = 0;
  // One iteration's counts: planes found, share of valid pixels they cover, the extra count.
  void count(double planes_found, double covered_share, double extra_count = 0) {
    planes += planes_found;
    covered += covered_share;
    extra += extra_count;
    ++n;
  }
  // One iteration of Tessera's stage on r.
  void count(const tessera::segment::FrameSegmentation& r) {
    count(static_cast<double>(r.planes.size()), r.planarShare(),
          static_cast<double>(r.superpixels.size()));
  }
  void report(benchmark::State& state, const char* extra_name = nullptr) const {
    for (const auto& [name, v] : ms) state.counters[name + "_ms"] = median(v);
    // The machine is shared: the fastest iteration shows the cost without contention.
    if (const auto it = ms.find("total"); it != ms.end() && !it->second.empty()) {
      state.counters["total_min_ms"] = *std::min_element(it->second.begin(), it->second.end());
    }
    state.counters["planes"] = n ? planes / n : 0;
    state.counters["covered"] = n ? covered / n : 0;
    if (extra_name) state.counters[extra_name] = n ? extra / n : 0;
  }
};

const std::vector<Frame>* framesOrSkip(benchmark::State& state, const std::string& folder) {
  const std::vector<Frame>& f = frames(folder);
  if (f.empty()) {
    state.SkipWithError(("shared data '" + folder + "' not found (set TESSERA_DATA)").c_str());
    return nullptr;
  }
  return &f;
}

// The whole stage: planes, super-pixels, graphs and ORB per plane (stage 2a belongs to the
// per-frame representation budget of issue 4), in steady state (one segmenter and one output,
// buffers reused). Serial: segment, then ORB; `total` is their sum. Beside: as `System::track`
// schedules it, the ORB pass (it needs only the image and the valid depth) on a second thread
// beside the segmenter, then `attach` ties the keypoints to the segments; `total` is the wall
// time of that schedule, the latency the pipeline sees.
void runTesseraStage(benchmark::State& state, const std::string& folder, bool beside) {
  const auto* fs = framesOrSkip(state, folder);
  if (!fs) return;
  tessera::segment::FrameSegmenter segmenter;
  tessera::segment::FrameSegmentation r;
  const tessera::motion::FeatureExtractor orb;
  Samples s;
  std::size_t i = 0;
  for (auto _ : state) {
    const Frame& f = (*fs)[i++ % fs->size()];
    Stopwatch watch;
    tessera::motion::FrameFeatures features;
    if (beside) {
      std::future<tessera::motion::OrbFeatures> pass =
          std::async(std::launch::async, [&] { return orb.detect(f.bgr, f.depth); });
      segmenter.segment(f.bgr, f.depth, f.K, r);
      features = orb.attach(pass.get(), f.depth, f.K, r);
    } else {
      segmenter.segment(f.bgr, f.depth, f.K, r);
      benchmark::DoNotOptimize(r.segment_labels.data);
      features = orb.extract(f.bgr, f.depth, f.K, r);
    }
    benchmark::DoNotOptimize(features.keypoints.data());
    const double wall = watch.lap();
    s.ms["planes"].push_back(r.timings.planes.total_ms);
    s.ms["superpixels"].push_back(r.timings.superpixels_ms);
    s.ms["graphs"].push_back(r.timings.graphs_ms);
    s.ms["segment"].push_back(r.timings.total_ms);
    if (beside) {
      s.ms["total"].push_back(wall);
    } else {
      s.ms["orb"].push_back(features.ms);
      s.ms["total"].push_back(r.timings.total_ms + features.ms);  // planes .. ORB
    }
    s.count(r);
  }
  s.report(state, "superpixels");
}

// range(0) = OpenCV threads (the machine has 2 cores).
void BM_TesseraSegment(benchmark::State& state, const std::string& folder) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(static_cast<int>(state.range(0)));
  runTesseraStage(state, folder, false);
  cv::setNumThreads(threads);
}

void BM_TesseraSegmentBesideOrb(benchmark::State& state, const std::string& folder) {
  runTesseraStage(state, folder, true);
}

#ifdef TESSERA_HAVE_PCL
// PCL's organized plane segmentation with the settings of its organized segmentation demo
// (covariance-matrix integral-image normals, depth change factor 0.02, smoothing 20; 2 deg,
// 2 cm), minimum inliers 3000 as ours. The conversion to a PCL cloud is not timed.
void BM_PclOrganizedMultiPlane(benchmark::State& state, const std::string& folder) {
  const auto* fs = framesOrSkip(state, folder);
  if (!fs) return;
  std::vector<pcl::PointCloud<pcl::PointXYZ>::Ptr> clouds;
  for (const Frame& f : *fs) {
    auto c = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(f.depth.cols, f.depth.rows);
    for (int v = 0; v < f.depth.rows; ++v) {
      for (int u = 0; u < f.depth.cols; ++u) {
        const float z = f.depth.at<float>(v, u);
        pcl::PointXYZ& p = c->at(u, v);
        if (z > 0.0f) {
          p.x = static_cast<float>((u - f.K.cx) * z / f.K.fx);
          p.y = static_cast<float>((v - f.K.cy) * z / f.K.fy);
          p.z = z;
        } else {
          p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
        }
      }
    }
    c->is_dense = false;
    clouds.push_back(c);
  }
  Samples s;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % fs->size();
    Stopwatch sw;
    pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
    ne.setMaxDepthChangeFactor(0.02f);
    ne.setNormalSmoothingSize(20.0f);
    ne.setInputCloud(clouds[k]);
    pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
    ne.compute(*normals);
    const double normals_ms = sw.lap();
    pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> mps;
    mps.setMinInliers(3000);
    mps.setAngularThreshold(2.0 * M_PI / 180.0);
    mps.setDistanceThreshold(0.02);
    mps.setInputNormals(normals);
    mps.setInputCloud(clouds[k]);
    std::vector<pcl::PlanarRegion<pcl::PointXYZ>,
                Eigen::aligned_allocator<pcl::PlanarRegion<pcl::PointXYZ>>>
        regions;
    std::vector<pcl::ModelCoefficients> coefficients;
    std::vector<pcl::PointIndices> inliers, label_indices, boundary_indices;
    pcl::PointCloud<pcl::Label>::Ptr labels(new pcl::PointCloud<pcl::Label>);
    mps.segmentAndRefine(regions, coefficients, inliers, labels, label_indices, boundary_indices);
    const double planes_ms = sw.lap();
    std::size_t covered = 0;
    for (const auto& in : inliers) covered += in.indices.size();
    s.ms["normals"].push_back(normals_ms);
    s.ms["segmentation"].push_back(planes_ms);
    s.ms["total"].push_back(normals_ms + planes_ms);
    s.count(static_cast<double>(regions.size()), static_cast<double>(covered) / (*fs)[k].valid);
  }
  s.report(state);
}
#endif

#ifdef TESSERA_HAVE_OPENCV_RGBD
// OpenCV's RgbdPlane with its defaults (block 40, minimum 1600 px, 1 cm), on depthTo3d points
// and RgbdNormals (FALS, window 5): the configuration of METHOD.md's table.
void BM_OpenCvRgbdPlane(benchmark::State& state, const std::string& folder) {
  const auto* fs = framesOrSkip(state, folder);
  if (!fs) return;
  // One normals object per sequence (same intrinsics for all frames): it precomputes per-pixel
  // data on first use, which a real pipeline pays once.
  const Frame& f0 = fs->front();
  const cv::Matx33d K(f0.K.fx, 0, f0.K.cx, 0, f0.K.fy, f0.K.cy, 0, 0, 1);
  cv::rgbd::RgbdNormals ne(f0.depth.rows, f0.depth.cols, CV_32F, K, 5,
                           cv::rgbd::RgbdNormals::RGBD_NORMALS_METHOD_FALS);
  cv::rgbd::RgbdPlane plane;
  Samples s;
  std::size_t i = 0;
  for (auto _ : state) {
    const Frame& f = (*fs)[i++ % fs->size()];
    Stopwatch sw;
    cv::Mat points, normals, mask, coefficients;
    cv::rgbd::depthTo3d(f.depth, K, points);
    ne(points, normals);
    const double normals_ms = sw.lap();
    plane(points, normals, mask, coefficients);
    const double planes_ms = sw.lap();
    benchmark::DoNotOptimize(mask.data);
    s.ms["normals"].push_back(normals_ms);
    s.ms["segmentation"].push_back(planes_ms);
    s.ms["total"].push_back(normals_ms + planes_ms);
    s.count(coefficients.rows, static_cast<double>(cv::countNonZero(mask < 255)) / f.valid);
  }
  s.report(state);
}
#endif

const char* const kFolders[] = {"tum-fr1-desk-9", "tum-fr3-cabinet-keyframes",
                                "7scenes-kitchen-1000"};

void registerAll() {
  for (const char* folder : kFolders) {
    benchmark::RegisterBenchmark((std::string("Tessera/") + folder).c_str(), BM_TesseraSegment,
                                 std::string(folder))
        ->ArgName("threads")
        ->Arg(1)
        ->Arg(2)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("TesseraBesideOrb/") + folder).c_str(),
                                 BM_TesseraSegmentBesideOrb, std::string(folder))
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
#ifdef TESSERA_HAVE_PCL
    benchmark::RegisterBenchmark((std::string("PclOrganizedMultiPlane/") + folder).c_str(),
                                 BM_PclOrganizedMultiPlane, std::string(folder))
        ->Unit(benchmark::kMillisecond);
#endif
#ifdef TESSERA_HAVE_OPENCV_RGBD
    benchmark::RegisterBenchmark((std::string("OpenCvRgbdPlane/") + folder).c_str(),
                                 BM_OpenCvRgbdPlane, std::string(folder))
        ->Unit(benchmark::kMillisecond);
#endif
  }
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
