#pragma once
// An RGB-D sequence in the TUM layout: a folder with rgb.txt and depth.txt (`timestamp file`),
// optionally groundtruth.txt and an association file. Opening reads and checks the lists; images
// are decoded only by loadFrame(), so opening a 1000-frame sequence costs milliseconds.
//
//   datasets::TumSequence seq("/data/tum-fr1-desk-9");
//   for (std::size_t i = 0; i < seq.size(); ++i) {
//     const datasets::TumFrame f = seq.loadFrame(i);  // f.rgb (BGR), f.depth (metres)
//   }
#include <cstddef>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "datasets/sequence_intrinsics.h"
#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/core/trajectory.h"

namespace tessera::datasets {

/// How ground-truth poses are attached to frames.
enum class GroundTruthMode {
  /// groundtruth.txt by stamp if present; else truth_cam_poses.txt by order if present (the
  /// fr3/cabinet keyframes, whose rgb.txt "stamps" are indices 0..N-1); else none. With
  /// `groundtruth_file` set: that file, by stamp.
  kAuto,
  /// Nearest ground-truth stamp within groundtruth_max_difference (inclusive).
  kByStamp,
  /// The i-th pose line of the file belongs to the i-th line of rgb.txt; the file must have
  /// exactly as many poses as rgb.txt has lines.
  kByOrder,
  /// Do not read ground truth.
  kNone,
};

struct TumSequenceOptions {
  /// Raw depth units per metre. <= 0 (default) = automatic: 1000 when the folder looks like
  /// 7-Scenes (it has camera-intrinsics.txt; its PNGs are millimetres), else 5000, the TUM
  /// benchmark's factor. Override for other sensors.
  double depth_scale = 0.0;
  /// Maximum |t_rgb - t_depth| in seconds when rgb and depth are associated by the TUM rule
  /// (strict <, greedy one-to-one, as associate.py). 0.02 s is associate.py's default: below
  /// the 33 ms frame period, so a depth image never pairs with the neighbouring colour frame.
  double max_difference = 0.02;
  /// Maximum |t_frame - t_gt| in seconds (inclusive) for a frame to get a ground-truth pose from
  /// the nearest ground-truth stamp. 0.02 s matches the rgb-depth rule; TUM ground truth runs at
  /// 100 Hz, so a covered frame is always within 5 ms.
  double groundtruth_max_difference = 0.02;
  /// Intrinsics given as numbers; wins over everything else.
  std::optional<core::Intrinsics> intrinsics;
  /// Intrinsics file (relative to the folder or absolute): *.txt as a 3x3 matrix, else YAML.
  /// Empty (default) = search the folder (see findSequenceIntrinsics).
  std::string intrinsics_file;
  /// Intrinsics preset name (core::Intrinsics::preset). Empty (default) = search the folder.
  std::string intrinsics_preset;
  /// Ground-truth file (relative to the folder or absolute). Empty (default) = automatic.
  std::string groundtruth_file;
  /// See GroundTruthMode; kAuto by default.
  GroundTruthMode groundtruth_mode = GroundTruthMode::kAuto;
  /// Association file (relative to the folder or absolute), used as given. Empty (default) =
  /// the first of associations.txt, rgbd_assoc.txt, associate.txt that exists, used only when it
  /// pairs at least as many frames as the TUM rule does on rgb.txt and depth.txt: a shorter file
  /// is a stale or truncated copy (tum-fr1-desk-9 ships a 2-row associate.txt for 9 frames), and
  /// dropping frames silently would be worse than ignoring it (AssociationInfo reports it).
  std::string association_file;
  /// false: ignore association files and always associate by the TUM rule. Default true, since
  /// a shipped association file is what the dataset's authors evaluated with.
  bool use_association_file = true;
  /// Treat raw depth 65535 as invalid (7-Scenes' "no reading"); see DepthConversion.
  bool saturated_depth_is_invalid = true;

