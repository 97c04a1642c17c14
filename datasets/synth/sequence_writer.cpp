#include "datasets/synth/sequence_writer.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "datasets/drifting_prior.h"
#include "datasets/tum_trajectory.h"

#include "slam/core/atomic_file.h"
#include "slam/core/error.h"

namespace tessera::synth {

void writePng(const std::string& path, const cv::Mat& image, int level,
              std::vector<unsigned char>& buffer) {
  if (level != kPngFast && (level < 0 || level > 9)) {
    throw core::ParameterError("png compression level must be -1 (fast) or in [0, 9], got " +
                               std::to_string(level));
  }
  // OpenCV takes the speed-tuned path (SUB filter, level 1, Z_RLE) only when no level is given.
  const std::vector<int> params =
      level == kPngFast ? std::vector<int>{} : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, level};
  if (!cv::imencode(".png", image, buffer, params)) {
    throw core::InputError(path, "PNG encoding failed");
  }
  core::writeFileAtomically(path, std::string(buffer.begin(), buffer.end()));
}

std::string formatImageList(const std::vector<std::string>& names, const std::string& folder,
                            const std::string& what, const std::string& tool) {
  std::string s = "# " + what + "\n# written by " + tool + "\n# timestamp filename\n";
  for (const std::string& n : names) s += n.substr(0, n.size() - 4) + " " + folder + "/" + n + "\n";
  return s;
}

double toDepth16(const cv::Mat& depth, const cv::Mat& instance, double scale, cv::Mat& depth16) {
  CV_Assert(depth.type() == CV_32F && instance.type() == CV_16U && depth.size() == instance.size());
  depth16.create(depth.size(), CV_16U);
  std::size_t valid = 0, dynamic = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    const auto* m = instance.ptr<std::uint16_t>(v);
    auto* d = depth16.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const double raw = std::round(static_cast<double>(z[u]) * scale);
      d[u] = raw > 0 && raw <= 65535 ? static_cast<std::uint16_t>(raw) : 0;
      if (d[u] != 0) {
        ++valid;
        dynamic += m[u] != 0;
      }
    }
  }
  return valid > 0 ? static_cast<double>(dynamic) / static_cast<double>(valid) : 0.0;
}

namespace {
constexpr const char* kSequenceSubfolders[] = {"rgb", "depth", "masks", "surfaces", "objects", "prior"};
}  // namespace

std::string priorFileName(double drift) { return fmt::format("drift-{}.txt", drift); }

void prepareSequenceFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  core::ensureDirectory(dir);
  const bool stale = fs::exists(fs::path(dir) / "scene.json");
  for (const char* sub : kSequenceSubfolders) {
    const fs::path p = fs::path(dir) / sub;
    if (stale && fs::is_directory(p)) {
      for (const auto& e : fs::directory_iterator(p)) {
        const std::string ext = e.path().extension().string();
        if (e.is_regular_file() && (ext == ".png" || ext == ".txt")) fs::remove(e.path());
      }
    }
    core::ensureDirectory(p.string());
  }
}

void writeSequenceTrajectories(const std::string& dir, const SceneModel& model,
                               const std::vector<std::string>& names,
                               const SequenceTrajectories& t) {
  if (t.objects.size() != model.objectCount()) {
    throw core::ParameterError("writeSequenceTrajectories: one trajectory per object expected");
  }
  core::writeFileAtomically(dir + "/rgb.txt", formatImageList(names, "rgb", "color images", t.tool));
  core::writeFileAtomically(dir + "/depth.txt", formatImageList(names, "depth", "depth maps", t.tool));
  datasets::writeTumTrajectory(dir + "/groundtruth.txt", t.groundtruth, t.groundtruth_header);
  const Scene& scene = model.scene();
  for (std::size_t k = 0; k < t.objects.size(); ++k) {
    const std::string path =
        dir + "/objects/" + std::to_string(model.objectInstanceId(k)) + ".txt";
    const std::string header = "object-to-world pose of '" + scene.objects[k].name +
                               "' (origin: centre of the stack's base), " + t.object_note;
    if (t.objects[k].empty()) {
      core::writeFileAtomically(path, "# " + header + "\n");
    } else {
      datasets::writeTumTrajectory(path, t.objects[k], header);
    }
  }
  datasets::DriftOptions drift;
  drift.drift_trans = scene.prior_drift;
  drift.seed = t.prior_seed;
  const datasets::DriftingPrior prior = datasets::makeDriftingPrior(t.groundtruth, drift);
  datasets::writeTumTrajectory(
      dir + "/prior/" + priorFileName(scene.prior_drift), prior.prior,
      fmt::format("odometry-like prior: ground truth + drift {} m/s ({})", scene.prior_drift,
                  t.tool));
}

}  // namespace tessera::synth
