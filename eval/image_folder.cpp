#include "eval/image_folder.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>

#include "slam/core/error.h"

namespace tessera::eval {

namespace fs = std::filesystem;

std::optional<double> parseStamp(const std::string& name) {
  double v = 0.0;
  const char* end = name.data() + name.size();
  // from_chars is locale-independent (a German locale would break strtod on "1305031453.35").
  const auto [ptr, ec] = std::from_chars(name.data(), end, v);
  if (name.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string resolveImageFolder(const std::string& dir, const std::string& sub) {
  const fs::path nested = fs::path(dir) / sub;
  if (fs::is_directory(nested)) return nested.string();
  if (fs::is_directory(dir)) return dir;
  throw core::InputError(dir, "folder not found (expected it or its " + sub + "/ subfolder)");
}

std::vector<ImageFile> listPngFiles(const std::string& folder) {
  if (!fs::is_directory(folder)) throw core::InputError(folder, "folder not found");
  std::vector<ImageFile> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".png") continue;
    ImageFile f;
    f.name = entry.path().stem().string();
    f.stamp = parseStamp(f.name);
    f.path = entry.path().string();
    files.push_back(std::move(f));
  }
  if (files.empty()) throw core::InputError(folder, "no .png files in this folder");
  // Directory order is arbitrary; sorting makes every output deterministic.
  std::sort(files.begin(), files.end(), [](const ImageFile& a, const ImageFile& b) {
    if (a.stamp.has_value() != b.stamp.has_value()) return a.stamp.has_value();
    if (a.stamp && *a.stamp != *b.stamp) return *a.stamp < *b.stamp;
    return a.name < b.name;
  });
  for (std::size_t k = 1; k < files.size(); ++k) {
    if (files[k].stamp && files[k - 1].stamp && *files[k].stamp == *files[k - 1].stamp) {
      throw core::InputError(files[k].path, "same stamp as " + files[k - 1].path);
    }
  }
  return files;
}

IndexPairs matchImageFiles(const std::vector<ImageFile>& first,
                           const std::vector<ImageFile>& second, double max_difference) {
  std::vector<double> a_stamps, b_stamps;
  std::vector<std::size_t> a_index, b_index;
  std::map<std::string, std::size_t> b_names;
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (first[k].stamp) {
      a_stamps.push_back(*first[k].stamp);
      a_index.push_back(k);
    }
  }
  for (std::size_t k = 0; k < second.size(); ++k) {
    if (second[k].stamp) {
      b_stamps.push_back(*second[k].stamp);
      b_index.push_back(k);
    } else {
      b_names.emplace(second[k].name, k);
    }
  }
  IndexPairs pairs;
  for (const auto& [i, j] : associateTum(a_stamps, b_stamps, 0.0, max_difference)) {
    pairs.emplace_back(a_index[i], b_index[j]);
  }
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (first[k].stamp) continue;
    if (const auto it = b_names.find(first[k].name); it != b_names.end()) {
      pairs.emplace_back(k, it->second);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace tessera::eval
