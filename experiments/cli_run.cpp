// `tessera run SEQ_DIR --out DIR [--variant V] [--prior FILE] [--config FILE.yaml]
// [--frames A:B]`: the per-frame pipeline (slam/system) over a TUM-layout sequence; writes the
// trajectory, per-pixel labels and run.json, and evaluates against the ground truth when the
// sequence has it (docs/run.md).
#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>
#include <vector>

#include "datasets/object_trajectories.h"
#include "datasets/tum_sequence.h"
#include "datasets/tum_trajectory.h"
#include "eval/ate.h"
#include "eval/label_image.h"
#include "eval/rpe.h"
#include "eval/segmentation_folders.h"
#include "experiments/cli.h"
#include "experiments/frame_range.h"
#include "experiments/json_output.h"
#include "experiments/sequence_cli_options.h"
#include "slam/core/atomic_file.h"
#include "slam/core/error.h"
#include "slam/core/progress.h"
#include "slam/system/system.h"

namespace tessera::experiments {

namespace {

namespace fs = std::filesystem;

/// The prior `tessera synth` writes (the paper's 7 cm/s drift), used when --prior is not given.
constexpr const char* kDefaultPrior = "prior/drift-0.07.txt";
/// A frame outside the prior's bracketing poses takes the nearest pose within this many seconds
/// (the TUM associate.py tolerance).
constexpr double kPriorMaxDifference = 0.02;
/// Default of --prior-max-gap: the prior is interpolated between two poses at most this many
/// seconds apart. 0.25 s admits odometry at 4 Hz and more; over a longer gap a turning robot's
/// path leaves the straight interpolation by more than the prior's own drift.
constexpr double kPriorMaxGap = 0.25;

struct RunArgs {
  std::string dir, out, variant = "ours-prior", prior, config, frames;
  double prior_max_gap = kPriorMaxGap;
  std::string prior_camera_pose;
  SequenceCliOptions sequence;
  int threads = 0;
  bool variant_given = false;
};

struct Percentiles {
  double median = 0, p95 = 0, mean = 0;
};

// Median (mean of the two middle values for even n) and nearest-rank 95th percentile.
Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  p.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  p.p95 = v[static_cast<std::size_t>(std::ceil(0.95 * n)) - 1];
  double sum = 0;
  for (double x : v) sum += x;
  p.mean = sum / n;
  return p;
}

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: kilobytes
}

nlohmann::ordered_json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
}

// The prior pose of every selected frame: a pose at the frame's stamp as it is, else the
// interpolation (slerp + linear) between the two poses around it when they are at most `max_gap`
// s apart (odometry runs at its own rate and clock), else the nearest pose within
// kPriorMaxDifference (a frame just outside the prior's span). A frame without any is an error
// that names the file and the frame. `camera_in_body`: the camera's pose in the frame the prior
// describes (a robot's base for wheel odometry); the interpolated body pose is moved to the
// camera after the interpolation, so the camera follows the body's interpolated path.
struct PriorAtFrames {
  std::vector<core::SE3> poses;
  int exact = 0, interpolated = 0, nearest = 0;
};

PriorAtFrames priorAtFrames(const std::string& path, const datasets::TumSequence& seq,
                            std::size_t first, std::size_t last, double max_gap,
                            const core::SE3& camera_in_body) {
  const core::Trajectory prior = datasets::readTumTrajectory(path);
  PriorAtFrames out;
  for (std::size_t i = first; i < last; ++i) {
    const double t = seq.frame(i).stamp;
    const std::optional<std::size_t> near = prior.closestIndexWithin(t, kPriorMaxDifference);
    if (near && prior[*near].stamp == t) {
      out.poses.push_back(prior[*near].pose);
      ++out.exact;
    } else if (const std::optional<core::SE3> p = prior.interpolate(t, max_gap)) {
      out.poses.push_back(*p);
      ++out.interpolated;
    } else if (near) {
      out.poses.push_back(prior[*near].pose);
      ++out.nearest;
    } else {
      throw core::InputError(
          path, fmt::format("no pose within {} s of frame {} (stamp {}) and no "
                            "two poses at most {} s apart around it",
                            kPriorMaxDifference, i, datasets::formatStamp(t), max_gap));
    }
  }
  for (core::SE3& p : out.poses) p = p * camera_in_body;
  return out;
}

