#include "datasets/synth/generator.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "datasets/drifting_prior.h"
#include "datasets/synth/parallel_for.h"
#include "datasets/synth/scene_json.h"
#include "datasets/synth/scene_model.h"
#include "datasets/synth/scene_yaml.h"
#include "datasets/synth/seeds.h"
#include "datasets/synth/sensor_model.h"
#include "datasets/synth/sequence_writer.h"
#include "datasets/synth/work_queue.h"
#include "datasets/tum_trajectory.h"
#include "slam/core/atomic_file.h"
#include "slam/core/error.h"
#include "slam/render/renderer.h"

namespace tessera::synth {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}


/// Camera-frame normals per pixel for the sensor's grazing-angle dropout: exact from the
/// surface planes for planar faces, from back-projected neighbours elsewhere (people).
cv::Mat cameraNormals(const cv::Mat& depth, const cv::Mat& surface,
                      const std::vector<cv::Vec3f>& plane_normals, const core::Intrinsics& K) {
  cv::Mat normals(depth.size(), CV_32FC3);
  const int W = depth.cols, H = depth.rows;
  for (int v = 0; v < H; ++v) {
    const auto* s = surface.ptr<std::uint16_t>(v);
    auto* n = normals.ptr<cv::Vec3f>(v);
    for (int u = 0; u < W; ++u) {
      if (s[u] != 0 && s[u] < plane_normals.size()) {
        n[u] = plane_normals[s[u]];
        continue;
      }
      n[u] = cv::Vec3f(0, 0, -1);
      if (u == 0 || v == 0 || u == W - 1 || v == H - 1) continue;
      const float zl = depth.at<float>(v, u - 1), zr = depth.at<float>(v, u + 1);
      const float zu = depth.at<float>(v - 1, u), zd = depth.at<float>(v + 1, u);
      if (zl <= 0 || zr <= 0 || zu <= 0 || zd <= 0) continue;
      const core::Vec3 dx = K.backProject(u + 1, v, zr) - K.backProject(u - 1, v, zl);
      const core::Vec3 dy = K.backProject(u, v + 1, zd) - K.backProject(u, v - 1, zu);
      const core::Vec3 c = dx.cross(dy);
      const double len = c.norm();
      if (len > 0)
        n[u] = cv::Vec3f(static_cast<float>(c.x() / len), static_cast<float>(c.y() / len),
                         static_cast<float>(c.z() / len));
    }
  }
  return normals;
}

/// One frame in flight. Jobs are recycled (FreeJobs) so that the render buffers, the 16-bit
/// depth and the PNG buffer are allocated once per worker, not once per frame.
struct FrameJob {
  int index = 0;
  std::string name;  // "<stamp>.png"
  render::RenderOutput out;
  std::vector<cv::Vec3f> plane_normals;  // camera frame, by surface id
  cv::Mat depth16;
  std::vector<uchar> png;
};

/// A blocking free list of jobs shared by the rendering thread and the workers.
class FreeJobs {
 public:
  explicit FreeJobs(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) free_.push_back(std::make_shared<FrameJob>());
  }
  std::shared_ptr<FrameJob> take() {
    std::unique_lock<std::mutex> lock(mutex_);
    available_.wait(lock, [this] { return !free_.empty(); });
    std::shared_ptr<FrameJob> job = std::move(free_.back());
    free_.pop_back();
    return job;
  }
  void give(std::shared_ptr<FrameJob> job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      free_.push_back(std::move(job));
    }
    available_.notify_one();
  }

 private:
  std::mutex mutex_;
  std::condition_variable available_;
  std::vector<std::shared_ptr<FrameJob>> free_;
};

struct FrameContext {
  const Scene* scene;
  const core::Intrinsics* K;
  std::string dir;
  int png_level;
  const std::vector<double>* gains;
  std::vector<double>* dynamic_share;
};

void processFrame(const FrameContext& c, FrameJob& job) {
  const Scene& scene = *c.scene;
  cv::Mat& depth = job.out.depth;
  cv::Mat& rgb = job.out.rgb;
  if (scene.sensor_enabled) {
    const SensorModel sensor(scene.sensor);
    const std::uint64_t i = static_cast<std::uint64_t>(job.index);
    const cv::Mat normals = scene.sensor.grazing_dropout
                                ? cameraNormals(depth, job.out.surface, job.plane_normals, *c.K)
                                : cv::Mat();
    sensor.applyDepth(depth, normals, *c.K, deriveSeed(scene.seed, "frame", i));
    // The exposure walk was drawn up front (SensorModel::exposureWalk): frames run in any order.
    sensor.applyColour(rgb, deriveSeed(scene.seed, "colour", i), (*c.gains)[i]);
  }
  (*c.dynamic_share)[static_cast<std::size_t>(job.index)] =
      toDepth16(depth, job.out.instance, kDepthScale, job.depth16);
  cv::Mat& depth16 = job.depth16;
  writePng(c.dir + "/rgb/" + job.name, rgb, c.png_level, job.png);
  writePng(c.dir + "/depth/" + job.name, depth16, c.png_level, job.png);
  writePng(c.dir + "/masks/" + job.name, job.out.instance, c.png_level, job.png);
  writePng(c.dir + "/surfaces/" + job.name, job.out.surface, c.png_level, job.png);
}

}  // namespace

