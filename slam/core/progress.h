#pragma once
// Progress of a long loop (frames generated, frames processed) on one carriage-returned stderr
// line: done/total, rate and ETA. The live line appears only when stderr is a terminal and the
// CI environment variable is unset (logs of CI runs and pipes stay clean); the one-line summary
// at finish() is always printed.
#include <chrono>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>

namespace tessera::core {

struct ProgressOptions {
  /// Where to print; nullptr = std::cerr.
  std::ostream* out = nullptr;
  /// Force the live line on or off; unset (-1) = automatic (stderr is a tty and CI unset).
  int live = -1;
  /// Minimum seconds between two live updates: 0.25 s keeps the terminal readable and the cost
  /// negligible even at thousands of updates per second.
  double min_interval_s = 0.25;
  /// Unit printed after the counts and in the rate ("frames" -> "12.3 frames/s").
  std::string unit = "frames";
  /// Seconds since an arbitrary origin; empty = std::chrono::steady_clock. For tests.
  std::function<double()> clock;
};

/// "1:02:03", "4:05" or "0:07": hours only when needed.
std::string formatDuration(double seconds);

/// True when a live progress line is wanted by default: stderr is a terminal and CI is unset.
bool liveProgressByDefault();

class ProgressReporter {
 public:
  ProgressReporter(std::string label, std::size_t total, ProgressOptions options = {});
  /// Prints the live line if due. `done` counts finished items (monotone).
  void update(std::size_t done);
  /// Clears the live line and prints "label: done unit in T s (R unit/s)" plus `extra` if not
  /// empty. Called by the destructor if not called before.
  void finish(const std::string& extra = "");
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Seconds since construction.
  double elapsed() const;
  /// Items per second so far (0 before the first item).
  double rate() const;

 private:
  double now() const;

  std::string label_;
  std::size_t total_;
  ProgressOptions options_;
  bool live_;
  double start_;
  double last_print_ = -1e300;
  std::size_t done_ = 0;
  bool finished_ = false;
  std::size_t last_width_ = 0;
};

}  // namespace tessera::core
