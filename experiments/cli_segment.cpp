// `tessera segment SEQ_DIR --out DIR [--frames A:B]`: stage 1 (planes, super-pixels, region
// graphs) on every frame of a TUM-layout sequence. Per frame DIR/NNNNNN.png, an overlay (planes
// in colour with their ids, super-pixel borders, no-depth darkened), and DIR/NNNNNN.json with the
// planes, super-pixels and graphs (schema in docs/segment.md); DIR/summary.json at the end.
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "datasets/tum_sequence.h"
#include "experiments/cli.h"
#include "experiments/frame_range.h"
#include "experiments/json_output.h"
#include "experiments/segment_evaluation.h"
#include "experiments/sequence_cli_options.h"
#include "slam/core/atomic_file.h"
#include "slam/core/error.h"
#include "slam/motion/feature_matching.h"
#include "slam/motion/multimotion.h"
#include "slam/motion/plane_association.h"
#include "slam/motion/plane_baseline.h"
#include "slam/motion/plane_features.h"
#include "slam/motion/statistic_calibration.h"
#include "slam/segment/frame_segmenter.h"
#include "slam/segment/segmentation_overlay.h"
#include "slam/system/dense_plane_terms.h"
#include "slam/system/repeated_frame.h"
#include "slam/system/system_options.h"
#include "slam/track/exposure_gain.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::experiments {

namespace {

struct SegmentArgs {
  std::string dir, out, frames, options, config;
  SequenceCliOptions sequence;
  bool no_overlay = false;
  bool no_motion = false;
  bool evaluate = false;
  bool segments = false;
};

nlohmann::ordered_json vec(const core::Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::ordered_json graphJson(const segment::RegionGraph& g) {
  nlohmann::ordered_json edges = nlohmann::ordered_json::array();
  for (const segment::RegionEdge& e : g.edges) {
    edges.push_back({{"a", e.a},
                     {"b", e.b},
                     {"border", e.border},
                     {"median_gap", e.median_gap},
                     {"mean_depth", e.mean_depth}});
  }
  return edges;
}

nlohmann::ordered_json frameJson(std::size_t index, const datasets::TumFrameInfo& info,
                                 const segment::FrameSegmentation& s) {
  nlohmann::ordered_json j;
  j["frame"] = index;
  j["stamp"] = info.stamp;
  j["rgb"] = info.rgb_path;
  j["depth"] = info.depth_path;
  j["width"] = s.segment_labels.cols;
  j["height"] = s.segment_labels.rows;
  j["valid_pixels"] = s.valid_pixels;
  j["planar_pixels"] = s.planar_pixels;
  j["planar_share"] = s.planarShare();
  nlohmann::ordered_json planes = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.planes.size(); ++i) {
    const segment::Plane& p = s.planes[i];
    planes.push_back({{"id", i},
                      {"normal", vec(p.normal)},
                      {"d", p.d},
                      {"pixels", p.pixels},
                      {"mse", p.mse},
                      {"centroid", vec(p.centroid)}});
  }
  j["planes"] = planes;
  nlohmann::ordered_json sps = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.superpixels.size(); ++i) {
    const segment::Superpixel& sp = s.superpixels[i];
    sps.push_back({{"id", i},
                   {"segment", s.planes.size() + i},
                   {"pixels", sp.pixels},
                   {"mean_depth", sp.mean_depth},
                   {"image_centroid", {sp.image_centroid.x(), sp.image_centroid.y()}}});
  }
  j["superpixels"] = sps;
  j["plane_graph"] = graphJson(s.plane_graph);
  j["superpixel_graph"] = graphJson(s.superpixel_graph);
  const segment::SegmentTimings& t = s.timings;
  j["timings_ms"] = {{"planes", t.planes.total_ms},  {"cloud", t.planes.cloud_ms},
                     {"blocks", t.planes.blocks_ms}, {"merge", t.planes.merge_ms},
                     {"refine", t.planes.refine_ms}, {"superpixels", t.superpixels_ms},
                     {"graphs", t.graphs_ms},        {"total", t.total_ms}};
  return j;
}

