#include "slam/core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace tessera::core {

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

bool liveProgressByDefault() {
  return ::isatty(STDERR_FILENO) == 1 && std::getenv("CI") == nullptr;
}

ProgressReporter::ProgressReporter(std::string label, std::size_t total, ProgressOptions options)
    : label_(std::move(label)), total_(total), options_(std::move(options)) {
  live_ = options_.live < 0 ? liveProgressByDefault() : options_.live > 0;
  start_ = now();
}

ProgressReporter::~ProgressReporter() {
  if (!finished_) {
    try {
      finish();
    } catch (...) {  // never throw from a destructor
    }
  }
}

double ProgressReporter::now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double ProgressReporter::elapsed() const { return now() - start_; }

double ProgressReporter::rate() const {
  const double e = elapsed();
  return done_ > 0 && e > 0 ? static_cast<double>(done_) / e : 0.0;
}

void ProgressReporter::update(std::size_t done) {
  done_ = done;
  if (!live_ || finished_) return;
  const double t = now();
  if (t - last_print_ < options_.min_interval_s && done < total_) return;
  last_print_ = t;
  const double r = rate();
  char buf[256];
  const double pct =
      total_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 0.0;
  const std::string eta =
      r > 0 && total_ >= done ? formatDuration(static_cast<double>(total_ - done) / r) : "?";
  const int n = std::snprintf(buf, sizeof buf, "%s: %zu/%zu %s (%.0f %%), %.1f %s/s, ETA %s",
                              label_.c_str(), done, total_, options_.unit.c_str(), pct, r,
                              options_.unit.c_str(), eta.c_str());
  std::string line(
      buf, static_cast<std::size_t>(std::max(0, std::min(n, static_cast<int>(sizeof buf) - 1))));
  const std::size_t width = line.size();
  if (width < last_width_) line.append(last_width_ - width, ' ');  // erase a longer old line
  last_width_ = width;
  std::ostream& out = options_.out ? *options_.out : std::cerr;
  out << '\r' << line << std::flush;
}

void ProgressReporter::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  std::ostream& out = options_.out ? *options_.out : std::cerr;
  if (live_ && last_width_ > 0) out << '\r' << std::string(last_width_, ' ') << '\r';
  const double e = elapsed();
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %zu %s in %.1f s (%.1f %s/s)", label_.c_str(), done_,
                options_.unit.c_str(), e, e > 0 ? static_cast<double>(done_) / e : 0.0,
                options_.unit.c_str());
  out << buf << (extra.empty() ? "" : ", ") << extra << "\n" << std::flush;
}

}  // namespace tessera::core
