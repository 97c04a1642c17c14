#pragma once
// The image files and lists shared by `tessera synth` (generator.h) and `tessera augment`
// (augment.h), so both write byte-compatible sequences the same way: PNGs encoded in memory and
// written atomically (a crash never leaves a truncated PNG), TUM image lists, and the 16-bit
// depth conversion with the dynamic share of valid pixels.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "datasets/synth/scene_model.h"
#include "slam/core/trajectory.h"

namespace tessera::synth {

/// PNG compression "fast": libpng's SUB filter, zlib level 1 and the Z_RLE strategy (OpenCV's
/// speed-tuned path). On the generator's VGA frames it encodes the four images ~2.3x faster
/// than level 1 with libpng's adaptive filters (which tries every filter on every row), and the
/// files are ~5 % smaller (bench_synth: 662 vs 696 kB per frame). Levels 0-9 select zlib's level
/// with libpng's default (adaptive) filtering.
constexpr int kPngFast = -1;

/// Encodes `image` (8-bit 1/3-channel or 16-bit 1-channel) as PNG at `level` (kPngFast or
/// 0-9) into `buffer` (reused across calls) and writes it atomically to `path`. Throws
/// core::ParameterError for a bad level, core::InputError naming the path on failure.
void writePng(const std::string& path, const cv::Mat& image, int level,
              std::vector<unsigned char>& buffer);

/// A TUM image list (rgb.txt / depth.txt): a header naming `what` and `tool`, then "stamp
/// folder/name" per image, the stamp being the name without ".png".
std::string formatImageList(const std::vector<std::string>& names, const std::string& folder,
                            const std::string& what, const std::string& tool);

/// Converts metric depth (CV_32F, 0 = invalid) to 16-bit PNG units (`scale` per metre, 0 also
/// for depth beyond 65535 units) into `depth16`, and returns the share of valid pixels whose
/// `instance` id (CV_16U) is not 0 (0 when no pixel is valid).
double toDepth16(const cv::Mat& depth, const cv::Mat& instance, double scale, cv::Mat& depth16);

/// "drift-0.07.txt": the prior's file name under prior/ (shortest exact form of the value).
std::string priorFileName(double drift);

/// Creates `dir` and its image/trajectory sub-folders (rgb, depth, masks, surfaces, objects,
/// prior). When `dir` already holds a generated sequence (it has scene.json), the PNG and TXT
/// files of those sub-folders are removed first, so that no stale frame of a longer earlier
/// run survives next to the new lists.
void prepareSequenceFolder(const std::string& dir);

/// The trajectories of a generated or augmented sequence, as `writeSequenceTrajectories` needs.
struct SequenceTrajectories {
  core::Trajectory groundtruth;  ///< camera-to-world at the frame stamps
  std::string groundtruth_header;
  /// World pose of every object of the scene model while it exists (may be empty), in the
  /// model's object order.
  std::vector<core::Trajectory> objects;
  /// Appended to each object file's header: what the pose and its stamps cover.
  std::string object_note;
  std::uint64_t prior_seed = 1;
  std::string tool;  ///< "tessera synth" or "tessera augment", for the headers
};

/// Writes rgb.txt and depth.txt (the frames' image `names`), groundtruth.txt, objects/<id>.txt
/// (instance ids and names from `model`; a header-only file for an object that never appears)
/// and the drifting odometry prior prior/drift-<m/s>.txt at the scene's prior drift
/// (datasets/drifting_prior.h).
void writeSequenceTrajectories(const std::string& dir, const SceneModel& model,
                               const std::vector<std::string>& names,
                               const SequenceTrajectories& t);

}  // namespace tessera::synth
