#pragma once
// Which camera intrinsics belong to a sequence folder. Datasets ship them in different forms
// (a YAML file, 7-Scenes' camera-intrinsics.txt, ORB-SLAM's TUM1/2/3.yaml, or nothing at all for
// raw TUM sequences), so the choice is a search with a fixed order, and the result says where
// the numbers came from: a wrong calibration biases every metric silently.
#include <string>

#include "slam/core/intrinsics.h"

namespace tessera::datasets {

/// Where a sequence's intrinsics came from.
enum class IntrinsicsSource {
  kOverride,        ///< given by the caller (numbers, a file or a preset name)
  kIntrinsicsYaml,  ///< <folder>/intrinsics.yaml (Tessera's own form, see Intrinsics::fromYaml)
  kCameraIntrinsicsTxt,  ///< <folder>/camera-intrinsics.txt, a 3x3 matrix (7-Scenes)
  kCameraYaml,  ///< the first *.yaml in the folder (by name) with a Camera.fx key (ORB-SLAM)
  kFolderName,  ///< none found, but the folder's name says which dataset (presetForFolderName)
  kPreset,      ///< none found: the tum-ros-default preset (525 525 319.5 239.5)
};

struct SequenceIntrinsics {
  core::Intrinsics K;
  IntrinsicsSource source = IntrinsicsSource::kPreset;
  /// The file the numbers were read from, or the preset name.
  std::string origin;
  /// For people: "camera-intrinsics.txt (/path/...)", "preset tum-ros-default (no file found)".
  std::string describe() const;
};

/// Searches `folder` in this order: intrinsics.yaml, camera-intrinsics.txt, *.yaml with a
/// Camera.fx key (sorted by file name, so the choice is deterministic), the preset its name
/// names (presetForFolderName), else the tum-ros-default preset. A file that is found but
/// malformed is an error (core::InputError), never a silent fall-through to the next candidate.
SequenceIntrinsics findSequenceIntrinsics(const std::string& folder);

/// The intrinsics preset a raw dataset folder's name identifies, or "" when it names none. The
/// folder's last path component, lower case, split into words at every character that is not a
/// letter or digit: "freiburg3" or "fr3" -> tum-fr3 (TUM's undistorted freiburg3 images, as in
/// rgbd_dataset_freiburg3_walking_xyz), "bonn" -> bonn (rgbd_bonn_balloon). freiburg1 and
/// freiburg2 name none: their colour images are distorted and their depth was registered to
/// them with the ROS default intrinsics, which the TUM benchmark recommends for them (and which
/// is the fallback anyway).
std::string presetForFolderName(const std::string& folder);

/// Reads a 3x3 camera matrix written as 3 rows of 3 numbers (7-Scenes camera-intrinsics.txt):
/// fx 0 cx / 0 fy cy / 0 0 1. The size is not in the file: width and height keep the
/// Intrinsics defaults (640x480, the Kinect v1 size 7-Scenes uses). Throws core::InputError
/// ("file:line: what") on a wrong shape, a non-number, or a matrix that is not a pinhole matrix
/// (non-zero skew, last row not 0 0 1).
core::Intrinsics readCameraMatrixFile(const std::string& path);

/// Reads intrinsics from a file given by the user: *.txt as a 3x3 matrix, anything else as YAML.
core::Intrinsics readIntrinsicsFile(const std::string& path);

}  // namespace tessera::datasets
