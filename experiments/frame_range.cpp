#include "experiments/frame_range.h"

#include <algorithm>
#include <exception>

#include "slam/core/error.h"

namespace tessera::experiments {

std::pair<std::size_t, std::size_t> parseFrameRange(const std::string& spec, std::size_t n) {
  if (spec.empty()) return {0, n};
  auto number = [&](const std::string& s, std::size_t fallback) -> std::size_t {
    if (s.empty()) return fallback;
    std::size_t used = 0;
    long long v = -1;
    try {
      v = std::stoll(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || v < 0) {
      throw core::ParameterError("--frames '" + spec + "': expected A:B with frame indices >= 0");
    }
    return static_cast<std::size_t>(v);
  };
  const auto colon = spec.find(':');
  if (colon == std::string::npos) {
    const std::size_t a = number(spec, 0);
    return {std::min(a, n), std::min(a + 1, n)};
  }
  const std::size_t a = number(spec.substr(0, colon), 0);
  const std::size_t b = number(spec.substr(colon + 1), n);
  if (b < a) throw core::ParameterError("--frames '" + spec + "': B must not be below A");
  return {std::min(a, n), std::min(b, n)};
}

}  // namespace tessera::experiments
