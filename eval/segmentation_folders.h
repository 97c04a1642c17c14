#pragma once
// Segmentation IoU of a folder of predicted label images against a folder of ground-truth masks,
// frames matched by the stamps in the file names (what `tessera eval seg` runs).
#include <map>
#include <string>
#include <vector>

#include "eval/frame_visibility.h"
#include "eval/object_motion.h"
#include "eval/segmentation.h"

namespace tessera::eval {

struct SegmentationFolderOptions {
  SegmentationOptions segmentation;
  /// Max |dt| (s) when matching predictions, masks and depth images by stamp: 0.02, the TUM
  /// associate.py default (rgb and depth stamps of a TUM sequence differ by a few ms).
  double max_difference = 0.02;
  /// Also read the masks that no prediction matched, to list the visible ids of every mask
  /// frame (object ATE's tracked fraction). false by default: the IoU does not need them.
  bool collect_visibility = false;
  /// Ground-truth object trajectories (id -> object-to-world): when set, the binary IoU counts
  /// an object as dynamic only in the frames where it moves (eval/object_motion.h; the rule
  /// "moving"); null: every instance id is dynamic (the rule "instances", the default).
  const std::map<int, core::Trajectory>* moving_objects = nullptr;
  ObjectMotionOptions object_motion;
};

struct SegmentationFolderResult {
  SegmentationResult segmentation;
  std::string pred_folder;  ///< the folders actually read (after resolving subfolders)
  std::string gt_folder;
  std::string depth_folder;  ///< empty without a valid-depth source
  /// Which pixels were counted: "all", "valid-depth" or "labelled" (prediction != 65535).
  std::string pixel_rule;
  /// Which GT pixels are dynamic: "instances" (every id != 0) or "moving" (moving_objects set).
  std::string gt_rule;
  std::size_t pred_files = 0;  ///< PNGs in the folders (matched or not)
  std::size_t gt_files = 0;
  /// Nonzero ids of every GT mask with a numeric stamp (only with collect_visibility).
  std::vector<FrameVisibility> gt_visibility;
};

/// Reads PRED_DIR (or its labels/ subfolder) and GT_DIR (or its masks/ subfolder) and, when
/// `valid_depth_dir` is not empty, the depth images of that folder (or of its depth/ subfolder)
/// matched to the masks by stamp. Throws core::InputError for a missing folder, an image that
/// is not 16-bit single-channel, sizes that differ (naming both files), a mask without a depth
/// image, and when no prediction matches a mask.
SegmentationFolderResult evaluateSegmentationFolders(const std::string& pred_dir,
                                                     const std::string& gt_dir,
                                                     const std::string& valid_depth_dir,
                                                     const SegmentationFolderOptions& opt = {});

}  // namespace tessera::eval
