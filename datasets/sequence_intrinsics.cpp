#include "datasets/sequence_intrinsics.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <vector>

#include "datasets/text_table.h"
#include "slam/core/error.h"

namespace tessera::datasets {

namespace fs = std::filesystem;

namespace {

// A textual test rather than a YAML parse: OpenCV-written files start with "%YAML:1.0", which
// YAML parsers may reject, and this check only decides which file to hand to fromYaml.
bool hasCameraFxKey(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line.compare(first, 10, "Camera.fx:") == 0) return true;
  }
  return false;
}

}  // namespace

std::string SequenceIntrinsics::describe() const {
  switch (source) {
    case IntrinsicsSource::kOverride:
      return "override (" + origin + ")";
    case IntrinsicsSource::kIntrinsicsYaml:
      return "intrinsics.yaml (" + origin + ")";
    case IntrinsicsSource::kCameraIntrinsicsTxt:
      return "camera-intrinsics.txt (" + origin + ")";
    case IntrinsicsSource::kCameraYaml:
      return "Camera.fx YAML (" + origin + ")";
    case IntrinsicsSource::kFolderName:
      return "preset " + origin + " (named by the folder; no intrinsics file in it)";
    case IntrinsicsSource::kPreset:
      break;
  }
  return "preset " + origin + " (no intrinsics file in the folder)";
}

core::Intrinsics readCameraMatrixFile(const std::string& path) {
  const std::vector<TextRow> rows = readTextTable(path);
  if (rows.size() != 3) {
    throw core::InputError(path, "expected a 3x3 camera matrix (3 rows), found " +
                                     std::to_string(rows.size()) + " rows");
  }
  double m[3][3];
  for (int r = 0; r < 3; ++r) {
    const std::string where = path + ":" + std::to_string(rows[r].line);
    if (rows[r].fields.size() != 3) {
      throw core::InputError(where, "expected 3 columns of the camera matrix, found " +
                                        std::to_string(rows[r].fields.size()));
    }
    for (int c = 0; c < 3; ++c) m[r][c] = parseDouble(rows[r].fields[c], where, c + 1);
  }
  if (m[0][1] != 0.0 || m[1][0] != 0.0 || m[2][0] != 0.0 || m[2][1] != 0.0 || m[2][2] != 1.0) {
    throw core::InputError(path,
                           "not a pinhole camera matrix (expected fx 0 cx / 0 fy cy / 0 0 1)");
  }
  core::Intrinsics K;
  K.fx = m[0][0];
  K.fy = m[1][1];
  K.cx = m[0][2];
  K.cy = m[1][2];
  if (!K.isValid()) throw core::InputError(path, "invalid intrinsics (focal lengths must be > 0)");
  return K;
}

core::Intrinsics readIntrinsicsFile(const std::string& path) {
  if (fs::path(path).extension() == ".txt") return readCameraMatrixFile(path);
  return core::Intrinsics::fromYaml(path);
}

SequenceIntrinsics findSequenceIntrinsics(const std::string& folder) {
  const fs::path dir(folder);
  std::error_code ec;
  if (const fs::path p = dir / "intrinsics.yaml"; fs::is_regular_file(p, ec)) {
    return {core::Intrinsics::fromYaml(p.string()), IntrinsicsSource::kIntrinsicsYaml, p.string()};
  }
  if (const fs::path p = dir / "camera-intrinsics.txt"; fs::is_regular_file(p, ec)) {
    return {readCameraMatrixFile(p.string()), IntrinsicsSource::kCameraIntrinsicsTxt, p.string()};
  }
  std::vector<fs::path> yamls;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.extension() == ".yaml" && fs::is_regular_file(p, ec)) yamls.push_back(p);
  }
  std::sort(yamls.begin(), yamls.end());
  for (const fs::path& p : yamls) {
    if (hasCameraFxKey(p)) {
      return {core::Intrinsics::fromYaml(p.string()), IntrinsicsSource::kCameraYaml, p.string()};
    }
  }
  if (const std::string name = presetForFolderName(folder); !name.empty()) {
    return {core::Intrinsics::preset(name), IntrinsicsSource::kFolderName, name};
  }
  return {core::Intrinsics::preset("tum-ros-default"), IntrinsicsSource::kPreset,
          "tum-ros-default"};
}

std::string presetForFolderName(const std::string& folder) {
  fs::path p = fs::path(folder).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "dir/" normalises to "dir/" + ""
  std::vector<std::string> words(1);
  for (const char ch : p.filename().string()) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c)) {
      words.back() += static_cast<char>(std::tolower(c));
    } else if (!words.back().empty()) {
      words.emplace_back();
    }
  }
  for (const std::string& w : words) {
    if (w == "freiburg3" || w == "fr3") return "tum-fr3";
    if (w == "bonn") return "bonn";
  }
  return "";
}

}  // namespace tessera::datasets
