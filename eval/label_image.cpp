#include "eval/label_image.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "slam/core/atomic_file.h"
#include "slam/core/error.h"

namespace tessera::eval {

cv::Mat readLabelImage(const std::string& path, const std::string& kind) {
  if (!std::filesystem::is_regular_file(path)) throw core::InputError(path, kind + " not found");
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw core::InputError(path, "cannot decode " + kind + " (not a PNG?)");
  if (m.depth() != CV_16U) {
    const std::string bits = m.depth() == CV_8U ? "8-bit" : "non-16-bit";
    throw core::InputError(
        path, bits + " image; a " + kind + " must be a single-channel 16-bit PNG (docs/labels.md)");
  }
  if (m.channels() != 1) {
    throw core::InputError(path, std::to_string(m.channels()) + "-channel image; a " + kind +
                                     " must be a single-channel 16-bit PNG (docs/labels.md)");
  }
  return m;
}

void writeLabelImage(const std::string& path, const cv::Mat& labels) {
  if (labels.type() != CV_16UC1) {
    throw core::ParameterError("writeLabelImage: " + path + ": image must be CV_16UC1");
  }
  // The encoder picks the format from the extension, so the temporary name must end in .png.
  const std::string tmp = core::temporaryPathFor(path) + ".png";
  bool ok = false;
  try {
    ok = cv::imwrite(tmp, labels);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw core::InputError(path, "cannot write label image");
  }
  core::commitTemporary(tmp, path);
}

std::vector<int> nonzeroLabels(const cv::Mat& labels) {
  // A presence table instead of a std::set: 64 KiB, no per-pixel allocation, ascending for free.
  std::vector<char> seen(65536, 0);
  for (int r = 0; r < labels.rows; ++r) {
    const std::uint16_t* row = labels.ptr<std::uint16_t>(r);
    for (int c = 0; c < labels.cols; ++c) seen[row[c]] = 1;
  }
  std::vector<int> ids;
  for (int v = 1; v < 65536; ++v) {
    if (seen[v]) ids.push_back(v);
  }
  return ids;
}

}  // namespace tessera::eval
