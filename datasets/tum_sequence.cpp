#include "datasets/tum_sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "datasets/depth_image.h"
#include "datasets/image_list.h"
#include "datasets/text_table.h"
#include "datasets/tum_trajectory.h"
#include "slam/core/error.h"
#include "slam/core/stamp_association.h"

namespace tessera::datasets {

namespace fs = std::filesystem;

namespace {

std::string joined(const std::string& folder, const std::string& file) {
  return (fs::path(folder) / file).string();
}

std::string fmt2(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Index of the entry with exactly this stamp and file name in a sorted list, if any. Exact
// comparison is right: both come from parsing the same text written by the same tool.
std::optional<std::size_t> findEntry(const std::vector<ImageListEntry>& list, double stamp,
                                     const std::string& file) {
  auto it = std::lower_bound(list.begin(), list.end(), stamp,
                             [](const ImageListEntry& e, double t) { return e.stamp < t; });
  if (it == list.end() || it->stamp != stamp || it->file != file) return std::nullopt;
  return static_cast<std::size_t>(it - list.begin());
}

// A frame before its paths are checked: where its rgb and depth names were read.
struct PendingFrame {
  std::size_t rgb_index, depth_index;
  std::string rgb_where, depth_where;
};

std::string firstExisting(const std::string& folder, std::initializer_list<const char*> names) {
  std::error_code ec;
  for (const char* n : names) {
    if (fs::is_regular_file(fs::path(folder) / n, ec)) return joined(folder, n);
  }
  return "";
}

std::string resolve(const std::string& folder, const std::string& file) {
  return fs::path(file).is_absolute() ? file : joined(folder, file);
}

}  // namespace

void TumSequenceOptions::validate() const {
  if (!(max_difference > 0.0) || !std::isfinite(max_difference)) {
    throw core::ParameterError("max_difference must be a positive number of seconds, got " +
                               fmt2(max_difference));
  }
  if (!(groundtruth_max_difference >= 0.0) || !std::isfinite(groundtruth_max_difference)) {
    throw core::ParameterError("groundtruth_max_difference must be >= 0 s, got " +
                               fmt2(groundtruth_max_difference));
  }
  if (!std::isfinite(depth_scale)) throw core::ParameterError("depth_scale must be finite");
  const int overrides = (intrinsics ? 1 : 0) + (intrinsics_file.empty() ? 0 : 1) +
                        (intrinsics_preset.empty() ? 0 : 1);
  if (overrides > 1) {
    throw core::ParameterError(
        "give at most one of intrinsics, intrinsics_file and intrinsics_preset");
  }
  if (intrinsics && !intrinsics->isValid()) {
    throw core::ParameterError("intrinsics override is invalid (focal lengths and size > 0)");
  }
}

std::string AssociationInfo::describe() const {
  if (from_file) return file + " (" + std::to_string(pairs) + " rows)";
  std::string s = "TUM rule |dt| < " + fmt2(max_difference) + " s: " + std::to_string(pairs) +
                  " pairs of " + std::to_string(rgb_count) + " rgb / " +
                  std::to_string(depth_count) + " depth";
  if (!ignored_file.empty()) {
    s += "; ignored " + ignored_file + " (" + std::to_string(ignored_rows) +
         " rows, fewer than the rule's pairs)";
  }
  return s;
}

std::string GroundTruthInfo::describe() const {
  switch (mode) {
    case GroundTruthMode::kByStamp:
      return file + " by stamp (" + std::to_string(poses) + " poses)";
    case GroundTruthMode::kByOrder:
      return file + " by line order (" + std::to_string(poses) + " poses)";
    default:
      return "none";
  }
}

TumSequence::TumSequence(const std::string& folder, const TumSequenceOptions& options)
    : folder_(folder), options_(options) {
  options_.validate();
  std::error_code ec;
  if (!fs::is_directory(folder_, ec)) {
    throw core::InputError(folder_, "sequence folder does not exist");
  }
  const std::string rgb_txt = joined(folder_, "rgb.txt");
  const std::string depth_txt = joined(folder_, "depth.txt");
  const std::vector<ImageListEntry> rgb = readImageList(rgb_txt);
  const std::vector<ImageListEntry> depth = readImageList(depth_txt);

  // Pair rgb with depth: the shipped association file if any, else the TUM rule.
  std::vector<PendingFrame> by_rule;
  {
    std::vector<double> rs, ds;
    for (const auto& e : rgb) rs.push_back(e.stamp);
    for (const auto& e : depth) ds.push_back(e.stamp);
    for (const auto& [r, d] : core::associateTum(rs, ds, 0.0, options_.max_difference)) {
      by_rule.push_back({r, d, rgb_txt + ":" + std::to_string(rgb[r].line),
                         depth_txt + ":" + std::to_string(depth[d].line)});
    }
  }
  std::string assoc_file;
  const bool explicit_file = !options_.association_file.empty();
  if (options_.use_association_file) {
    assoc_file =
        explicit_file
            ? resolve(folder_, options_.association_file)
            : firstExisting(folder_, {"associations.txt", "rgbd_assoc.txt", "associate.txt"});
  }
  std::vector<PendingFrame> from_file;
  if (!assoc_file.empty()) {
    for (const AssociationEntry& row : readAssociationFile(assoc_file)) {
      const std::string where = assoc_file + ":" + std::to_string(row.rgb.line);
      // Rows must name images of the lists, or frame indices and ground truth by order would
      // silently refer to different images than rgb.txt.
      const auto ri = findEntry(rgb, row.rgb.stamp, row.rgb.file);
      if (!ri) {
        throw core::InputError(where, "rgb image " + formatStamp(row.rgb.stamp) + " " +
                                          row.rgb.file + " is not listed in " + rgb_txt);
      }
      const auto di = findEntry(depth, row.depth.stamp, row.depth.file);
      if (!di) {
        throw core::InputError(where, "depth image " + formatStamp(row.depth.stamp) + " " +
                                          row.depth.file + " is not listed in " + depth_txt);
      }
      from_file.push_back({*ri, *di, where, where});
    }
  }
  association_.rgb_count = rgb.size();
  association_.depth_count = depth.size();
  std::vector<PendingFrame> pending;
  if (!assoc_file.empty() && (explicit_file || from_file.size() >= by_rule.size())) {
    association_.from_file = true;
    association_.file = assoc_file;
    pending = std::move(from_file);
  } else {
    if (!assoc_file.empty()) {
      association_.ignored_file = assoc_file;
      association_.ignored_rows = from_file.size();
    }
    association_.max_difference = options_.max_difference;
    pending = std::move(by_rule);
    if (pending.empty()) {
      throw core::InputError(folder_, "no rgb/depth pair has |dt| < " +
                                          fmt2(options_.max_difference) + " s (" + rgb_txt +
                                          " vs " + depth_txt + ")");
    }
  }
  association_.pairs = pending.size();

  // Checking existence now (two stats per frame) makes a broken folder fail at open, naming
  // the list line, instead of in the middle of a long run.
  frames_.reserve(pending.size());
  for (const PendingFrame& p : pending) {
    TumFrameInfo f;
    f.stamp = rgb[p.rgb_index].stamp;
    f.depth_stamp = depth[p.depth_index].stamp;
    f.rgb_path = resolve(folder_, rgb[p.rgb_index].file);
    f.depth_path = resolve(folder_, depth[p.depth_index].file);
    f.rgb_list_index = p.rgb_index;
    if (!fs::is_regular_file(f.rgb_path, ec)) {
      throw core::InputError(p.rgb_where, "listed image file does not exist: " + f.rgb_path);
    }
    if (!fs::is_regular_file(f.depth_path, ec)) {
      throw core::InputError(p.depth_where, "listed image file does not exist: " + f.depth_path);
    }
    frames_.push_back(std::move(f));
  }

  // Intrinsics: an override, else the folder's own file, else the ROS default preset.
  if (options_.intrinsics) {
    intrinsics_ = {*options_.intrinsics, IntrinsicsSource::kOverride, "given numbers"};
  } else if (!options_.intrinsics_file.empty()) {
    const std::string path = resolve(folder_, options_.intrinsics_file);
    intrinsics_ = {readIntrinsicsFile(path), IntrinsicsSource::kOverride, path};
  } else if (!options_.intrinsics_preset.empty()) {
    intrinsics_ = {core::Intrinsics::preset(options_.intrinsics_preset),
                   IntrinsicsSource::kOverride, "preset " + options_.intrinsics_preset};
  } else {
    intrinsics_ = findSequenceIntrinsics(folder_);
  }

  if (options_.depth_scale > 0.0) {
    depth_scale_ = options_.depth_scale;
    depth_scale_source_ = "option";
  } else if (fs::is_regular_file(fs::path(folder_) / "camera-intrinsics.txt", ec)) {
    depth_scale_ = 1000.0;
    depth_scale_source_ = "auto: 7-Scenes layout (camera-intrinsics.txt), millimetres";
  } else {
    depth_scale_ = 5000.0;
    depth_scale_source_ = "auto: TUM default";
  }

  // Ground truth.
  GroundTruthMode mode = options_.groundtruth_mode;
  std::string gt_file;
  if (mode != GroundTruthMode::kNone) {
    if (!options_.groundtruth_file.empty()) {
      gt_file = resolve(folder_, options_.groundtruth_file);
      if (mode == GroundTruthMode::kAuto) mode = GroundTruthMode::kByStamp;
    } else if (const std::string g = firstExisting(folder_, {"groundtruth.txt"}); !g.empty()) {
      gt_file = g;
      if (mode == GroundTruthMode::kAuto) mode = GroundTruthMode::kByStamp;
    } else if (const std::string t = firstExisting(folder_, {"truth_cam_poses.txt"}); !t.empty()) {
      gt_file = t;
      if (mode == GroundTruthMode::kAuto) mode = GroundTruthMode::kByOrder;
    } else if (mode == GroundTruthMode::kAuto) {
      mode = GroundTruthMode::kNone;
    } else {
      throw core::InputError(folder_,
                             "ground truth requested but neither groundtruth.txt nor "
                             "truth_cam_poses.txt exists");
    }
  }
  groundtruth_info_.mode = mode;
  if (mode == GroundTruthMode::kNone) return;
  groundtruth_info_.file = gt_file;
  groundtruth_ = readTumTrajectory(gt_file);
  groundtruth_info_.poses = groundtruth_.size();
  if (mode == GroundTruthMode::kByStamp) {
    for (TumFrameInfo& f : frames_) {
      if (const auto j =
              groundtruth_.closestIndexWithin(f.stamp, options_.groundtruth_max_difference)) {
        f.groundtruth = groundtruth_[*j].pose;
        f.groundtruth_stamp = groundtruth_[*j].stamp;
      }
    }
  } else {
    // readTumTrajectory validated every row but sorted them; the file order, which is what
    // ties a pose to an rgb.txt line, comes from the stamps in the order they were written.
    const std::vector<TextRow> rows = readTextTable(gt_file);
    if (rows.size() != groundtruth_.size()) {
      throw core::InputError(gt_file, "ground truth by line order needs unique stamps, but " +
                                          std::to_string(rows.size() - groundtruth_.size()) +
                                          " stamp(s) repeat");
    }
    if (rows.size() != rgb.size()) {
      throw core::InputError(gt_file, "ground truth by line order needs one pose per line of " +
                                          rgb_txt + ": " + std::to_string(rows.size()) +
                                          " poses for " + std::to_string(rgb.size()) + " images");
    }
    for (TumFrameInfo& f : frames_) {
      const TextRow& row = rows[f.rgb_list_index];
      const double t = parseDouble(row.fields[0], gt_file + ":" + std::to_string(row.line), 1);
      const std::size_t j = groundtruth_.closestIndex(t);
      f.groundtruth = groundtruth_[j].pose;
      f.groundtruth_stamp = groundtruth_[j].stamp;
    }
  }
  for (const TumFrameInfo& f : frames_) groundtruth_info_.covered += f.groundtruth ? 1 : 0;
}

const TumFrameInfo& TumSequence::frame(std::size_t i) const {
  if (i >= frames_.size()) {
    throw core::ParameterError("frame index " + std::to_string(i) + " out of range (sequence " +
                               folder_ + " has " + std::to_string(frames_.size()) + " frames)");
  }
  return frames_[i];
}

TumFrame TumSequence::loadFrame(std::size_t i) const {
  const TumFrameInfo& info = frame(i);
  const std::string tag = ": frame " + std::to_string(i);
  TumFrame f;
  f.index = i;
  f.stamp = info.stamp;
  f.depth_stamp = info.depth_stamp;
  f.groundtruth = info.groundtruth;
  f.rgb = readColourImage(info.rgb_path, info.rgb_path + tag);
  f.depth_raw = readRawDepth(info.depth_path, info.depth_path + tag);
  if (f.rgb.size() != f.depth_raw.size()) {
    throw core::InputError(info.depth_path + tag,
                           "depth image is " + std::to_string(f.depth_raw.cols) + "x" +
                               std::to_string(f.depth_raw.rows) + " but the colour image is " +
                               std::to_string(f.rgb.cols) + "x" + std::to_string(f.rgb.rows));
  }
  const core::Intrinsics& K = intrinsics_.K;
  if (f.rgb.cols != K.width || f.rgb.rows != K.height) {
    throw core::InputError(info.rgb_path + tag,
                           "image is " + std::to_string(f.rgb.cols) + "x" +
                               std::to_string(f.rgb.rows) + " but the intrinsics (" +
                               intrinsics_.describe() + ") are for " + std::to_string(K.width) +
                               "x" + std::to_string(K.height));
  }
  f.depth = rawDepthToMetres(f.depth_raw, {depth_scale_, options_.saturated_depth_is_invalid});
  return f;
}

core::Trajectory TumSequence::groundTruthAtFrames() const {
  core::Trajectory t;
  for (const TumFrameInfo& f : frames_) {
    if (f.groundtruth) t.push_back(f.stamp, *f.groundtruth);
  }
  return t;
}

double TumSequence::duration() const {
  return frames_.empty() ? 0.0 : frames_.back().stamp - frames_.front().stamp;
}

double TumSequence::frameRate() const {
  const double d = duration();
  return frames_.size() < 2 || !(d > 0.0) ? 0.0 : static_cast<double>(frames_.size() - 1) / d;
}

}  // namespace tessera::datasets
