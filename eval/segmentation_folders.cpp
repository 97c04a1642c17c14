#include "eval/segmentation_folders.h"

#include <sstream>

#include "eval/image_folder.h"
#include "eval/label_image.h"
#include "slam/core/error.h"

namespace tessera::eval {

namespace {

// "0.02", not std::to_string's "0.020000".
std::string seconds(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

SegmentationFolderResult evaluateSegmentationFolders(const std::string& pred_dir,
                                                     const std::string& gt_dir,
                                                     const std::string& valid_depth_dir,
                                                     const SegmentationFolderOptions& opt) {
  SegmentationFolderResult out;
  out.pred_folder = resolveImageFolder(pred_dir, "labels");
  out.gt_folder = resolveImageFolder(gt_dir, "masks");
  const std::vector<ImageFile> preds = listPngFiles(out.pred_folder);
  const std::vector<ImageFile> masks = listPngFiles(out.gt_folder);
  out.pred_files = preds.size();
  out.gt_files = masks.size();

  std::vector<ImageFile> depths;
  std::vector<int> depth_of_mask(masks.size(), -1);
  if (!valid_depth_dir.empty()) {
    out.depth_folder = resolveImageFolder(valid_depth_dir, "depth");
    depths = listPngFiles(out.depth_folder);
    for (const auto& [m, d] : matchImageFiles(masks, depths, opt.max_difference)) {
      depth_of_mask[m] = static_cast<int>(d);
    }
  }
  out.pixel_rule = opt.segmentation.all_pixels ? "all"
                   : depths.empty()            ? "labelled"
                                               : "valid-depth";

  out.gt_rule = opt.moving_objects ? "moving" : "instances";

  std::vector<int> pred_of_mask(masks.size(), -1);
  for (const auto& [m, p] : matchImageFiles(masks, preds, opt.max_difference)) {
    pred_of_mask[m] = static_cast<int>(p);
  }
  SegmentationAccumulator acc(opt.segmentation);
  for (std::size_t m = 0; m < masks.size(); ++m) {
    const bool matched = pred_of_mask[m] >= 0;
    if (!matched && !opt.collect_visibility) continue;
    SegmentationFrame f;
    f.name = masks[m].name;
    f.gt_source = masks[m].path;
    f.gt = readLabelImage(masks[m].path, "ground-truth mask");
    if (opt.collect_visibility && masks[m].stamp) {
      out.gt_visibility.push_back({*masks[m].stamp, nonzeroLabels(f.gt)});
    }
    if (!matched) continue;
    if (opt.moving_objects) {
      if (!masks[m].stamp) {
        throw core::InputError(masks[m].path,
                               "the rule \"moving\" needs numeric mask names (stamps)");
      }
      f.resting_ids = restingObjects(*opt.moving_objects, *masks[m].stamp, opt.object_motion);
    }
    const ImageFile& pred = preds[pred_of_mask[m]];
    f.pred_source = pred.path;
    f.pred = readLabelImage(pred.path, "predicted label image");
    if (!depths.empty() && !opt.segmentation.all_pixels) {
      if (depth_of_mask[m] < 0) {
        throw core::InputError(masks[m].path, "no depth image in " + out.depth_folder +
                                                  " matches this mask (stamps within " +
                                                  seconds(opt.max_difference) + " s)");
      }
      f.valid_source = depths[depth_of_mask[m]].path;
      f.valid = readLabelImage(f.valid_source, "depth image");
    }
    acc.add(f);
  }
  if (acc.frames() == 0) {
    throw core::InputError(out.pred_folder, "no label image matches a mask of " + out.gt_folder +
                                                " (numeric names within " +
                                                seconds(opt.max_difference) +
                                                " s, other names equal)");
  }
  out.segmentation = acc.result();
  return out;
}

}  // namespace tessera::eval
