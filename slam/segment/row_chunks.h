#pragma once
// Deterministic row-parallel loops: the rows are cut into a FIXED number of chunks that does not
// depend on the thread count, each chunk writes only its own slot, and callers reduce the slots
// in chunk order. So floating-point sums are bit-identical for 1, 2 or 64 threads.
#include <algorithm>
#include <opencv2/core.hpp>

namespace tessera::segment {

/// Rows per chunk: small enough for load balance on a few cores, large enough that the
/// per-chunk overhead (one task, one accumulator) is negligible.
inline constexpr int kRowsPerChunk = 16;

inline int rowChunkCount(int rows) { return (rows + kRowsPerChunk - 1) / kRowsPerChunk; }

/// Calls body(chunk, row_begin, row_end) for every chunk, in parallel when `parallel`.
template <typename Body>
void forEachRowChunk(int rows, bool parallel, const Body& body,
                     int rows_per_chunk = kRowsPerChunk) {
  const int chunks = (rows + rows_per_chunk - 1) / rows_per_chunk;
  auto run = [&](const cv::Range& r) {
    for (int c = r.start; c < r.end; ++c) {
      body(c, c * rows_per_chunk, std::min(rows, (c + 1) * rows_per_chunk));
    }
  };
  if (parallel && chunks > 1) {
    cv::parallel_for_(cv::Range(0, chunks), run);
  } else {
    run(cv::Range(0, chunks));
  }
}

}  // namespace tessera::segment
