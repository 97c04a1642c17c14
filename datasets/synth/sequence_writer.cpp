#include "datasets/synth/sequence_writer.h"

#include <cmath>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>

#include "slam/core/atomic_file.h"
#include "slam/core/error.h"

namespace tessera::synth {

void writePng(const std::string& path, const cv::Mat& image, int level,
              std::vector<unsigned char>& buffer) {
  if (level != kPngFast && (level < 0 || level > 9)) {
    throw core::ParameterError("png compression level must be -1 (fast) or in [0, 9], got " +
                               std::to_string(level));
  }
  // OpenCV takes the speed-tuned path (SUB filter, level 1, Z_RLE) only when no level is given.
  const std::vector<int> params =
      level == kPngFast ? std::vector<int>{} : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, level};
  if (!cv::imencode(".png", image, buffer, params)) {
    throw core::InputError(path, "PNG encoding failed");
  }
  core::writeFileAtomically(path, std::string(buffer.begin(), buffer.end()));
}

std::string formatImageList(const std::vector<std::string>& names, const std::string& folder,
                            const std::string& what, const std::string& tool) {
  std::string s = "# " + what + "\n# written by " + tool + "\n# timestamp filename\n";
  for (const std::string& n : names) s += n.substr(0, n.size() - 4) + " " + folder + "/" + n + "\n";
  return s;
}

double toDepth16(const cv::Mat& depth, const cv::Mat& instance, double scale, cv::Mat& depth16) {
  CV_Assert(depth.type() == CV_32F && instance.type() == CV_16U && depth.size() == instance.size());
  depth16.create(depth.size(), CV_16U);
  std::size_t valid = 0, dynamic = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    const auto* m = instance.ptr<std::uint16_t>(v);
    auto* d = depth16.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const double raw = std::round(static_cast<double>(z[u]) * scale);
      d[u] = raw > 0 && raw <= 65535 ? static_cast<std::uint16_t>(raw) : 0;
      if (d[u] != 0) {
        ++valid;
        dynamic += m[u] != 0;
      }
    }
  }
  return valid > 0 ? static_cast<double>(dynamic) / static_cast<double>(valid) : 0.0;
}

}  // namespace tessera::synth
