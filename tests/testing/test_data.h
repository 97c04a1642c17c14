#pragma once
// Helpers shared by the test suites: where the real data lives, and scratch folders.
#include <string>

namespace tessera::testing {

/// Folder with the shared real data: $TESSERA_DATA if set, else the path configured at build time
/// (../shared/data beside the checkout).
std::string sharedDataDir();
/// sharedDataDir()/relative if it exists, else "" (callers GTEST_SKIP with a message).
std::string sharedDataPath(const std::string& relative);
/// A fresh, empty folder under the system temp dir, unique per call. Every folder made here is
/// removed with its contents when the test process exits normally, unless TESSERA_KEEP_TEST_DIRS
/// is set (to look at a failing test's files); a crashed process leaves its folders behind.
std::string makeTempDir(const std::string& tag);

}  // namespace tessera::testing

/// Skips the current test with a clear message when a shared-data path is absent.
#define TESSERA_REQUIRE_DATA(var, relative)                                                     \
  const std::string var = ::tessera::testing::sharedDataPath(relative);                         \
  if (var.empty()) {                                                                            \
    GTEST_SKIP() << "shared data '" << (relative) << "' not found under "                       \
                 << ::tessera::testing::sharedDataDir() << " (set TESSERA_DATA to its folder)"; \
  }
