#include "slam/system/system.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <limits>
#include <map>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "slam/core/error.h"
#include "slam/map/keyframe_reference.h"
#include "slam/map/model_agreement.h"
#include "slam/map/model_alignment.h"
#include "slam/map/surfel_map.h"
#include "slam/motion/feature_matching.h"
#include "slam/motion/merge_scores.h"
#include "slam/motion/multimotion.h"
#include "slam/motion/plane_association.h"
#include "slam/motion/plane_baseline.h"
#include "slam/motion/plane_features.h"
#include "slam/motion/statistic_calibration.h"
#include "slam/segment/frame_segmenter.h"
#include "slam/system/body_tracks.h"
#include "slam/system/dense_plane_terms.h"
#include "slam/system/frame_labels.h"
#include "slam/system/opencv_odometry.h"
#include "slam/system/plane_motion_history.h"
#include "slam/system/repeated_frame.h"
#include "slam/track/dense_residuals.h"
#include "slam/track/exposure_gain.h"
#include "slam/track/joint_tracker.h"

namespace tessera::system {

namespace {

using Clock = std::chrono::steady_clock;

// The previous frame's evidence for every current segment, in two parts: the mean of the
// previous frame's per-pixel values over each segment's pixels (at 30 Hz a surface moves a few
// pixels between frames; NaN = none), a full-image pass that needs only the segmentation and so
// runs beside the association; then a plane whose track id was seen takes its own value.
std::vector<double> previousEvidenceMeans(const segment::FrameSegmentation& seg,
                                          const cv::Mat& previous) {
  const int n = seg.numSegments();
  std::vector<double> sum(static_cast<std::size_t>(n), 0.0), count(sum.size(), 0.0);
  const cv::Mat& L = seg.segment_labels;
  for (int v = 0; v < L.rows; ++v) {
    const int* l = L.ptr<int>(v);
    const float* e = previous.ptr<float>(v);
    for (int u = 0; u < L.cols; ++u) {
      if (l[u] >= 0 && l[u] < n && std::isfinite(e[u])) {
        sum[static_cast<std::size_t>(l[u])] += e[u];
        count[static_cast<std::size_t>(l[u])] += 1.0;
      }
    }
  }
  std::vector<double> out(sum.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (count[i] > 0) out[i] = sum[i] / count[i];
  }
  return out;
}

void applyTrackedEvidence(const segment::FrameSegmentation& seg, const std::map<int, double>& by_id,
                          const std::vector<int>& plane_ids, std::vector<double>& out) {
  for (std::size_t i = 0; i < plane_ids.size() && i < seg.planes.size() && i < out.size(); ++i) {
    const auto it = by_id.find(plane_ids[i]);
    if (it != by_id.end()) out[i] = it->second;
  }
}

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

int countValidDepth(const cv::Mat& depth) {
  int n = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) n += (std::isfinite(d[u]) && d[u] > 0.f) ? 1 : 0;
  }
  return n;
}

// T^k for the constant-velocity model over k frames (k = 1: T itself, exactly).
core::SE3 power(const core::SE3& T, int k) {
  if (k == 1) return T;
  return core::SE3::exp(static_cast<double>(k) * T.log());
}

// The segmentation of the dense-static variant: one segment holding every valid pixel, so the
// solver sees the same data as the other variants with a single gamma that stays 1.
void wholeFrameSegmentation(const cv::Mat& depth, segment::FrameSegmentation& s) {
  s.planes.clear();
  s.superpixels.assign(1, segment::Superpixel{});
  s.segment_labels.create(depth.size(), CV_32SC1);
  int valid = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    int* o = s.segment_labels.ptr<int>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const bool ok = std::isfinite(d[u]) && d[u] > 0.f;
      o[u] = ok ? 0 : -1;
      valid += ok ? 1 : 0;
    }
  }
  s.superpixels[0].pixels = valid;
  s.plane_graph = segment::RegionGraph{};
  s.superpixel_graph = segment::RegionGraph{};
  s.superpixel_graph.nodes = 1;
  s.valid_pixels = valid;
  s.planar_pixels = 0;
}

// Per level pixel 0 where its segment is static (gamma >= thr), -1 elsewhere (and where the
// label is no segment): the pixels stage 6's refinement aligns.
cv::Mat staticPixelLabels(const cv::Mat& labels, const std::vector<double>& gamma, double thr) {
  cv::Mat out(labels.size(), CV_32SC1, cv::Scalar(-1));
  const int nseg = static_cast<int>(gamma.size());
  for (int v = 0; v < labels.rows; ++v) {
    const int* l = labels.ptr<int>(v);
    int* o = out.ptr<int>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (l[u] >= 0 && l[u] < nseg && gamma[static_cast<std::size_t>(l[u])] >= thr) o[u] = 0;
    }
  }
  return out;
}