// Removes the label images of an earlier `tessera run` in this folder (recognised by its
// run.json), so that no stale frame enters the evaluation; other folders are never cleaned.
void cleanEarlierRun(const std::string& out) {
  if (!fs::exists(fs::path(out) / "run.json")) return;
  fs::remove(fs::path(out) / "map.ply");  // a run without the map must not leave an old one
  const fs::path labels = fs::path(out) / "labels";
  if (!fs::is_directory(labels)) return;
  for (const auto& e : fs::directory_iterator(labels)) {
    if (e.path().extension() == ".png") fs::remove(e.path());
  }
}

void runRun(const RunArgs& a) {
  system::SystemOptions options;
  if (!a.config.empty()) options = system::SystemOptions::fromYaml(a.config);
  if (a.variant_given || a.config.empty()) options.variant = system::parseVariant(a.variant);
  const system::Variant variant = options.variant;
  if (a.threads > 0) cv::setNumThreads(a.threads);

  const datasets::TumSequence seq(a.dir, toSequenceOptions(a.sequence));
  if (seq.intrinsics().source == datasets::IntrinsicsSource::kPreset) {
    // A guess that biases every metric silently: say so once (run.json records it too).
    std::fprintf(stderr, "note: %s: no intrinsics file; using %s (--intrinsics to choose)\n",
                 a.dir.c_str(), seq.intrinsics().describe().c_str());
  }
  const auto [first, last] = parseFrameRange(a.frames, seq.size());
  if (first >= last) {
    throw core::ParameterError("--frames '" + a.frames + "' selects no frame of " + a.dir + " (" +
                               std::to_string(seq.size()) + " frames)");
  }
  const std::size_t n = last - first;

  // The prior: --prior, else the synthetic default if present; required by ours-prior and
  // prior-only, ignored by the others.
  std::string prior_path = a.prior;
  if (prior_path.empty()) {
    const fs::path d = fs::path(a.dir) / kDefaultPrior;
    if (fs::exists(d)) prior_path = d.string();
  }
  std::vector<core::SE3> prior;
  PriorAtFrames prior_pairing;
  if (system::variantNeedsPrior(variant)) {
    if (prior_path.empty()) {
      throw core::InputError(a.dir, "variant " + system::variantName(variant) +
                                        " needs an odometry prior: pass --prior FILE (" +
                                        kDefaultPrior + " does not exist)");
    }
    const core::SE3 camera_in_body =
        a.prior_camera_pose.empty()
            ? core::SE3()
            : datasets::parseTumPose(a.prior_camera_pose, "--prior-camera-pose");
    prior_pairing = priorAtFrames(prior_path, seq, first, last, a.prior_max_gap, camera_in_body);
    prior = prior_pairing.poses;
  } else {
    prior_path.clear();
  }

  // Start at the ground truth's pose of the first frame when there is one, so that the
  // trajectory is in the ground-truth world (ATE without alignment is then meaningful too).
  const core::Trajectory gt = seq.groundTruthAtFrames();
  core::SE3 start;
  std::string start_source = "identity";
  if (seq.frame(first).groundtruth) {
    start = *seq.frame(first).groundtruth;
    start_source = "groundtruth";
  }

  core::ensureDirectory(a.out);
  cleanEarlierRun(a.out);
  const std::string labels_dir = (fs::path(a.out) / "labels").string();
  core::ensureDirectory(labels_dir);

  system::System slam(options, seq.intrinsics().K, start);
  core::Trajectory trajectory;
  std::vector<std::vector<double>> stage_ms;
  nlohmann::ordered_json fallbacks = nlohmann::ordered_json::array();
  nlohmann::ordered_json per_frame = nlohmann::ordered_json::array();
  std::size_t tracked = 0, repeated = 0;
  double static_share_sum = 0;
  core::ProgressReporter progress("run " + system::variantName(variant), n);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = first + k;
    system::FrameInput in;
    std::string depth_problem;
    try {
      datasets::TumFrame f = seq.loadFrame(i);
      in.bgr = f.rgb;
      in.depth = f.depth;
      in.stamp = f.stamp;
    } catch (const core::InputError& e) {
      // An unreadable depth image is a frame without depth, not the end of the run; anything
      // else (the colour image) is fatal.
      const datasets::TumFrameInfo& info = seq.frame(i);
      if (e.where().rfind(info.depth_path, 0) != 0) throw;
      in.bgr = cv::imread(info.rgb_path, cv::IMREAD_COLOR);
      if (in.bgr.empty()) throw;
      in.stamp = info.stamp;
      depth_problem = e.what();
    }
    if (!prior.empty()) in.odometry = prior[k];
    const system::FrameResult r = slam.track(in);
    trajectory.push_back(r.stamp, r.pose);
    eval::writeLabelImage(
        (fs::path(labels_dir) / (datasets::formatStamp(r.stamp) + ".png")).string(), r.labels);
    const auto named = r.timings.named();
    if (stage_ms.empty()) stage_ms.resize(named.size());
    for (std::size_t s = 0; s < named.size(); ++s) stage_ms[s].push_back(named[s].second);
    static_share_sum += r.static_share;
    per_frame.push_back({{"frame", i},
                         {"stamp", r.stamp},
                         {"tracked", r.tracked},
                         {"valid_depth_share", r.valid_depth_share},
                         {"static_share", r.static_share},
                         {"planes", r.planes},
                         {"superpixels", r.superpixels},
                         {"bodies", r.bodies},
                         {"dynamic_tracks", r.dynamic_tracks},
                         {"total_ms", r.timings.total}});
    if (options.track.estimate_exposure_gain) per_frame.back()["exposure_gain"] = r.exposure_gain;
    if (options.track.estimate_gamma) per_frame.back()["track_restarted"] = r.track_restarted;
    if (const auto& sc = r.statistic_scales) {
      per_frame.back()["statistic_scales"] = {sc->frame, sc->history, sc->baseline};
    }
    if (!r.repeated.empty()) per_frame.back()["repeated"] = r.repeated;
    const map::MapOptions& mo = slam.options().map;  // as run (the variant's keyframe choice)
    if (mo.enabled || mo.keyframe_max_frames > 0) {
      per_frame.back()["map_refined"] = r.map_refined;
      if (mo.enabled) per_frame.back()["map_surfels"] = r.map_surfels;
      per_frame.back()["map_coverage"] = r.map_coverage;
      per_frame.back()["map_gain"] = r.map_gain;
      per_frame.back()["map_correction_m"] = r.map_correction_m;
      per_frame.back()["map_correction_deg"] = r.map_correction_deg;
      if (mo.keyframe_veto_ratio > 0) per_frame.back()["keyframe_cleared"] = r.keyframe_cleared;
    }
    repeated += !r.repeated.empty();
    if (r.tracked) {
      ++tracked;
    } else {
      nlohmann::ordered_json fb = {{"frame", i}, {"stamp", r.stamp}, {"reason", r.fallback}};
      if (!depth_problem.empty()) fb["depth_error"] = depth_problem;
      fallbacks.push_back(fb);
    }
    progress.update(k + 1);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish();

  const std::string traj_path = (fs::path(a.out) / "trajectory.txt").string();
  datasets::writeTumTrajectory(
      traj_path, trajectory, "tessera run --variant " + system::variantName(variant) + " " + a.dir);
  const bool wrote_map = slam.writeMap((fs::path(a.out) / "map.ply").string());

  // ---- evaluation -------------------------------------------------------------------------
  nlohmann::ordered_json ev;
  std::string summary_eval;
  char buf[256];
  if (!gt.empty()) {
    try {
      const eval::AteResult ate = eval::computeAte(gt, trajectory);
      ev["ate"] = statsToJson(ate.stats);
      std::snprintf(buf, sizeof buf, ", ATE %.4f m", ate.stats.rmse);
      summary_eval += buf;
    } catch (const core::ComputeError& e) {
      ev["ate"] = nullptr;
      ev["ate_error"] = e.what();
    }
    try {
      eval::RpeOptions ro;  // TUM rule, 1 s: drift per second, the paper's RPE unit
      const eval::RpeResult rpe = eval::computeRpe(gt, trajectory, ro);
      ev["rpe"] = {{"delta_s", 1.0},
                   {"pairs", rpe.trans.count},
                   {"trans", statsToJson(rpe.trans, false)},
                   {"rot_deg", statsToJson(rpe.rot, false)}};
      std::snprintf(buf, sizeof buf, ", RPE %.4f m/s %.3f deg/s", rpe.trans.rmse, rpe.rot.rmse);
      summary_eval += buf;
    } catch (const core::ComputeError& e) {
      ev["rpe"] = nullptr;
      ev["rpe_error"] = e.what();
    }
  }
  if (fs::is_directory(fs::path(a.dir) / "masks")) {
    // Two ground-truth rules (docs/labels.md): every object instance is dynamic ("iou"), or
    // only while it moves ("iou_moving", when the sequence has objects/<id>.txt).
    std::map<int, core::Trajectory> objects;
    const fs::path objects_dir = fs::path(a.dir) / "objects";
    if (fs::is_directory(objects_dir)) {
      try {
        objects = datasets::readObjectTrajectories(objects_dir.string());
      } catch (const core::Error& e) {
        ev["iou_moving_error"] = e.what();
      }
    }
    for (const bool moving : {false, true}) {
      if (moving && objects.empty()) break;
      const char* key = moving ? "iou_moving" : "iou";
      try {
        eval::SegmentationFolderOptions so;
        if (moving) so.moving_objects = &objects;
        const eval::SegmentationFolderResult seg =
            eval::evaluateSegmentationFolders(a.out, a.dir, a.dir, so);
        const eval::SegmentationResult& s = seg.segmentation;
        ev[key] = {{"pixel_rule", seg.pixel_rule},
                   {"gt_rule", seg.gt_rule},
                   {"frames", s.frames},
                   {"pooled", numberOrNull(s.dynamic_iou_pooled)},
                   {"mean", numberOrNull(s.dynamic_iou_mean)},
                   {"frames_with_union", s.frames_with_union}};
        std::snprintf(buf, sizeof buf, moving ? " (moving %.3f)" : ", IoU %.3f",
                      s.dynamic_iou_pooled);
        summary_eval += buf;
      } catch (const core::Error& e) {
        ev[key] = nullptr;
        ev[std::string(key) + "_error"] = e.what();
      }
    }
  }

  // ---- run.json -----------------------------------------------------------------------------
  nlohmann::ordered_json j;
  j["tessera_run"] = 1;
  j["sequence"] = a.dir;
  j["variant"] = system::variantName(variant);
  j["config"] = a.config.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(a.config);
  j["prior"] = prior_path.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(prior_path);
  if (!prior_path.empty()) {
    j["prior_at_frames"] = {{"exact", prior_pairing.exact},
                            {"interpolated", prior_pairing.interpolated},
                            {"nearest", prior_pairing.nearest},
                            {"max_gap_s", a.prior_max_gap}};
    j["prior_camera_pose"] = a.prior_camera_pose.empty()
                                 ? nlohmann::ordered_json()
                                 : nlohmann::ordered_json(a.prior_camera_pose);
  }
  j["start_pose"] = start_source;
  const core::Intrinsics& K = seq.intrinsics().K;
  j["intrinsics"] = {{"fx", K.fx},
                     {"fy", K.fy},
                     {"cx", K.cx},
                     {"cy", K.cy},
                     {"width", K.width},
                     {"height", K.height},
                     {"source", seq.intrinsics().describe()}};
  j["depth_scale"] = seq.depthScale();
  j["threads"] = cv::getNumThreads();
  j["frames"] = {{"first", first},       {"last", last - 1},
                 {"count", n},           {"sequence_frames", seq.size()},
                 {"tracked", tracked},   {"repeated", repeated},
                 {"fallback", fallbacks}};
  nlohmann::ordered_json timings;
  const auto names = system::StageTimings{}.named();
  for (std::size_t s = 0; s < names.size(); ++s) {
    const Percentiles p = percentiles(stage_ms[s]);
    timings[names[s].first] = {{"median", p.median}, {"p95", p.p95}, {"mean", p.mean}};
  }
  j["timings_ms"] = timings;
  j["wall_s"] = wall_s;
  j["fps"] = wall_s > 0 ? n / wall_s : 0.0;
  j["peak_rss_mb"] = peakRssMb();
  j["static_share_mean"] = static_share_sum / n;
  j["map"] = wrote_map ? nlohmann::ordered_json("map.ply") : nlohmann::ordered_json();
  j["eval"] = ev.is_null() ? nlohmann::ordered_json() : ev;
  j["parameters"] = slam.options().toJson();
  j["per_frame"] = per_frame;
  writeJson((fs::path(a.out) / "run.json").string(), j);

  const Percentiles total = percentiles(stage_ms.back());
  fs::path name = fs::path(a.dir);
  if (name.filename().empty()) name = name.parent_path();
  const std::string repeats =
      repeated > 0 ? ", " + std::to_string(repeated) + " repeated" : std::string();
  std::printf("%s %s: %zu frames (%zu tracked%s), %.1f fps, median %.1f ms/frame%s -> %s\n",
              system::variantName(variant).c_str(), name.filename().c_str(), n, tracked,
              repeats.c_str(), wall_s > 0 ? n / wall_s : 0.0, total.median, summary_eval.c_str(),
              a.out.c_str());
}

}  // namespace

