// `tessera segment SEQ_DIR --out DIR [--frames A:B]`: stage 1 (planes, super-pixels, region
// graphs) on every frame of a TUM-layout sequence. Per frame DIR/NNNNNN.png, an overlay (planes
// in colour with their ids, super-pixel borders, no-depth darkened), and DIR/NNNNNN.json with the
// planes, super-pixels and graphs (schema in docs/segment.md); DIR/summary.json at the end.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "datasets/tum_sequence.h"
#include "experiments/cli.h"
#include "experiments/json_output.h"
#include "slam/core/atomic_file.h"
#include "slam/core/error.h"
#include "slam/segment/frame_segmenter.h"
#include "slam/segment/segmentation_overlay.h"

namespace tessera::experiments {

namespace {

struct SegmentArgs {
  std::string dir, out, frames, options, intrinsics;
  double depth_scale = 0.0;
  bool no_overlay = false;
};

// "A:B" (A inclusive, B exclusive, either may be empty) clamped to [0, n).
std::pair<std::size_t, std::size_t> parseFrames(const std::string& spec, std::size_t n) {
  if (spec.empty()) return {0, n};
  const auto colon = spec.find(':');
  auto number = [&](const std::string& s, std::size_t fallback) -> std::size_t {
    if (s.empty()) return fallback;
    std::size_t used = 0;
    long long v = -1;
    try {
      v = std::stoll(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || v < 0) {
      throw core::ParameterError("--frames '" + spec + "': expected A:B with frame indices >= 0");
    }
    return static_cast<std::size_t>(v);
  };
  if (colon == std::string::npos) {
    const std::size_t a = number(spec, 0);
    return {std::min(a, n), std::min(a + 1, n)};
  }
  const std::size_t a = number(spec.substr(0, colon), 0);
  const std::size_t b = number(spec.substr(colon + 1), n);
  if (b < a) throw core::ParameterError("--frames '" + spec + "': B must not be below A");
  return {std::min(a, n), std::min(b, n)};
}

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

void writePng(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> buf;
  if (!cv::imencode(".png", image, buf)) throw core::InputError(path, "PNG encoding failed");
  // Atomic: the bytes go to core::temporaryPathFor(path) and are renamed over it when complete.
  core::writeFileAtomically(path, std::string(buf.begin(), buf.end()));
}

void runSegment(const SegmentArgs& a) {
  datasets::TumSequenceOptions so;
  so.depth_scale = a.depth_scale;
  if (!a.intrinsics.empty()) {
    const bool is_file = a.intrinsics.find_first_of("/.") != std::string::npos;
    (is_file ? so.intrinsics_file : so.intrinsics_preset) = a.intrinsics;
  }
  const datasets::TumSequence seq(a.dir, so);
  const segment::SegmentOptions opt =
      a.options.empty() ? segment::SegmentOptions{} : segment::SegmentOptions::fromYaml(a.options);
  const auto [first, last] = parseFrames(a.frames, seq.size());
  if (first >= last) {
    throw core::ParameterError("--frames '" + a.frames + "' selects no frame of " + a.dir + " (" +
                               std::to_string(seq.size()) + " frames)");
  }
  core::ensureDirectory(a.out);
  nlohmann::ordered_json summary_frames = nlohmann::ordered_json::array();
  double planes = 0, share = 0, sps = 0, ms = 0;
  segment::FrameSegmenter segmenter(opt);  // buffers reused from frame to frame
  segment::FrameSegmentation s;
  for (std::size_t i = first; i < last; ++i) {
    const datasets::TumFrame f = seq.loadFrame(i);
    try {
      segmenter.segment(f.rgb, f.depth, seq.intrinsics().K, s);
    } catch (const core::ParameterError& e) {
      throw core::InputError(seq.frame(i).depth_path + ": frame " + std::to_string(i), e.what());
    }
    const std::string stem = fmt::format("{}/{:06d}", a.out, i);
    writeJson(stem + ".json", frameJson(i, seq.frame(i), s));
    if (!a.no_overlay) writePng(stem + ".png", segment::renderSegmentationOverlay(f.rgb, s));
    std::printf(
        "frame %zu: %zu planes (%.1f %% of valid pixels), %zu super-pixels, %zu plane "
        "edges, %.2f ms\n",
        i, s.planes.size(), 100.0 * s.planarShare(), s.superpixels.size(),
        s.plane_graph.edges.size(), s.timings.total_ms);
    summary_frames.push_back({{"frame", i},
                              {"planes", s.planes.size()},
                              {"planar_share", s.planarShare()},
                              {"superpixels", s.superpixels.size()},
                              {"total_ms", s.timings.total_ms}});
    planes += s.planes.size();
    share += s.planarShare();
    sps += s.superpixels.size();
    ms += s.timings.total_ms;
  }
  const double n = static_cast<double>(last - first);
  nlohmann::ordered_json summary;
  summary["sequence"] = a.dir;
  summary["frames"] = summary_frames;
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
  c->add_option("--intrinsics", args->intrinsics, "intrinsics file or preset name");
  c->add_option("--depth-scale", args->depth_scale,
                "raw depth units per metre (default: 1000 if camera-intrinsics.txt, else 5000)");
  c->add_flag("--no-overlay", args->no_overlay, "write the JSON files only");
  c->callback([args] { runSegment(*args); });
}

}  // namespace tessera::experiments
