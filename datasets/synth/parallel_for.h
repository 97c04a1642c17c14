#pragma once
// A minimal deterministic parallel loop: items are claimed from an atomic counter by a fixed
// number of std::threads and each writes only its own result slot, so the outcome never
// depends on the thread count or on scheduling.
#include <cstddef>
#include <functional>

namespace tessera::synth {

/// Calls fn(i) for i in [0, n) on up to `threads` threads (0 = hardware_concurrency). The
/// first exception thrown by any call is rethrown after all threads joined.
void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& fn);

/// `threads`, or hardware_concurrency (at least 1) when 0.
int resolveThreads(int threads);

}  // namespace tessera::synth