void registerRunCommand(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* c = app.add_subcommand(
      "run",
      "Run the SLAM pipeline (or a peer) on a TUM-layout sequence: trajectory, labels, "
      "run.json, evaluation against ground truth");
  c->add_option("SEQ_DIR", a->dir,
                "sequence folder (rgb.txt, depth.txt; real, synthetic, augmented)")
      ->required();
  c->add_option("--out", a->out, "output folder (trajectory.txt, labels/, run.json)")->required();
  std::string variants;
  for (const std::string& v : system::variantNames())
    variants += (variants.empty() ? "" : ", ") + v;
  CLI::Option* v = c->add_option("--variant", a->variant, "method variant: " + variants)
                       ->check(CLI::IsMember(system::variantNames()))
                       ->capture_default_str();
  c->add_option("--prior", a->prior,
                std::string("odometry prior, TUM format (default SEQ_DIR/") + kDefaultPrior +
                    " if it exists)");
  c->add_option("--prior-max-gap", a->prior_max_gap,
                "interpolate the prior between poses at most this many seconds apart")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--prior-camera-pose", a->prior_camera_pose,
                "\"tx ty tz qx qy qz qw\": the camera's pose in the frame the prior describes "
                "(e.g. wheel odometry's base); default: the prior is the camera's");
  c->add_option("--config", a->config, "YAML file of SystemOptions (docs/run.md)");
  c->add_option("--frames", a->frames, "frames A:B (A inclusive, B exclusive; default all)");
  addSequenceCliOptions(c, a->sequence);
  c->add_option("--threads", a->threads, "OpenCV worker threads (0: OpenCV's default)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->callback([a, v] {
    a->variant_given = v->count() > 0;
    runRun(*a);
  });
}

}  // namespace tessera::experiments