// Stage 6's frame-to-frame anchor (MapOptions::refine_frame_weight): stage 5's reference level,
// the current frame's segment labels at that level and stage 5's gamma.
void setAnchor(map::RefinementInput& ri, const track::PyramidLevel& reference,
               const cv::Mat& labels, const std::vector<double>& gamma) {
  ri.frame_reference = &reference;
  ri.frame_labels = labels;
  ri.frame_gamma = gamma;
}

// What a stage-6 refinement did (coverage, gain, whether applied and how far it moved stage 5's
// motion `before` to `after`).
void recordRefinement(const map::RefinementResult& rr, const core::SE3& before,
                      const core::SE3& after, FrameResult& r) {
  r.map_coverage = rr.coverage;
  r.map_gain = rr.gain;
  r.map_refined = rr.applied;
  if (rr.applied) {
    const core::SE3 d = before.inverse() * after;
    r.map_correction_m = d.translation().norm();
    r.map_correction_deg = core::rotationAngle(d.rotation()) * 180.0 / M_PI;
  }
}

// alpha_s as the dense solver defines it: the share of the labelled valid pixels of a level
// (`labels` resampled to it) whose segment has gamma >= thr.
double staticShare(const cv::Mat& labels, const cv::Mat& depth, const std::vector<double>& gamma,
                   double thr) {
  double n = 0, st = 0;
  for (int v = 0; v < labels.rows; ++v) {
    const int* l = labels.ptr<int>(v);
    const float* z = depth.ptr<float>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (l[u] < 0 || l[u] >= static_cast<int>(gamma.size()) || !(z[u] > 0.0f)) continue;
      n += 1;
      if (gamma[static_cast<std::size_t>(l[u])] >= thr) st += 1;
    }
  }
  return n > 0 ? st / n : 1.0;
}

}  // namespace

std::vector<std::pair<const char*, double>> StageTimings::named() const {
  return {{"segment", segment},
          {"features", features},
          {"matching", matching},
          {"association", association},
          {"multimotion", multimotion},
          {"pyramid", pyramid},
          {"track", track},
          {"map", map},
          {"labels", labels},
          {"total", total}};
}

struct System::State {
  core::SE3 start_pose;
  std::size_t frames = 0;

  // The reference: the last frame whose motion the estimator can start from.
  bool has_reference = false;       // pose (and odometry) of a previous frame are known
  bool reference_has_data = false;  // ... and its images were usable (depth)
  core::SE3 reference_pose;
  std::optional<core::SE3> reference_odometry;
  int frames_since_reference = 0;
  core::SE3 last_motion;  // per-frame motion of the last estimated step
  // skip_repeated_frames: the previous input frame's images, and the last result's labels,
  // static share and pose (what a repeated frame keeps).
  RepeatedFrameDetector repeats;
  cv::Mat last_labels;
  double last_static_share = 1.0;
  core::SE3 last_pose;

  std::unique_ptr<segment::FrameSegmenter> segmenter;
  segment::FrameSegmentation seg_ref, seg_cur;
  std::unique_ptr<motion::FeatureExtractor> extractor;
  motion::FrameFeatures feat_ref;
  cv::Mat depth_ref;
  motion::PlaneIdTracker plane_ids;
  BodyTrackIds body_tracks;
  PlaneMotionHistory history;  // used only with track.history_weight > 0
  // The last tracked frame's gamma evidence (track.temporal_decay > 0): per plane track id, and
  // per pixel (CV_32F, NaN = none) for surfaces without a track (super-pixels, new planes).
  std::map<int, double> evidence_by_id;
  cv::Mat evidence_image;
  std::unique_ptr<track::JointTracker> tracker;
  std::unique_ptr<track::FramePyramid> pyramid_ref;
  std::unique_ptr<OpenCvOdometry> peer;
  // Per plane of seg_ref: its dense motion against the reference's own reference.
  std::vector<std::optional<core::SE3>> dense_ref;
  // Stage 4's pairwise relative-motion history over seg_ref's planes (multimotion.history_decay).
  motion::RelativeMotionHistory motion_history_ref;
  // Stage 4's long baseline: the last frames' planes and features (multimotion.baseline_frames).
  std::optional<motion::PlaneBaseline> baseline;
  // Stage 4's tests calibrated against the sensor (multimotion.calibration_*): a property of
  // the sensor, so kept over the whole sequence (also across frames without association).
  std::optional<motion::StatisticCalibration> calibration;
  std::unique_ptr<map::SurfelMap> map;             // stage 6 (map.enabled)
  std::optional<map::KeyframeReference> keyframe;  // map.keyframe_max_frames without the map
};

