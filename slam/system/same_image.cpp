#include "slam/system/same_image.h"

#include <cstring>

namespace tessera::system {

bool sameImage(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty() || a.size() != b.size() || a.type() != b.type()) return false;
  const std::size_t row_bytes = static_cast<std::size_t>(a.cols) * a.elemSize();
  for (int v = 0; v < a.rows; ++v) {
    if (std::memcmp(a.ptr(v), b.ptr(v), row_bytes) != 0) return false;
  }
  return true;
}

}  // namespace tessera::system
