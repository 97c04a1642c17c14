#include "slam/core/progress.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace tessera::core {
namespace {

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(formatDuration(7.4), "0:07");
  EXPECT_EQ(formatDuration(245), "4:05");
  EXPECT_EQ(formatDuration(3723), "1:02:03");
  EXPECT_EQ(formatDuration(-1), "?");
}

TEST(Progress, NotLiveOnlyPrintsTheSummary) {
  std::ostringstream out;
  double now = 0.0;
  ProgressOptions o;
  o.out = &out;
  o.live = 0;
  o.clock = [&now] { return now; };
  ProgressReporter p("gen", 10, o);
  for (int i = 1; i <= 10; ++i) {
    now += 0.5;
    p.update(static_cast<std::size_t>(i));
  }
  p.finish("dynamic 40 %");
  EXPECT_EQ(out.str(), "gen: 10 frames in 5.0 s (2.0 frames/s), dynamic 40 %\n");
}

TEST(Progress, LiveLineIsCarriageReturnedRateLimitedAndCleared) {
  std::ostringstream out;
  double now = 0.0;
  ProgressOptions o;
  o.out = &out;
  o.live = 1;
  o.min_interval_s = 1.0;
  o.clock = [&now] { return now; };
  {
    ProgressReporter p("gen", 100, o);
    for (int i = 1; i <= 40; ++i) {
      now += 0.125;  // exact in binary: the 1 s spacing is hit exactly
      p.update(static_cast<std::size_t>(i));
    }
    EXPECT_NEAR(p.rate(), 8.0, 1e-9);
  }  // the destructor finishes
  const std::string s = out.str();
  // 5 s, at most one live line per second (at 0.125, 1.125, ... 4.125 s), then the line is
  // cleared (one more \r) and the summary printed: the only newline.
  EXPECT_EQ(std::count(s.begin(), s.end(), '\r'), 5 + 2);
  EXPECT_NE(s.find("\rgen: 9/100 frames (9 %), 8.0 frames/s, ETA 0:11"), std::string::npos) << s;
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1);
  EXPECT_NE(s.find("\rgen: 40 frames in 5.0 s (8.0 frames/s)\n"), std::string::npos) << s;
}

TEST(Progress, AutomaticModeNeedsATerminalAndNoCi) {
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  EXPECT_EQ(liveProgressByDefault(), tty && std::getenv("CI") == nullptr);
  if (std::getenv("CI") != nullptr) {
    EXPECT_FALSE(liveProgressByDefault());
  }
}

}  // namespace
}  // namespace tessera::core