System::System(const SystemOptions& options, const core::Intrinsics& K, const core::SE3& start_pose)
    : options_(options.variantAdjusted()), K_(K), state_(std::make_unique<State>()) {
  options_.validate();
  if (!K_.isValid()) throw core::ParameterError("System: invalid intrinsics");
  state_->start_pose = start_pose;
  const Variant v = options_.variant;
  if (variantSegments(v))
    state_->segmenter = std::make_unique<segment::FrameSegmenter>(options_.segment);
  if (variantUsesMultimotion(v)) {
    state_->extractor = std::make_unique<motion::FeatureExtractor>(options_.features);
    if (options_.multimotion.baseline_frames > 0) {
      state_->baseline.emplace(options_.multimotion.baseline_frames);
    }
    state_->calibration.emplace(options_.multimotion);
  }
  state_->history = PlaneMotionHistory(
      PlaneMotionHistoryOptions{options_.track.history_window, options_.track.history_sigma_floor});
  if (variantUsesDenseSolver(v))
    state_->tracker = std::make_unique<track::JointTracker>(options_.track);
  if (variantUsesDenseSolver(v) && options_.map.enabled) {
    state_->map = std::make_unique<map::SurfelMap>(options_.map, options_.track.depthNoise());
  } else if (variantUsesDenseSolver(v) && options_.map.keyframe_max_frames > 0) {
    state_->keyframe.emplace(options_.map.keyframe_max_frames);
  }
  if (v == Variant::kOpenCvRgbd || v == Variant::kOpenCvRgbdIcp) {
    state_->peer =
        std::make_unique<OpenCvOdometry>(v == Variant::kOpenCvRgbdIcp, K_, options_.opencv);
  }
}

System::~System() = default;

bool System::writeMap(const std::string& path) const {
  if (!state_->map) return false;
  state_->map->writePly(path);
  return true;
}