// Stages 2-4 of one frame pair, for the JSON: persistent ids, the association, the bodies with
// their motion priors and the merge scores b of E_p.
nlohmann::ordered_json motionJson(const std::vector<int>& ids, const motion::PlaneAssociation* a,
                                  const motion::MultimotionResult* m,
                                  const motion::FrameFeatures& f) {
  nlohmann::ordered_json j;
  j["plane_ids"] = ids;
  j["keypoints"] = f.size();
  nlohmann::ordered_json kp = nlohmann::ordered_json::array();
  for (const auto& v : f.per_plane) kp.push_back(v.size());
  j["keypoints_per_plane"] = kp;
  if (a) j["prev_plane"] = a->prev_of_cur;
  if (!m) return j;
  nlohmann::ordered_json bodies = nlohmann::ordered_json::array();
  for (std::size_t b = 0; b < m->bodies.size(); ++b) {
    const motion::RigidBody& body = m->bodies[b];
    const core::SE3& T = body.prior.T;
    const Eigen::Quaterniond q = T.quaternion();
    const core::Mat6& C = body.prior.covariance;
    bodies.push_back(
        {{"id", b},
         {"planes", body.planes},
         {"T_prev_cur", {{"t", vec(T.translation())}, {"q_xyzw", {q.x(), q.y(), q.z(), q.w()}}}},
         {"sigma_t_m", {std::sqrt(C(0, 0)), std::sqrt(C(1, 1)), std::sqrt(C(2, 2))}},
         {"sigma_r_rad", {std::sqrt(C(3, 3)), std::sqrt(C(4, 4)), std::sqrt(C(5, 5))}},
         {"keypoints", body.prior.keypoints},
         {"inliers", body.prior.inliers},
         {"reliable", body.prior.reliable}});
    if (const auto& D = body.prior.dense_T; D) {
      const Eigen::Quaterniond qd = D->quaternion();
      bodies.back()["dense_T_prev_cur"] = {{"t", vec(D->translation())},
                                           {"q_xyzw", {qd.x(), qd.y(), qd.z(), qd.w()}}};
    }
  }
  j["bodies"] = bodies;
  j["body_of_plane"] = m->body_of_plane;
  nlohmann::ordered_json edges = nlohmann::ordered_json::array();
  for (const motion::PlaneEdgeScore& e : m->edges) {
    edges.push_back({{"a", e.a}, {"b", e.b}, {"f", e.f}, {"b_score", e.score}});
  }
  j["merge_scores"] = edges;
  j["statistic_scales"] = {
      {"frame", m->scales.frame}, {"history", m->scales.history}, {"baseline", m->scales.baseline}};
  nlohmann::ordered_json status = nlohmann::ordered_json::array();
  for (const motion::PlaneMotion& pm : m->planes) status.push_back(motion::toString(pm.status));
  j["plane_motion_status"] = status;
  j["timings_ms"] = {{"multimotion", m->timings.total_ms}};
  return j;
}

// The overlay's second panel: bodies, labelled with how far each moves relative to body 0 (the
// body of the largest plane) in this frame pair, and the merge scores of E_p.
segment::OverlayOptions overlayOptions(const std::vector<int>& ids,
                                       const motion::MultimotionResult* m) {
  segment::OverlayOptions o;
  o.plane_ids = ids;
  if (!m) {  // first frame: the body panel is there (same layout in every frame), but empty
    o.plane_groups.assign(ids.size(), -1);
    o.group_caption = "first frame: no motion yet";
    return o;
  }
  o.plane_groups = m->body_of_plane;
  const core::SE3 ref = m->bodies.empty() ? core::SE3() : m->bodies[0].prior.T;
  for (std::size_t b = 0; b < m->bodies.size(); ++b) {
    const core::SE3 rel = ref.inverse() * m->bodies[b].prior.T;
    const double deg = Eigen::AngleAxisd(rel.rotation()).angle() * 180.0 / M_PI;
    o.group_labels.push_back(
        b == 0 ? std::string("B0")
               : fmt::format("B{} {:.1f}cm {:.1f}d", b, 100.0 * rel.translation().norm(), deg));
  }
  for (const motion::PlaneEdgeScore& e : m->edges) o.edges.push_back({e.a, e.b, e.score});
  int reliable = 0;
  for (const auto& b : m->bodies) reliable += b.prior.reliable ? 1 : 0;
  o.group_caption = fmt::format(
      "{} rigid bodies ({} reliable); lines: merge score b (red 0, "
      "green 1); {:.1f} ms",
      m->bodies.size(), reliable, m->timings.total_ms);
  return o;
}

