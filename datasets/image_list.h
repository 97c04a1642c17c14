#pragma once
// The image lists of the TUM layout: rgb.txt and depth.txt (`timestamp filename` per line) and
// the association files (`t_rgb rgb/file t_depth depth/file`) that associate.py writes.
#include <string>
#include <vector>

namespace tessera::datasets {

/// One listed image. `file` is as written in the list (relative to the sequence folder).
struct ImageListEntry {
  double stamp = 0.0;
  std::string file;
  int line = 0;  ///< 1-based line in the list file, for error messages
};

/// One row of an association file.
struct AssociationEntry {
  ImageListEntry rgb;
  ImageListEntry depth;
};

/// Reads rgb.txt / depth.txt. Stamps must be strictly increasing: an unsorted or repeated stamp
/// would make "the frame at time t" ambiguous, and the TUM tools silently keep one of the
/// duplicates, so it is reported instead. Throws core::InputError ("file:line: what") on a
/// missing file, a row without exactly 2 columns, a non-numeric or non-finite stamp, an unsorted
/// or duplicate stamp, and when the list holds no entries.
std::vector<ImageListEntry> readImageList(const std::string& path);

/// Reads an association file: exactly 4 columns per row, rgb stamps strictly increasing (same
/// reasons as above). Same errors as readImageList.
std::vector<AssociationEntry> readAssociationFile(const std::string& path);

}  // namespace tessera::datasets
