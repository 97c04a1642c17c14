// `tessera eval seg PRED_DIR GT_DIR`: segmentation IoU of predicted label images against
// ground-truth masks (docs/labels.md), printed one metric per line like the TUM scripts'
// --verbose output and optionally saved as JSON (docs/json-schemas.md).
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "datasets/object_trajectories.h"
#include "eval/segmentation_folders.h"
#include "experiments/cli.h"
#include "experiments/json_output.h"

namespace tessera::experiments {

namespace {

struct SegArgs {
  std::string pred, gt, valid_depth, json;
  bool all_pixels = false;
  bool moving = false;
};

// Ids are >= 1; "no match" is JSON null rather than a sentinel a reader could mistake for an id.
nlohmann::ordered_json idOrNull(int id) {
  return id < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(id);
}

void printMatches(const char* rule, const std::vector<eval::ObjectMatch>& matches, double mean) {
  for (const eval::ObjectMatch& m : matches) {
    std::printf("object_iou.%s.gt_%d %f\n", rule, m.gt_id, m.iou);
    if (m.pred_id < 0) {
      std::printf("object_iou.%s.gt_%d.pred none\n", rule, m.gt_id);
    } else {
      std::printf("object_iou.%s.gt_%d.pred %d\n", rule, m.gt_id, m.pred_id);
    }
  }
  std::printf("object_iou.%s.mean %f\n", rule, mean);
}

nlohmann::ordered_json matchesToJson(const std::vector<eval::ObjectMatch>& matches) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const eval::ObjectMatch& m : matches) {
    a.push_back({{"gt", m.gt_id}, {"pred", idOrNull(m.pred_id)}, {"iou", m.iou}});
  }
  return a;
}

nlohmann::ordered_json segToJson(const eval::SegmentationFolderResult& f) {
  const eval::SegmentationResult& r = f.segmentation;
  nlohmann::ordered_json j;
  j["frames"] = r.frames;
  j["label_images"] = f.pred_files;
  j["masks"] = f.gt_files;
  j["pixel_rule"] = f.pixel_rule;
  j["gt_rule"] = f.gt_rule;
  j["counted_pixels"] = r.counted_pixels;
  j["static_dynamic_iou"] = {{"pooled", r.dynamic_iou_pooled},
                             {"mean", r.dynamic_iou_mean},
                             {"intersection", r.dynamic_intersection},
                             {"union", r.dynamic_union},
                             {"frames_with_union", r.frames_with_union}};
  nlohmann::ordered_json iou = nlohmann::ordered_json::array();
  for (int p = 0; p < r.iou.rows(); ++p) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (int g = 0; g < r.iou.cols(); ++g) row.push_back(r.iou(p, g));
    iou.push_back(row);
  }
  nlohmann::ordered_json per_estimate = nlohmann::ordered_json::array();
  for (const eval::EstimateChoice& c : r.greedy_per_estimate) {
    per_estimate.push_back({{"pred", c.pred_id}, {"gt", idOrNull(c.gt_id)}, {"iou", c.iou}});
  }
  j["objects"] = {
      {"pred_ids", r.pred_ids},
      {"gt_ids", r.gt_ids},
      {"iou", iou},
      {"hungarian", {{"matches", matchesToJson(r.hungarian)}, {"mean_iou", r.hungarian_mean_iou}}},
      {"greedy",
       {{"matches", matchesToJson(r.greedy)},
        {"mean_iou", r.greedy_mean_iou},
        {"per_estimate", per_estimate}}}};
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (const eval::FrameIou& fr : r.per_frame) {
    frames.push_back({{"name", fr.name},
                      {"pixels", fr.pixels},
                      {"intersection", fr.intersection},
                      {"union", fr.union_count},
                      {"iou", fr.iou()}});
  }
  j["per_frame"] = frames;
  return j;
}

void runSeg(const SegArgs& a) {
  eval::SegmentationFolderOptions opt;
  opt.segmentation.all_pixels = a.all_pixels;
  std::map<int, core::Trajectory> objects;
  if (a.moving) {
    // GT_DIR is the sequence (with masks/ and objects/) or its masks/ folder.
    namespace fs = std::filesystem;
    const fs::path seq =
        fs::is_directory(fs::path(a.gt) / "masks") ? fs::path(a.gt) : fs::path(a.gt).parent_path();
    objects = datasets::readObjectTrajectories((seq / "objects").string());
    opt.moving_objects = &objects;
  }
  const eval::SegmentationFolderResult f =
      eval::evaluateSegmentationFolders(a.pred, a.gt, a.valid_depth, opt);
  const eval::SegmentationResult& r = f.segmentation;
  std::printf("matched_frames %zu frames\n", r.frames);
  std::printf("label_images %zu files\n", f.pred_files);
  std::printf("masks %zu files\n", f.gt_files);
  std::printf("pixel_rule %s\n", f.pixel_rule.c_str());
  std::printf("gt_rule %s\n", f.gt_rule.c_str());
  std::printf("counted_pixels %llu px\n", static_cast<unsigned long long>(r.counted_pixels));
  std::printf("static_dynamic_iou.pooled %f\n", r.dynamic_iou_pooled);
  std::printf("static_dynamic_iou.mean %f\n", r.dynamic_iou_mean);
  std::printf("static_dynamic_iou.frames_with_union %zu frames\n", r.frames_with_union);
  printMatches("hungarian", r.hungarian, r.hungarian_mean_iou);
  printMatches("greedy", r.greedy, r.greedy_mean_iou);
  if (!a.json.empty()) writeJson(a.json, segToJson(f));
}

}  // namespace

void registerEvalSegCommand(CLI::App& eval) {
  auto args = std::make_shared<SegArgs>();
  CLI::App* c = eval.add_subcommand(
      "seg", "Segmentation IoU: static/dynamic and per object (Hungarian and greedy matching)");
  c->add_option("PRED_DIR", args->pred,
                "run folder with labels/, or the labels folder (16-bit PNG <stamp>.png)")
      ->required();
  c->add_option("GT_DIR", args->gt, "sequence folder with masks/, or the masks folder")->required();
  c->add_option("--valid-depth", args->valid_depth,
                "depth PNGs (folder or sequence with depth/): count only pixels with depth > 0");
  c->add_flag("--all-pixels", args->all_pixels,
              "count every pixel (default: valid depth if given, else prediction != 65535)");
  c->add_flag("--moving", args->moving,
              "binary IoU: an object is dynamic only in frames where it moves (its pose in "
              "objects/<id>.txt beside masks/ changed), people always (default: every instance)");
  c->add_option("--json", args->json, "write the metrics as JSON");
  c->callback([args] { runSeg(*args); });
}

}  // namespace tessera::experiments