void writePng(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> buf;
  if (!cv::imencode(".png", image, buf)) throw core::InputError(path, "PNG encoding failed");
  // Atomic: the bytes go to core::temporaryPathFor(path) and are renamed over it when complete.
  core::writeFileAtomically(path, std::string(buf.begin(), buf.end()));
}

// i(p) as a 16-bit PNG: METHOD.md's 1-based segment index (1..P planes, P+1..P+S super-pixels),
// 0 = no valid depth. A frame with more than 65535 segments cannot be written losslessly.
cv::Mat segmentIndexImage(const segment::FrameSegmentation& s, const std::string& path) {
  if (s.numSegments() > 65535) {
    throw core::InputError(path,
                           fmt::format("{} segments do not fit a 16-bit PNG", s.numSegments()));
  }
  cv::Mat out(s.segment_labels.size(), CV_16UC1);
  for (int v = 0; v < out.rows; ++v) {
    const int* in = s.segment_labels.ptr<int>(v);
    auto* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < out.cols; ++u) o[u] = static_cast<std::uint16_t>(in[u] + 1);
  }
  return out;
}

void runSegment(const SegmentArgs& a) {
  const datasets::TumSequence seq(a.dir, toSequenceOptions(a.sequence));
  if (!a.options.empty() && !a.config.empty()) {
    throw core::ParameterError(
        "--options and --config: give one (--config's segment: section "
        "takes the SegmentOptions)");
  }
  // With --config, stages 1-4 run with the settings `tessera run --config` gives them.
  const system::SystemOptions sys =
      a.config.empty() ? system::SystemOptions{} : system::SystemOptions::fromYaml(a.config);
  const segment::SegmentOptions opt =
      !a.options.empty() ? segment::SegmentOptions::fromYaml(a.options) : sys.segment;
  const auto [first, last] = parseFrameRange(a.frames, seq.size());
  if (first >= last) {
    throw core::ParameterError("--frames '" + a.frames + "' selects no frame of " + a.dir + " (" +
                               std::to_string(seq.size()) + " frames)");
  }
  core::ensureDirectory(a.out);
  nlohmann::ordered_json summary_frames = nlohmann::ordered_json::array();
  double planes = 0, share = 0, sps = 0, ms = 0;
  segment::FrameSegmenter segmenter(opt);  // buffers reused from frame to frame
  segment::FrameSegmentation s, s_prev;
  const motion::FeatureExtractor features(sys.features);
  motion::FrameFeatures f_prev;
  motion::PlaneIdTracker ids;
  std::shared_ptr<SegmentEvaluator> evaluator;
  nlohmann::ordered_json eval_frames = nlohmann::ordered_json::array();
  if (a.evaluate) {
    std::shared_ptr<SyntheticGroundTruth> gt;
    if (SyntheticGroundTruth::available(a.dir)) {
      gt = std::make_shared<SyntheticGroundTruth>(a.dir);
    } else if (seq.groundTruth().empty()) {
      throw core::ParameterError("--evaluate: " + a.dir +
                                 " has neither scene.json, surfaces/ and masks/ (a tessera synth "
                                 "sequence) nor groundtruth.txt");
    } else {
      std::printf(
          "no scene.json, surfaces/, masks/ in %s: evaluating as a static scene against "
          "groundtruth.txt\n",
          a.dir.c_str());
    }
    evaluator =
        std::make_shared<SegmentEvaluator>(gt, seq.intrinsics().K.width, seq.intrinsics().K.height);
  }
  const bool with_motion = !a.no_motion || a.evaluate;
  // Stage 3's dense evidence as in `tessera run` (system/dense_plane_terms.h): the frames'
  // pyramids, every plane's dense motion started at the previous frame's largest body's motion
  // (a constant-velocity guess; there is no odometry here).
  const motion::MultimotionOptions& mm_options = sys.multimotion;
  const track::TrackOptions& track_options = sys.track;
  std::unique_ptr<track::FramePyramid> pyramid_prev;
  core::SE3 velocity;
  std::vector<std::optional<core::SE3>> dense_prev;  // the previous pair's dense motions
  motion::RelativeMotionHistory history_prev;        // stage 4's pairwise history (history_decay)
  // Stage 4's long baseline (baseline_frames); no poses here, so its whitening rotation is the
  // identity (a few percent on the covariances over the ring's rotation).
  std::optional<motion::PlaneBaseline> baseline;
  if (mm_options.baseline_frames > 0) baseline.emplace(mm_options.baseline_frames);
  motion::StatisticCalibration calibration(mm_options);
  system::RepeatedFrameDetector repeats;
  int repeated_frames = 0;
  for (std::size_t i = first; i < last; ++i) {
    const datasets::TumFrame f = seq.loadFrame(i);
    // As in `tessera run` (SystemOptions::skip_repeated_frames): a frame repeating the previous
    // frame's colour or depth image is stale data; stages 2-4 and the evaluation skip it and the
    // next frame is compared with the last fresh one.
    const system::Repeat repeat = with_motion && sys.skip_repeated_frames
                                      ? repeats.next(f.rgb, f.depth)
                                      : system::Repeat::kNone;
    const bool measured = with_motion && repeat == system::Repeat::kNone;
    repeated_frames += repeat != system::Repeat::kNone;
    try {
      segmenter.segment(f.rgb, f.depth, seq.intrinsics().K, s);
    } catch (const core::ParameterError& e) {
      throw core::InputError(seq.frame(i).depth_path + ": frame " + std::to_string(i), e.what());
    }
    // Stages 2-4 against the previous frame (none for the first).
    std::optional<motion::PlaneAssociation> assoc;
    std::optional<motion::MultimotionResult> mm;
    motion::FrameFeatures f_cur;
    if (measured) {
      f_cur = features.extract(f.rgb, f.depth, seq.intrinsics().K, s);
      std::unique_ptr<track::FramePyramid> pyramid;
      if (mm_options.plane.dense_weight > 0.0) {
        pyramid = std::make_unique<track::FramePyramid>(
            track::FramePyramid::build(f.rgb, f.depth, seq.intrinsics().K, track_options));
      }
      if (i > first) {
        // The same exposure compensation as `tessera run` (slam/system), from the warm start.
        if (pyramid)
          track::compensateExposure(pyramid_prev.get(), *pyramid, velocity, track_options);
        const auto matches = motion::matchFeatures(f_prev, f_cur, sys.matching);
        assoc = motion::associatePlanes(s_prev, s, seq.intrinsics().K, sys.association);
        const system::DenseEvidence dense{pyramid_prev.get(), pyramid.get(), velocity,
                                          &track_options, &dense_prev};
        ids.update(&*assoc, s.planes.size());
        motion::RelativeMotionHistory baseline_pairs;
        if (baseline) {
          baseline_pairs = baseline
                               ->compare(s, f_cur, ids.ids(), std::nullopt, sys.matching,
                                         mm_options.plane, mm_options.parallel)
                               .pairs;
        }
        mm = system::segmentMultimotionWithDense(s_prev, s, f_prev, f_cur, matches, *assoc,
                                                 mm_options, std::nullopt, &dense, &history_prev,
                                                 &baseline_pairs, calibration.scales());
        calibration.push(mm->samples);
        history_prev = mm->history;
        velocity = mm->bodies.empty() ? core::SE3() : mm->bodies[0].prior.T;
        if (mm_options.plane.dense_previous_start) dense_prev = system::denseMotions(*mm);
      }
      pyramid_prev = std::move(pyramid);
      if (!assoc) {
        ids.update(nullptr, s.planes.size());
        if (baseline) baseline->clear();
      }
      if (baseline) baseline->push(s, f_cur, ids.ids(), core::SE3());
    }
    const std::string stem = fmt::format("{}/{:06d}", a.out, i);
    nlohmann::ordered_json fj = frameJson(i, seq.frame(i), s);
    if (measured) {
      fj["motion"] = motionJson(ids.ids(), assoc ? &*assoc : nullptr, mm ? &*mm : nullptr, f_cur);
    } else if (repeat != system::Repeat::kNone) {
      fj["repeated"] = system::repeatName(repeat);
    }
    if (evaluator && repeat == system::Repeat::kNone) {
      if (!f.groundtruth) {
        throw core::InputError(a.dir + "/groundtruth.txt",
                               "no ground-truth pose for frame " + std::to_string(i));
      }
      nlohmann::ordered_json ej =
          evaluator->addFrame(f.stamp, seq.frame(i).rgb_path, f.depth, *f.groundtruth, s,
                              assoc ? &*assoc : nullptr, mm ? &*mm : nullptr);
      ej["frame"] = i;
      fj["evaluation"] = ej;
      eval_frames.push_back(ej);
    }
    writeJson(stem + ".json", fj);
    if (a.segments) writePng(stem + "-segments.png", segmentIndexImage(s, stem + "-segments.png"));
    if (!a.no_overlay) {
      writePng(stem + ".png", measured
                                  ? segment::renderSegmentationOverlay(
                                        f.rgb, s, overlayOptions(ids.ids(), mm ? &*mm : nullptr))
                                  : segment::renderSegmentationOverlay(f.rgb, s));
    }
    std::printf(
        "frame %zu: %zu planes (%.1f %% of valid pixels), %zu super-pixels, %zu plane "
        "edges, %.2f ms",
        i, s.planes.size(), 100.0 * s.planarShare(), s.superpixels.size(),
        s.plane_graph.edges.size(), s.timings.total_ms);
    if (mm) std::printf(", %zu bodies, %.2f ms", mm->bodies.size(), mm->timings.total_ms);
    std::printf("\n");
    summary_frames.push_back({{"frame", i},
                              {"planes", s.planes.size()},
                              {"planar_share", s.planarShare()},
                              {"superpixels", s.superpixels.size()},
                              {"total_ms", s.timings.total_ms}});
    planes += s.planes.size();
    share += s.planarShare();
    sps += s.superpixels.size();
    ms += s.timings.total_ms;
    if (measured) {
      std::swap(s, s_prev);
      f_prev = std::move(f_cur);
    }
  }
  if (evaluator) {
    nlohmann::ordered_json m = evaluator->summary();
    m["sequence"] = a.dir;
    m["frames_range"] = {first, last};
    m["repeated_frames"] = repeated_frames;  // not evaluated (skip_repeated_frames)
    m["per_frame"] = eval_frames;
    writeJson(a.out + "/metrics.json", m);
    std::printf("%s", evaluator->report().c_str());
  }
  const double n = static_cast<double>(last - first);
  nlohmann::ordered_json summary;
  summary["sequence"] = a.dir;
  summary["frames"] = summary_frames;
  summary["repeated_frames"] = repeated_frames;
  summary["mean"] = {{"planes", planes / n},
                     {"planar_share", share / n},
                     {"superpixels", sps / n},
                     {"total_ms", ms / n}};
  writeJson(a.out + "/summary.json", summary);
  std::printf("%zu frames: mean %.1f planes, %.1f %% planar, %.0f super-pixels, %.2f ms -> %s\n",
              last - first, planes / n, 100.0 * share / n, sps / n, ms / n, a.out.c_str());
}

}  // namespace