  /// Throws core::ParameterError for non-positive differences or more than one intrinsics
  /// override.
  void validate() const;
};

/// What is known about a frame without decoding its images.
struct TumFrameInfo {
  double stamp = 0.0;        ///< the rgb stamp (the frame's stamp everywhere in Tessera)
  double depth_stamp = 0.0;  ///< the associated depth stamp
  std::string rgb_path;      ///< folder joined with the listed file name
  std::string depth_path;
  std::size_t rgb_list_index = 0;  ///< position of the rgb image in rgb.txt (0-based)
  /// Camera-to-world ground truth; nullopt when no ground-truth stamp is close enough or the
  /// sequence has none.
  std::optional<core::SE3> groundtruth;
  /// Stamp of the ground-truth pose used: the nearest stamp for kByStamp, the file's real stamp
  /// for kByOrder (where `stamp` is an index).
  std::optional<double> groundtruth_stamp;
};

/// A decoded frame.
struct TumFrame {
  std::size_t index = 0;
  double stamp = 0.0;
  double depth_stamp = 0.0;
  /// Colour, CV_8UC3 in OpenCV's BGR channel order (as cv::imread returns it; convert with
  /// cv::cvtColor(..., cv::COLOR_BGR2RGB) if RGB order is needed).
  cv::Mat rgb;
  /// Depth in metres, CV_32FC1; 0 = invalid (raw 0, and raw 65535 unless disabled).
  cv::Mat depth;
  /// The depth file's raw values, CV_16UC1.
  cv::Mat depth_raw;
  std::optional<core::SE3> groundtruth;
};

/// How rgb and depth were paired.
struct AssociationInfo {
  bool from_file = false;       ///< true: an association file; false: the TUM rule
  std::string file;             ///< the association file when from_file
  double max_difference = 0;    ///< the TUM rule's threshold when !from_file, s
  std::size_t rgb_count = 0;    ///< lines in rgb.txt
  std::size_t depth_count = 0;  ///< lines in depth.txt
  std::size_t pairs = 0;        ///< frames of the sequence
  /// An automatically found association file that was not used, and its row count.
  std::string ignored_file;
  std::size_t ignored_rows = 0;
  /// "associations.txt (1000 rows)" or "TUM rule |dt| < 0.02 s: 9 pairs of 9 rgb / 9 depth",
  /// followed by "; ignored <file> (2 rows)" when a short file was ignored.
  std::string describe() const;
};

/// How ground truth was attached.
struct GroundTruthInfo {
  GroundTruthMode mode = GroundTruthMode::kNone;  ///< kByStamp, kByOrder or kNone after open
  std::string file;                               ///< empty when kNone
  std::size_t poses = 0;                          ///< poses in the file
  std::size_t covered = 0;                        ///< frames with a ground-truth pose
  std::string describe() const;
};

class TumSequence {
 public:
  /// Reads and checks the lists; throws core::InputError naming the file and line (missing
  /// rgb.txt or depth.txt, malformed or unsorted rows, a listed image file that does not exist,
  /// no frames) and core::ParameterError for invalid options.
  explicit TumSequence(const std::string& folder, const TumSequenceOptions& options = {});

  const std::string& folder() const { return folder_; }
  std::size_t size() const { return frames_.size(); }
  /// Throws core::ParameterError when i >= size().
  const TumFrameInfo& frame(std::size_t i) const;
  const std::vector<TumFrameInfo>& frames() const { return frames_; }

  /// Decodes frame i. Throws core::InputError "<image file>: frame i: what" for a missing or
  /// corrupt image, a depth image that is not 16-bit single-channel, or rgb, depth and
  /// intrinsics sizes that disagree.
  TumFrame loadFrame(std::size_t i) const;

  const SequenceIntrinsics& intrinsics() const { return intrinsics_; }
  double depthScale() const { return depth_scale_; }
  /// "option", "auto: 7-Scenes layout (camera-intrinsics.txt)" or "auto: TUM default".
  const std::string& depthScaleSource() const { return depth_scale_source_; }
  const AssociationInfo& association() const { return association_; }
  const GroundTruthInfo& groundTruthInfo() const { return groundtruth_info_; }
  /// The ground-truth file as read (its own stamps); empty when there is none.
  const core::Trajectory& groundTruth() const { return groundtruth_; }
  /// Ground truth at the frames that have one, stamped with the frame stamps: what an estimate
  /// written with frame stamps is evaluated against (needed for kByOrder).
  core::Trajectory groundTruthAtFrames() const;

  /// Last minus first frame stamp, s.
  double duration() const;
  /// (size - 1) / duration, frames per second; 0 for fewer than 2 frames.
  double frameRate() const;

 private:
  std::string folder_;
  TumSequenceOptions options_;
  std::vector<TumFrameInfo> frames_;
  SequenceIntrinsics intrinsics_;
  double depth_scale_ = 5000.0;
  std::string depth_scale_source_;
  AssociationInfo association_;
  GroundTruthInfo groundtruth_info_;
  core::Trajectory groundtruth_;
};

}  // namespace tessera::datasets
