#pragma once
// The `--frames A:B` option of the commands that walk a sequence (`tessera run`, `segment`).
#include <cstddef>
#include <string>
#include <utility>

namespace tessera::experiments {

/// "A:B" (A inclusive, B exclusive, either may be empty) clamped to [0, n); "A" alone is one
/// frame; "" is all. Throws core::ParameterError naming the option for anything else or B < A.
std::pair<std::size_t, std::size_t> parseFrameRange(const std::string& spec, std::size_t n);

}  // namespace tessera::experiments