void registerSegmentCommand(CLI::App& app) {
  auto args = std::make_shared<SegmentArgs>();
  CLI::App* c = app.add_subcommand(
      "segment", "Planes, super-pixels and region graphs of every frame (stage 1)");
  c->add_option("SEQ_DIR", args->dir, "folder with rgb.txt and depth.txt")->required();
  c->add_option("--out", args->out, "output folder (NNNNNN.png, NNNNNN.json, summary.json)")
      ->required();
  c->add_option("--frames", args->frames, "frames A:B (A inclusive, B exclusive; default all)");
  c->add_option("--options", args->options, "YAML file with SegmentOptions overrides");
  c->add_option("--config", args->config,
                "YAML file of SystemOptions as for tessera run (its segment, features, matching, "
                "association, multimotion and track settings)");
  addSequenceCliOptions(c, args->sequence);
  c->add_flag("--no-overlay", args->no_overlay, "write the JSON files only");
  c->add_flag("--segments", args->segments,
              "also write NNNNNN-segments.png: i(p) as 16-bit, 1..P planes (largest first, the "
              "JSON's order), P+1..P+S super-pixels, 0 no valid depth");
  c->add_flag("--no-motion", args->no_motion,
              "stage 1 only (no ORB, plane association, rigid bodies)");
  c->add_flag("--evaluate", args->evaluate,
              "score against the ground truth of a tessera synth sequence (surfaces/, masks/, "
              "scene.json) and write DIR/metrics.json");
  c->callback([args] { runSegment(*args); });
}

}  // namespace tessera::experiments
