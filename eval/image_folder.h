#pragma once
// Folders of per-frame PNG images named by their stamp (`<stamp>.png`: GT masks, predicted
// labels, depth), and the matching of two such folders frame by frame (docs/labels.md).
#include <optional>
#include <string>
#include <vector>

#include "eval/association.h"

namespace tessera::eval {

/// One PNG of a folder.
struct ImageFile {
  std::string name;             ///< file name without ".png"
  std::optional<double> stamp;  ///< the name read as a number (seconds), if it is one
  std::string path;
};

/// The folder to read: `dir/sub` when that is a folder (a sequence or run folder was given),
/// else `dir` itself (the image folder was given). Throws core::InputError naming `dir` when
/// neither exists.
std::string resolveImageFolder(const std::string& dir, const std::string& sub);

/// The PNG files of `folder` (other files are ignored): numeric names ascending by stamp first,
/// then the others by name. Throws core::InputError when the folder is missing, holds no PNG, or
/// two names denote the same stamp ("1.5.png" and "1.50.png" would make matching ambiguous).
std::vector<ImageFile> listPngFiles(const std::string& folder);

/// Pairs (index in `first`, index in `second`) of the same frame: numeric names associated with
/// the TUM rule (associateTum, |dt| < max_difference, one-to-one), other names matched exactly.
/// Sorted by the index in `first`. Both lists as listPngFiles returns them.
IndexPairs matchImageFiles(const std::vector<ImageFile>& first,
                           const std::vector<ImageFile>& second, double max_difference = 0.02);

/// The stem of a file name read as seconds: the whole string must parse as a finite number.
std::optional<double> parseStamp(const std::string& name);

}  // namespace tessera::eval