GenerationResult generateSequence(const Scene& input, const GeneratorOptions& opt) {
  const Clock::time_point t0 = Clock::now();
  if (opt.out_dir.empty()) throw core::ParameterError("synth: no output folder");
  if (opt.png_compression != kPngFast && (opt.png_compression < 0 || opt.png_compression > 9)) {
    throw core::ParameterError("synth: png_compression must be -1 (fast) or in [0, 9]");
  }
  const int threads = resolveThreads(opt.threads);
  const SceneModel model(input, threads);
  const Scene& scene = model.scene();
  const core::Intrinsics& K = model.intrinsics();
  const int n = opt.frames > 0 ? std::min(opt.frames, model.frames()) : model.frames();

  GenerationResult result;
  result.out_dir = opt.out_dir;
  result.frames = n;
  result.dynamic_share.assign(static_cast<std::size_t>(n), 0.0);
  prepareSequenceFolder(opt.out_dir);
  const std::vector<double> gains =
      scene.sensor_enabled ? SensorModel(scene.sensor).exposureWalk(deriveSeed(scene.seed, "exposure"), n)
                           : std::vector<double>(static_cast<std::size_t>(n), 1.0);
  result.exposure_gain = gains;
  render::Renderer renderer;
  result.setup_seconds = secondsSince(t0);

  FrameContext ctx{&scene, &K, opt.out_dir, opt.png_compression, &gains, &result.dynamic_share};
  core::Trajectory gt;
  std::vector<core::Trajectory> objects(model.objectCount());
  std::vector<std::string> names;
  std::vector<render::MeshInstance> instances;
  const std::size_t surface_count = model.surfaces().size();
  {
    const std::size_t capacity = static_cast<std::size_t>(threads);
    // Jobs queued + jobs running + the one being rendered.
    FreeJobs free_jobs(capacity + static_cast<std::size_t>(threads) + 1);
    WorkQueue queue(threads, capacity);
    for (int i = 0; i < n; ++i) {
      const double t = frameTime(scene, i);
      const double stamp = kStampEpoch + t;
      const core::SE3 T_wc = model.cameraPose(t);
      gt.push_back(stamp, T_wc);
      for (std::size_t k = 0; k < objects.size(); ++k) {
        if (model.objectExists(k, t)) objects[k].push_back(stamp, model.objectPose(k, t));
      }
      std::shared_ptr<FrameJob> job = free_jobs.take();
      job->index = i;
      job->name = datasets::formatStamp(stamp) + ".png";
      names.push_back(job->name);
      model.instancesAt(t, instances);
      renderer.renderInto(instances, T_wc, K, render::RenderOptions{}, job->out);
      job->plane_normals.assign(surface_count + 1, cv::Vec3f(0, 0, -1));
      const core::Mat3 R_cw = T_wc.rotation().transpose();
      for (const SurfaceInfo& s : model.surfaces()) {
        const core::Vec3 nc = R_cw * model.worldPlane(s, t).first;
        job->plane_normals[s.id] = cv::Vec3f(static_cast<float>(nc.x()), static_cast<float>(nc.y()),
                                             static_cast<float>(nc.z()));
      }
      queue.submit([&ctx, &free_jobs, job] {
        struct Return {  // hand the job back even when processing throws
          FreeJobs& jobs;
          const std::shared_ptr<FrameJob>& job;
          ~Return() { jobs.give(job); }
        } give_back{free_jobs, job};
        processFrame(ctx, *job);
      });
      if (opt.progress) opt.progress(queue.finished(), static_cast<std::size_t>(n));
    }
    queue.wait();
  }
  if (opt.progress) opt.progress(static_cast<std::size_t>(n), static_cast<std::size_t>(n));

  double sum = 0.0;
  for (const double s : result.dynamic_share) {
    sum += s;
    result.dynamic_share_max = std::max(result.dynamic_share_max, s);
  }
  result.dynamic_share_mean = n > 0 ? sum / n : 0.0;

  const std::string& dir = opt.out_dir;
  SequenceTrajectories traj;
  traj.groundtruth = gt;
  traj.groundtruth_header = "camera-to-world ground truth (tessera synth, scene " + scene.name + ")";
  traj.objects = std::move(objects);
  traj.object_note = "while it exists";
  traj.prior_seed = deriveSeed(scene.seed, "prior");
  traj.tool = "tessera synth";
  writeSequenceTrajectories(dir, model, names, traj);
  K.toYaml(dir + "/intrinsics.yaml");
  core::writeFileAtomically(dir + "/scene.yaml", sceneToYaml(scene));
  SceneJsonInputs json_in{&model, &result, n, opt.png_compression, renderer.description()};
  core::writeFileAtomically(dir + "/scene.json", formatSceneJson(json_in));
  result.seconds = secondsSince(t0);
  return result;
}

}  // namespace tessera::synth
