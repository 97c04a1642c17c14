// `tessera eval objects GT_SEQ_DIR RUN_DIR`: object ATE (Co-Fusion anchoring, per tracked part)
// of a run's object trajectories, matched to the ground-truth objects by pooled mask IoU
// (Hungarian; the greedy rule is printed too) or by --match. Rules in docs/labels.md.
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "datasets/object_trajectories.h"
#include "datasets/tum_trajectory.h"
#include "eval/image_folder.h"
#include "eval/label_image.h"
#include "eval/object_ate.h"
#include "eval/segmentation_folders.h"
#include "experiments/cli.h"
#include "experiments/json_output.h"
#include "slam/core/error.h"

namespace tessera::experiments {

namespace {

namespace fs = std::filesystem;

struct ObjectsArgs {
  std::string gt, run, json, align = "se3";
  std::vector<std::string> match;
};

std::optional<int> parseId(const std::string& s) {
  int v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

std::map<int, int> parseMatches(const std::vector<std::string>& specs) {
  std::map<int, int> m;
  std::set<int> gts;
  for (const std::string& s : specs) {
    const std::size_t eq = s.find('=');
    const std::optional<int> est =
        eq == std::string::npos ? std::nullopt : parseId(s.substr(0, eq));
    const std::optional<int> gt =
        eq == std::string::npos ? std::nullopt : parseId(s.substr(eq + 1));
    if (!est || !gt) {
      throw core::ParameterError("--match '" + s + "': expected EST=GT with positive integer ids");
    }
    if (m.count(*est) || !gts.insert(*gt).second) {
      throw core::ParameterError("--match '" + s +
                                 "': each estimate and each ground-truth "
                                 "object may appear once");
    }
    m[*est] = *gt;
  }
  return m;
}

// Visible ids per mask frame, for the tracked fraction (no masks: visibility unknown).
std::vector<eval::FrameVisibility> readVisibility(const std::string& gt_seq) {
  const fs::path masks = fs::path(gt_seq) / "masks";
  std::vector<eval::FrameVisibility> v;
  if (!fs::is_directory(masks)) return v;
  for (const eval::ImageFile& f : eval::listPngFiles(masks.string())) {
    if (!f.stamp) throw core::InputError(f.path, "mask names must be stamps for object ATE");
    v.push_back({*f.stamp, eval::nonzeroLabels(eval::readLabelImage(f.path, "ground-truth mask"))});
  }
  return v;
}

void printMatching(const char* rule, int est, int gt, double iou) {
  std::printf("matching.%s.est_%d.gt %d\n", rule, est, gt);
  std::printf("matching.%s.est_%d.iou %f\n", rule, est, iou);
}

nlohmann::ordered_json entryToJson(const eval::ObjectAteEntry& e) {
  nlohmann::ordered_json parts = nlohmann::ordered_json::array();
  for (const eval::ObjectAtePart& p : e.parts) {
    nlohmann::ordered_json j;
    j["first_stamp"] = p.first_stamp;
    j["last_stamp"] = p.last_stamp;
    j["poses"] = p.poses;
    j["evaluated"] = p.evaluated;
    if (p.evaluated) {
      j["reference_stamp"] = p.reference_stamp;
      j["alignment"] = p.alignment;
      j["ate"] = statsToJson(p.ate.stats);
    } else {
      j["note"] = p.note;
    }
    parts.push_back(j);
  }
  nlohmann::ordered_json j;
  j["gt"] = e.gt_id;
  j["est"] = e.est_id;
  j["max_rmse"] = e.max_rmse;
  j["parts"] = e.parts.size();
  j["evaluated_parts"] = e.evaluated_parts;
  j["tracked_frames"] = e.tracked_frames;
  j["visible_moving_frames"] = e.visible_moving_frames;
  j["tracked_fraction"] = e.tracked_fraction;
  j["per_part"] = parts;
  return j;
}

void runObjects(const ObjectsArgs& a) {
  eval::ObjectAteInput in;
  in.gt_camera = datasets::readTumTrajectory((fs::path(a.gt) / "groundtruth.txt").string());
  in.est_camera = datasets::readTumTrajectory((fs::path(a.run) / "trajectory.txt").string());
  in.gt_objects = datasets::readObjectTrajectories((fs::path(a.gt) / "objects").string());
  in.est_objects = datasets::readObjectTrajectories((fs::path(a.run) / "objects").string());
  if (in.gt_objects.empty()) {
    throw core::InputError((fs::path(a.gt) / "objects").string(),
                           "no <id>.txt object trajectories");
  }

  nlohmann::ordered_json matching;
  nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
  if (!a.match.empty()) {
    in.est_to_gt = parseMatches(a.match);
    in.visibility = readVisibility(a.gt);
    matching["source"] = "given";
  } else {
    eval::SegmentationFolderOptions so;
    so.collect_visibility = true;
    const eval::SegmentationFolderResult seg = eval::evaluateSegmentationFolders(
        (fs::path(a.run) / "labels").string(), (fs::path(a.gt) / "masks").string(), "", so);
    const eval::SegmentationResult& r = seg.segmentation;
    in.visibility = seg.gt_visibility;
    matching["source"] = "hungarian";
    matching["hungarian"] = nlohmann::ordered_json::array();
    matching["greedy"] = nlohmann::ordered_json::array();
    for (const eval::ObjectMatch& m : r.hungarian) {
      if (m.pred_id < 0) continue;
      printMatching("hungarian", m.pred_id, m.gt_id, m.iou);
      matching["hungarian"].push_back({{"est", m.pred_id}, {"gt", m.gt_id}, {"iou", m.iou}});
      // Labels without a trajectory (the non-planar label 65534, persons in the GT) are
      // segmentation matches only.
      const bool has_est = in.est_objects.count(m.pred_id) > 0;
      const bool has_gt = in.gt_objects.count(m.gt_id) > 0;
      if (has_est && has_gt) {
        in.est_to_gt[m.pred_id] = m.gt_id;
      } else {
        skipped.push_back(
            {{"est", m.pred_id},
             {"gt", m.gt_id},
             {"reason", has_est ? "no ground-truth trajectory" : "no estimated trajectory"}});
      }
    }
    for (const eval::EstimateChoice& c : r.greedy_per_estimate) {
      if (c.gt_id < 0) continue;
      printMatching("greedy", c.pred_id, c.gt_id, c.iou);
      matching["greedy"].push_back({{"est", c.pred_id}, {"gt", c.gt_id}, {"iou", c.iou}});
    }
  }

  eval::ObjectAteOptions opt;
  opt.align = eval::parseAlignMode(a.align);
  const eval::ObjectAteResult res = eval::computeObjectAte(in, opt);
  std::printf("visibility %s\n", in.visibility.empty() ? "unknown" : "masks");
  for (const eval::ObjectAteEntry& e : res.objects) {
    const std::string p = "object_ate.gt_" + std::to_string(e.gt_id);
    std::printf("%s.est %d\n", p.c_str(), e.est_id);
    std::printf("%s.max_rmse %f m\n", p.c_str(), e.max_rmse);
    std::printf("%s.parts %zu\n", p.c_str(), e.parts.size());
    std::printf("%s.evaluated_parts %zu\n", p.c_str(), e.evaluated_parts);
    std::printf("%s.tracked_fraction %f\n", p.c_str(), e.tracked_fraction);
    std::printf("%s.tracked_frames %zu frames\n", p.c_str(), e.tracked_frames);
    std::printf("%s.visible_moving_frames %zu frames\n", p.c_str(), e.visible_moving_frames);
    for (std::size_t k = 0; k < e.parts.size(); ++k) {
      const eval::ObjectAtePart& part = e.parts[k];
      const std::string q = p + ".part_" + std::to_string(k);
      std::printf("%s.poses %zu poses\n", q.c_str(), part.poses);
      if (!part.evaluated) {
        std::printf("%s.evaluated 0\n", q.c_str());
        continue;
      }
      std::printf("%s.pairs %zu pairs\n", q.c_str(), part.ate.stats.count);
      std::printf("%s.rmse %f m\n", q.c_str(), part.ate.stats.rmse);
      std::printf("%s.mean %f m\n", q.c_str(), part.ate.stats.mean);
      std::printf("%s.max %f m\n", q.c_str(), part.ate.stats.max);
      std::printf("%s.alignment %s\n", q.c_str(), part.alignment.c_str());
    }
  }
  for (int g : res.unmatched_gt) std::printf("object_ate.gt_%d.est none\n", g);
  for (const auto& s : skipped) {
    std::cerr << "tessera: note: match est " << s["est"] << " -> gt " << s["gt"]
              << " has no object ATE (" << s["reason"].get<std::string>() << ")\n";
  }

  if (!a.json.empty()) {
    nlohmann::ordered_json j;
    j["align"] = a.align;
    j["reference_frame"] = "first";
    j["visibility"] = in.visibility.empty() ? "unknown" : "masks";
    j["matching"] = matching;
    j["skipped_matches"] = skipped;
    nlohmann::ordered_json objects = nlohmann::ordered_json::array();
    for (const eval::ObjectAteEntry& e : res.objects) objects.push_back(entryToJson(e));
    j["objects"] = objects;
    j["unmatched_gt"] = res.unmatched_gt;
    writeJson(a.json, j);
  }
}

}  // namespace

void registerEvalObjectsCommand(CLI::App& eval) {
  auto args = std::make_shared<ObjectsArgs>();
  CLI::App* c = eval.add_subcommand(
      "objects", "Object ATE per tracked part (Co-Fusion anchoring), objects matched by mask IoU");
  c->add_option("GT_SEQ_DIR", args->gt, "sequence with groundtruth.txt, objects/<id>.txt, masks/")
      ->required();
  c->add_option("RUN_DIR", args->run, "run with trajectory.txt, objects/<id>.txt, labels/")
      ->required();
  c->add_option("--align", args->align,
                "per-part alignment: se3 (fit the estimate's world) or none (same world)")
      ->check(CLI::IsMember({"se3", "none"}))
      ->capture_default_str();
  c->add_option("--match", args->match,
                "EST=GT pairs instead of the mask-IoU matching (repeatable; labels/ not needed)");
  c->add_option("--json", args->json, "write the metrics as JSON");
  c->callback([args] { runObjects(*args); });
}

}  // namespace tessera::experiments