FrameResult System::track(const FrameInput& in) {
  const auto t_start = Clock::now();
  State& s = *state_;
  const Variant variant = options_.variant;
  FrameResult r;
  r.stamp = in.stamp;
  r.index = s.frames++;
  const std::string where =
      "frame " + std::to_string(r.index) + " (stamp " + std::to_string(in.stamp) + ")";

  if (in.bgr.type() != CV_8UC3 || in.bgr.cols != K_.width || in.bgr.rows != K_.height) {
    throw core::ParameterError(where + ": colour must be CV_8UC3 of the intrinsics' size " +
                               std::to_string(K_.width) + "x" + std::to_string(K_.height));
  }
  if (!in.depth.empty() && (in.depth.type() != CV_32FC1 || in.depth.size() != in.bgr.size())) {
    throw core::ParameterError(where + ": depth must be CV_32FC1 of the colour image's size");
  }
  if (variantNeedsPrior(variant) && !in.odometry) {
    throw core::InputError(
        where, "variant " + variantName(variant) + " needs an odometry pose for every frame");
  }
  const cv::Mat depth =
      in.depth.empty() ? cv::Mat(in.bgr.size(), CV_32FC1, cv::Scalar(0.f)) : in.depth;
  const int valid = countValidDepth(depth);
  r.valid_depth_share = static_cast<double>(valid) / (depth.rows * depth.cols);
  const bool depth_ok = valid > 0 && r.valid_depth_share >= options_.min_valid_depth_fraction;

  // The two stand-ins for a measured motion from the reference: the odometry increment and the
  // constant-velocity model (the last measured per-frame motion, once per elapsed frame).
  // Only the variants that use the prior ever see it (a static-world baseline or `ours` must not
  // fall back to odometry either).
  std::optional<core::SE3> odometry_T;
  const bool uses_odometry = variantNeedsPrior(variant);
  if (uses_odometry && in.odometry && s.reference_odometry) {
    odometry_T = s.reference_odometry->inverse() * *in.odometry;
  }
  const core::SE3 velocity_T = power(s.last_motion, s.frames_since_reference + 1);
  auto fallbackMotion = [&](const std::string& why) {
    r.tracked = false;
    if (odometry_T) {
      r.fallback = why + ": odometry prior";
      return *odometry_T;
    }
    r.fallback = why + ": constant velocity";
    return velocity_T;
  };
  // The camera-to-world pose of this frame after motion T from the reference.
  auto poseAfter = [&](const core::SE3& T) {
    return s.has_reference ? s.reference_pose * T : s.start_pose;
  };
  // `elapsed` false: the frame is the previous capture again (no frame time passed for the
  // constant-velocity model).
  auto finish = [&](const core::SE3& T, bool becomes_reference, bool measured,
                    bool elapsed = true) {
    r.T_prev_cur = T;
    r.pose = poseAfter(T);
    if (options_.skip_repeated_frames) {
      s.last_labels = r.labels.clone();  // the caller owns r.labels
      s.last_static_share = r.static_share;
      s.last_pose = r.pose;
    }
    if (becomes_reference) {
      if (measured && s.has_reference) {
        const int k = s.frames_since_reference + 1;
        s.last_motion = k == 1 ? T : core::SE3::exp(T.log() / static_cast<double>(k));
      }
      s.reference_pose = r.pose;
      s.reference_odometry = in.odometry;
      s.frames_since_reference = 0;
      s.has_reference = true;
    } else {
      if (!s.has_reference) {
        s.reference_pose = r.pose;
        s.reference_odometry = in.odometry;
        s.has_reference = true;
      } else if (elapsed) {
        ++s.frames_since_reference;
      }
    }
    r.timings.total = msSince(t_start);
    return r;
  };

  // ---- prior-only: the odometry itself, re-anchored at the start pose ----------------------
  if (variant == Variant::kPriorOnly) {
    const auto t0 = Clock::now();
    r.labels = staticLabels(depth);
    r.timings.labels = msSince(t0);
    if (!s.has_reference) {
      r.tracked = false;
      r.fallback = "first frame";
    }
    s.reference_has_data = true;
    return finish(odometry_T.value_or(core::SE3()), true, true);
  }

  const Repeat repeat =
      options_.skip_repeated_frames ? s.repeats.next(in.bgr, depth) : Repeat::kNone;

  if (!depth_ok) {
    r.labels = staticLabels(depth);
    r.labels.setTo(cv::Scalar(kLabelNoDepth));
    if (!s.has_reference) {
      r.tracked = false;
      r.fallback = "first frame without valid depth";
      return finish(core::SE3(), false, false);
    }
    return finish(fallbackMotion("no valid depth"), false, false);
  }

  // ---- a repeated image: stale sensor data, not measured (skip_repeated_frames) -----------
  if (repeat != Repeat::kNone && s.has_reference && s.reference_has_data) {
    r.repeated = repeatName(repeat);
    r.labels = repeatedLabels(s.last_labels, depth);
    r.static_share = s.last_static_share;
    if (repeat == Repeat::kBoth && !odometry_T) {
      // Both images repeat: the previous capture again. Its pose, and no frame time elapsed for
      // the constant-velocity model (7-Scenes' ground truth moves 0.2-1.7 mm on such frames,
      // 8-17 mm on the others). With odometry the prior's increment says how far it moved.
      r.tracked = false;
      r.fallback = "repeated colour and depth image: the previous frame's pose";
      return finish(s.reference_pose.inverse() * s.last_pose, false, false, false);
    }
    const std::string what = repeat == Repeat::kBoth ? "colour and depth" : r.repeated;
    return finish(fallbackMotion("repeated " + what + " image"), false, false);
  }

  // ---- OpenCV peers -------------------------------------------------------------------------
  if (s.peer) {
    auto t0 = Clock::now();
    const std::optional<core::SE3> T = s.peer->track(in.bgr, depth);
    r.timings.track = msSince(t0);
    t0 = Clock::now();
    r.labels = staticLabels(depth);
    r.timings.labels = msSince(t0);
    const bool had_data = s.reference_has_data;
    s.reference_has_data = true;
    if (!s.has_reference) {
      r.tracked = false;
      r.fallback = "first frame";
      return finish(core::SE3(), true, false);
    }
    if (T) return finish(*T, true, true);
    return finish(fallbackMotion(had_data ? "OpenCV odometry failed" : "no reference with depth"),
                  true, false);
  }

  // ---- dense variants: stages 1-5 -----------------------------------------------------------
  // One grey image for ORB and the dense solver's pyramid (both would convert the same way).
  cv::Mat grey;
  cv::cvtColor(in.bgr, grey, cv::COLOR_BGR2GRAY);
  // The ORB pass needs only the image and the depth (FeatureExtractor::detect), and so does
  // the dense solver's pyramid, so with more than one OpenCV thread both run on a second thread
  // beside the segmentation, which is mostly sequential (kitchen, 2 threads: ORB ~5 ms and the
  // pyramid ~4 ms beside the segmentation's ~11); the keypoints are tied to the segments
  // afterwards (attach). Declared before their future: a throwing segmenter waits for the pass
  // (std::async's shared state joins) before `orb_cur` and `pyramid` go away.
  motion::OrbFeatures orb_cur;
  std::unique_ptr<track::FramePyramid> pyramid;
  double pyramid_ms = 0.0;
  auto buildPyramid = [&] {
    const auto t = Clock::now();
    pyramid = std::make_unique<track::FramePyramid>(
        track::FramePyramid::build(grey, depth, K_, options_.track));
    pyramid_ms = msSince(t);
  };
  const bool parallel = cv::getNumThreads() > 1;
  auto orbPass = [&] { orb_cur = s.extractor->detect(grey, depth); };
  // Both chains below wait for it (the features need the keypoints, the other the pyramid).
  std::shared_future<void> orb_done;
  if (s.extractor && parallel) {
    orb_done = std::async(std::launch::async, [&] {
                 orbPass();
                 buildPyramid();
               }).share();
  }
  auto t0 = Clock::now();
  if (s.segmenter) {
    s.segmenter->segment(in.bgr, depth, K_, s.seg_cur);
  } else {
    wholeFrameSegmentation(depth, s.seg_cur);
  }
  r.timings.segment = msSince(t0);
  const segment::FrameSegmentation& seg = s.seg_cur;
  r.planes = static_cast<int>(seg.planes.size());
  r.superpixels = static_cast<int>(seg.superpixels.size());

  const bool can_estimate = s.has_reference && s.reference_has_data;
  // The motion prior of this variant: the odometry for ours-prior, the constant-velocity model
  // for ours (docs/run.md), none for the static-world variants.
  std::optional<core::SE3> prior_T;
  if (variant == Variant::kOursPrior) prior_T = odometry_T;
  if (variant == Variant::kOurs) prior_T = velocity_T;

  motion::FrameFeatures feat_cur;
  track::SegmentPriors priors;
  std::vector<int> body_of_plane(seg.planes.size(), -1);
  // This pair's dense plane motions, kept for the next pair's starts (dense_previous_start).
  std::vector<std::optional<core::SE3>> dense_cur;
  motion::RelativeMotionHistory motion_history_cur;  // this pair's, for the next pair
  std::vector<motion::KeypointMatch> matches;
  std::optional<motion::PlaneAssociation> assoc;
  // Two independent chains after the segmentation: (features -> matching) and (association,
  // exposure). With more than one OpenCV thread the first runs on a second thread; each chain
  // reads only this frame's inputs and the reference, so the result does not depend on it.
  auto featureChain = [&] {
    if (!s.extractor) return;
    if (orb_done.valid()) {
      orb_done.get();  // rethrows the ORB pass's exception
    } else {
      orbPass();
    }
    feat_cur = s.extractor->attach(orb_cur, depth, K_, seg);
    r.timings.features = feat_cur.ms;  // ORB pass (beside the segmentation) + attach
    if (can_estimate) {
      const auto t = Clock::now();
      matches = motion::matchFeatures(s.feat_ref, feat_cur, options_.matching);
      r.timings.matching = msSince(t);
    }
  };
  // The temporal evidence's per-pixel part (previousEvidenceMeans).
  const bool carry_evidence = can_estimate && options_.track.temporal_decay > 0 &&
                              !s.evidence_image.empty() &&
                              s.evidence_image.size() == seg.segment_labels.size();
  std::vector<double> evidence_means;
  auto otherChain = [&] {
    if (carry_evidence) evidence_means = previousEvidenceMeans(seg, s.evidence_image);
    auto t = Clock::now();
    if (s.extractor && can_estimate) {
      std::optional<core::SE3> T_cur_prev;
      if (options_.association_uses_prior && prior_T) T_cur_prev = prior_T->inverse();
      assoc = motion::associatePlanes(s.seg_ref, seg, K_, options_.association, T_cur_prev,
                                      s.depth_ref);
      r.timings.association = msSince(t);
    }
    if (orb_done.valid()) {
      orb_done.get();  // the pyramid (built after the ORB pass); rethrows its exception
    } else {
      buildPyramid();
    }
    t = Clock::now();
    if (can_estimate) {
      r.exposure_gain = track::compensateExposure(s.pyramid_ref.get(), *pyramid,
                                                  prior_T.value_or(velocity_T), options_.track);
    }
    r.timings.pyramid = pyramid_ms + msSince(t);
  };
  if (s.extractor && parallel) {
    std::future<void> features_done = std::async(std::launch::async, featureChain);
    std::exception_ptr other_error;
    try {
      otherChain();
    } catch (...) {
      other_error = std::current_exception();
    }
    features_done.get();  // rethrows the feature chain's exception
    if (other_error) std::rethrow_exception(other_error);
  } else {
    featureChain();
    otherChain();
  }
  if (s.extractor) {
    if (can_estimate) {
      t0 = Clock::now();
      s.plane_ids.update(&*assoc, seg.planes.size());
      r.timings.association += msSince(t0);
      t0 = Clock::now();
      const DenseEvidence dense{s.pyramid_ref.get(), pyramid.get(), prior_T.value_or(velocity_T),
                                &options_.track, &s.dense_ref};
      // The long baseline: the reference's motion guess chains the tracked poses to the
      // previous frame with this step's prior.
      motion::RelativeMotionHistory baseline_pairs;
      if (s.baseline && s.baseline->referencePose()) {
        const core::SE3 guess = s.baseline->referencePose()->inverse() * s.reference_pose *
                                prior_T.value_or(velocity_T);
        baseline_pairs = s.baseline
                             ->compare(seg, feat_cur, s.plane_ids.ids(), guess, options_.matching,
                                       options_.multimotion.plane, options_.multimotion.parallel)
                             .pairs;
      }
      motion::MultimotionResult mm = segmentMultimotionWithDense(
          s.seg_ref, seg, s.feat_ref, feat_cur, matches, *assoc, options_.multimotion, prior_T,
          &dense, &s.motion_history_ref, &baseline_pairs, s.calibration->scales());
      r.statistic_scales = mm.scales;
      s.calibration->push(std::move(mm.samples));
      motion_history_cur = std::move(mm.history);
      // Each plane's own dense motion: the next pair's starts (dense_previous_start) and the
      // ratio gate's margin (TrackOptions::ratio_margin_quantile).
      const bool margin = options_.track.ratio_margin_quantile > 0;
      if (options_.multimotion.plane.dense_previous_start || margin) {
        std::vector<std::optional<core::SE3>> dense_now = denseMotions(mm);
        if (margin) priors.plane_motions = dense_now;
        if (options_.multimotion.plane.dense_previous_start) dense_cur = std::move(dense_now);
      }
      r.timings.multimotion = msSince(t0);
      body_of_plane = mm.body_of_plane;
      priors.body_of_plane = mm.body_of_plane;
      for (const motion::RigidBody& b : mm.bodies) {
        track::SegmentPriors::Body body;
        body.T = b.prior.T;
        body.covariance = b.prior.covariance;
        if (options_.track.body_covariance_calibrated) body.covariance *= mm.scales.frame;
        body.reliable = b.prior.reliable;
        if (options_.track.initial_from_dense_bodies) body.start_T = b.prior.dense_T;
        priors.bodies.push_back(body);
      }
      // G_r's plane-edge weight: b_ij, discounted where the keypoints could not have seen a
      // box-sized motion between the two planes (TrackOptions::smoothness_reference_translation).
      for (const motion::PlaneEdgeScore& e : mm.edges) {
        priors.plane_edge_b.push_back(motion::smoothnessWeight(
            e.score, mm.planes[static_cast<std::size_t>(e.a)],
            mm.planes[static_cast<std::size_t>(e.b)],
            options_.track.smoothness_reference_translation, options_.multimotion.lambda_2));
      }
      r.bodies = static_cast<int>(mm.bodies.size());
    } else {
      s.plane_ids.update(nullptr, seg.planes.size());
      if (s.baseline) s.baseline->clear();  // new plane ids: the ring's cannot be followed
    }
  }

  core::SE3 T;
  bool measured = false;
  double last_prior_weight = 0.0;  // H's weight in this frame's solve (stage 6 reuses it)
  std::vector<double> gamma(seg.numSegments(), 1.0);
  // This frame's gamma evidence, carried to the next (track.temporal_decay > 0; empty = none);
  // stage 6's keyframe veto may still drop parts of it.
  std::vector<double> evidence_now;
  const std::vector<int>& plane_id_now = s.plane_ids.ids();
  // Multi-frame motion evidence of every plane's track, from the frames before this one; the
  // centroid is placed in the world by the warm start (the solver has not run yet).
  if (can_estimate && s.extractor && options_.track.history_weight > 0) {
    const core::SE3 Tw = s.reference_pose * prior_T.value_or(velocity_T);
    priors.history_frames.assign(seg.planes.size(), 0);
    priors.history_d2.assign(seg.planes.size(), 0.0);
    for (std::size_t i = 0; i < seg.planes.size() && i < plane_id_now.size(); ++i) {
      const PlaneMotionHistory::Evidence e =
          s.history.evidence(plane_id_now[i], Tw * seg.planes[i].centroid);
      priors.history_frames[i] = e.frames;
      priors.history_d2[i] = e.d2;
    }
  }
  if (carry_evidence) {
    priors.carried_evidence = std::move(evidence_means);
    applyTrackedEvidence(seg, s.evidence_by_id, plane_id_now, priors.carried_evidence);
  }
  s.evidence_image.release();  // set again below only by a valid solve
  s.evidence_by_id.clear();
  if (can_estimate) {
    t0 = Clock::now();
    track::TrackInput ti;
    ti.prev = s.pyramid_ref.get();
    ti.cur = pyramid.get();
    ti.segmentation = &seg;
    ti.priors = std::move(priors);
    if (ti.priors.body_of_plane.empty()) ti.priors.body_of_plane.assign(seg.planes.size(), -1);
    ti.odometry = prior_T;
    ti.odometry_measured = variant == Variant::kOursPrior;
    // Warm start: the prior when there is one, else the constant-velocity model.
    ti.initial = prior_T.value_or(velocity_T);
    const track::TrackResult tr = s.tracker->track(ti);
    r.timings.track = msSince(t0);
    T = tr.T_prev_cur;
    last_prior_weight = tr.prior_weight;
    r.track_restarted = tr.restarted;
    if (tr.valid) {
      measured = true;
      if (s.extractor && options_.track.history_weight > 0) {
        // Each plane's step is its body's measured motion (an unreliable body: not measured).
        std::vector<PlaneMotionHistory::Observation> obs;
        for (std::size_t i = 0; i < seg.planes.size() && i < plane_id_now.size(); ++i) {
          const int b = ti.priors.body_of_plane[i];
          if (b < 0) continue;
          const track::SegmentPriors::Body& body = ti.priors.bodies[static_cast<std::size_t>(b)];
          obs.push_back({plane_id_now[i], body.T,
                         body.reliable ? body.covariance : core::Mat6::Zero(),
                         body.T * seg.planes[i].centroid});
        }
        s.history.update(obs, s.reference_pose, T);
      }
      if (options_.track.estimate_gamma) {
        gamma = tr.gamma;
        r.static_share = tr.static_share;
      }
      if (options_.track.temporal_decay > 0) evidence_now = tr.evidence;
    } else {
      r.tracked = false;
      r.fallback = "solver not valid (" + tr.message +
                   "): " + (ti.odometry ? "odometry prior" : "warm start");
    }
  } else if (s.has_reference) {
    T = fallbackMotion("no reference with depth");
  } else {
    r.tracked = false;
    r.fallback = "first frame";
  }

  // ---- stage 6 without a map: refine against the keyframe (map.keyframe_max_frames) ---------
  if (s.keyframe && pyramid) {
    t0 = Clock::now();
    // The finest level the keyframe aligns (map.keyframe_denoised, the variant's choice).
    const bool denoised = options_.map.keyframe_denoised == 1;
    auto finest = [&](const track::FramePyramid& p) -> const track::PyramidLevel& {
      return denoised ? p.alignmentLevel(0) : p.level(0);
    };
    const track::PyramidLevel& L0 = finest(*pyramid);
    bool refined = false;
    if (measured && s.keyframe->valid()) {
      const cv::Mat lab = track::resampleLabels(seg.segment_labels, *pyramid, 0);
      map::RefinementInput ri;
      ri.cur = &L0;
      ri.static_labels = staticPixelLabels(lab, gamma, options_.track.static_threshold);
      // H only toward a measured odometry: the constant-velocity model is the previous frame's
      // refined motion, so pulling toward it feeds the refinement's own bias back every frame
      // (`ours` on stop-restart, N 10: 10.9 cm with it, 3.7 without; docs/map.md "Session 20").
      if (variant == Variant::kOursPrior && prior_T) {
        ri.odometry = prior_T;
        ri.prior_weight = last_prior_weight;
      }
      if (options_.map.refine_frame_weight > 0.0) setAnchor(ri, finest(*s.pyramid_ref), lab, gamma);
      const core::SE3 before = T;
      const map::RefinementResult rr =
          s.keyframe->refine(ri, s.reference_pose, T, options_.map, options_.track);
      recordRefinement(rr, before, T, r);
      refined = rr.applied;
      if (rr.applied && options_.map.keyframe_veto_ratio > 0 && options_.track.estimate_gamma) {
        // The keyframe judges stage 5's dynamic segments at the refined pose
        // (MapOptions::keyframe_veto_ratio); a cleared segment carries no evidence for dynamic.
        const double thr = options_.track.static_threshold;
        const std::vector<map::SegmentAgreement> agree = map::segmentAgreement(
            s.keyframe->level(), L0, lab, static_cast<int>(gamma.size()),
            s.keyframe->chainTo(s.reference_pose) * T, options_.map.veto_sigmas, options_.track);
        const std::vector<int> cleared = map::applyKeyframeVeto(agree, options_.map, thr, gamma);
        for (int i : cleared) {
          const std::size_t k = static_cast<std::size_t>(i);
          if (k < evidence_now.size() && evidence_now[k] > 0) evidence_now[k] = 0.0;
        }
        if (!cleared.empty()) r.static_share = staticShare(lab, L0.depth, gamma, thr);
        r.keyframe_cleared = static_cast<int>(cleared.size());
      }
    }
    s.keyframe->advance(L0, s.has_reference ? s.reference_pose * T : s.start_pose, measured,
                        refined);
    r.timings.map = msSince(t0);
  }

  if (!evidence_now.empty()) {
    // (Plane track ids exist only with the plane extractor; without it the list is empty.)
    for (std::size_t i = 0; i < seg.planes.size() && i < plane_id_now.size(); ++i) {
      if (i < evidence_now.size() && std::isfinite(evidence_now[i])) {
        s.evidence_by_id[plane_id_now[i]] = evidence_now[i];
      }
    }
    s.evidence_image = track::segmentValueImage(seg.segment_labels, evidence_now);
  }

  // ---- stage 6: refine against the map's prediction, fuse the static pixels ----------------
  if (s.map && (measured || !s.has_reference)) {
    t0 = Clock::now();
    const track::PyramidLevel& L0 = pyramid->level(0);
    const cv::Mat lab = track::resampleLabels(seg.segment_labels, *pyramid, 0);
    // Per finest-level pixel its segment's gamma (every pixel static before the first solve)
    // as the fusion weight (0 without a segment), and the static pixels the refinement aligns.
    const double thr = options_.track.static_threshold;
    const int nseg = static_cast<int>(gamma.size());
    auto perPixel = [&](cv::Mat& weight, cv::Mat& static_labels) {
      weight = track::segmentValueImage(
          lab, options_.map.fuse_all_pixels ? std::vector<double>(gamma.size(), 1.0) : gamma);
      cv::patchNaNs(weight, 0.0);
      static_labels = staticPixelLabels(
          lab, gamma,
          options_.map.align_all_pixels ? -std::numeric_limits<double>::infinity() : thr);
    };
    cv::Mat weight, static_labels;
    perPixel(weight, static_labels);
    if (measured) {
      const map::Prediction pred = s.map->render(s.reference_pose, L0.K);
      if (pred.valid > 0) {
        const track::PyramidLevel model =
            track::buildLevel(pred.grey, pred.depth, L0.K, options_.track);
        map::RefinementInput ri;
        ri.model = &model;
        ri.cur = &L0;
        ri.static_labels = static_labels;
        ri.initial = T;
        ri.odometry = prior_T;
        ri.prior_weight = last_prior_weight;
        if (options_.map.refine_frame_weight > 0.0) {
          setAnchor(ri, s.pyramid_ref->level(0), lab, gamma);
        }
        const map::RefinementResult rr = map::refineAgainstModel(ri, options_.map, options_.track);
        recordRefinement(rr, T, rr.T_prev_cur, r);
        if (rr.applied) T = rr.T_prev_cur;
        if ((options_.map.static_veto || options_.map.dynamic_kb > 0) && rr.applied &&
            options_.track.estimate_gamma) {
          // The labels are judged against the refinement's prediction, or against their own
          // young map (veto_confidence).
          track::PyramidLevel young;
          if (options_.map.veto_confidence >= 0) {
            const map::Prediction vp =
                s.map->render(s.reference_pose, L0.K, options_.map.veto_confidence);
            young = track::buildLevel(vp.grey, vp.depth, L0.K, options_.track);
          }
          const std::vector<map::SegmentAgreement> agree =
              map::segmentAgreement(young.depth.empty() ? model : young, L0, lab, nseg, T,
                                    options_.map.veto_sigmas, options_.track);
          const bool to_dynamic = map::applyDynamicVeto(agree, options_.map, thr, gamma);
          const bool to_static = map::applyStaticVeto(agree, options_.map, thr, gamma);
          if (to_dynamic || to_static) {
            perPixel(weight, static_labels);
            r.static_share = staticShare(lab, L0.depth, gamma, thr);
          }
        }
      }
    }
    const core::SE3 pose = s.has_reference ? s.reference_pose * T : s.start_pose;
    s.map->fuse(L0, pose, weight, static_cast<int>(r.index));
    r.map_surfels = static_cast<int>(s.map->surfels().size());
    r.timings.map = msSince(t0);
  }

  // ---- labels -------------------------------------------------------------------------------
  t0 = Clock::now();
  if (s.segmenter && measured && options_.track.estimate_gamma) {
    const double thr = options_.track.static_threshold;
    std::vector<bool> dynamic(seg.planes.size());
    std::vector<int> pixels(seg.planes.size());
    for (std::size_t i = 0; i < seg.planes.size(); ++i) {
      dynamic[i] = gamma[i] < thr;
      pixels[i] = seg.planes[i].pixels;
    }
    std::vector<int> ids = s.plane_ids.ids();
    if (ids.size() != seg.planes.size()) {  // no plane ids (sf-like has no planes anyway)
      ids.resize(seg.planes.size());
      for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
    }
    const std::vector<int> track_of_plane =
        s.body_tracks.update(ids, body_of_plane, dynamic, pixels);
    r.labels = labelsFromGamma(seg, gamma, thr, track_of_plane);
    std::set<int> distinct;
    for (int id : track_of_plane) {
      if (id > 0) distinct.insert(id);
    }
    r.dynamic_tracks = static_cast<int>(distinct.size());
  } else {
    r.labels = staticLabels(depth);
  }
  r.timings.labels = msSince(t0);

  // ---- frame t becomes the reference of t+1 -------------------------------------------------
  if (s.baseline) {
    s.baseline->push(seg, feat_cur, s.plane_ids.ids(), poseAfter(T));
  }
  std::swap(s.seg_ref, s.seg_cur);
  s.feat_ref = std::move(feat_cur);
  s.depth_ref = depth.clone();
  s.pyramid_ref = std::move(pyramid);
  s.dense_ref = std::move(dense_cur);
  s.motion_history_ref = std::move(motion_history_cur);
  s.reference_has_data = true;
  return finish(T, true, measured);
}

}  // namespace tessera::system
