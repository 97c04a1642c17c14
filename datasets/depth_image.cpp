#include "datasets/depth_image.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "slam/core/error.h"

namespace tessera::datasets {

namespace {

// Reading the bytes ourselves (instead of cv::imread) separates "missing or unreadable" from
// "corrupt", which imread reports both as an empty Mat.
std::vector<unsigned char> readBytes(const std::string& path, const std::string& where) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw core::InputError(where, "image file does not exist");
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw core::InputError(where, "cannot read image file");
  if (bytes.empty()) throw core::InputError(where, "image file is empty");
  return bytes;
}

cv::Mat decode(const std::vector<unsigned char>& bytes, int flags, const std::string& where) {
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, flags);
  } catch (const cv::Exception& e) {
    throw core::InputError(where, std::string("cannot decode image (") + e.what() + ")");
  }
  if (image.empty()) {
    throw core::InputError(where, "cannot decode image (corrupt or not an image)");
  }
  return image;
}

const char* depthName(int depth) {
  switch (depth) {
    case CV_8U:
    case CV_8S:
      return "8-bit";
    case CV_16U:
    case CV_16S:
      return "16-bit";
    case CV_32S:
    case CV_32F:
      return "32-bit";
    default:
      return "64-bit";
  }
}

}  // namespace

cv::Mat readRawDepth(const std::string& path, const std::string& where) {
  const cv::Mat raw = decode(readBytes(path, where), cv::IMREAD_UNCHANGED, where);
  if (raw.depth() != CV_16U) {
    throw core::InputError(
        where, std::string("depth image must be 16-bit unsigned, found ") + depthName(raw.depth()));
  }
  if (raw.channels() != 1) {
    throw core::InputError(
        where, "depth image must have 1 channel, found " + std::to_string(raw.channels()));
  }
  return raw;
}

cv::Mat readColourImage(const std::string& path, const std::string& where) {
  return decode(readBytes(path, where), cv::IMREAD_COLOR, where);
}

cv::Mat rawDepthToMetres(const cv::Mat& raw, const DepthConversion& conversion) {
  if (!(conversion.scale > 0.0)) {
    throw core::ParameterError("depth scale must be positive, got " +
                               std::to_string(conversion.scale));
  }
  if (raw.type() != CV_16UC1) throw core::ParameterError("raw depth must be CV_16UC1");
  cv::Mat metres(raw.size(), CV_32FC1);
  // Multiplying by a float reciprocal would differ from raw / scale in the last bit for some
  // values; dividing in double and rounding once keeps metres == float(raw / scale) exactly.
  for (int r = 0; r < raw.rows; ++r) {
    const std::uint16_t* in = raw.ptr<std::uint16_t>(r);
    float* out = metres.ptr<float>(r);
    for (int c = 0; c < raw.cols; ++c) {
      const std::uint16_t v = in[c];
      const bool invalid = v == 0 || (conversion.saturated_is_invalid && v == 65535);
      out[c] = invalid ? 0.0f : static_cast<float>(v / conversion.scale);
    }
  }
  return metres;
}

}  // namespace tessera::datasets
