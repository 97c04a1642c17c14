#include "tests/testing/test_data.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>

namespace tessera::testing {

namespace fs = std::filesystem;

std::string sharedDataDir() {
  if (const char* env = std::getenv("TESSERA_DATA"); env && *env) return env;
  return TESSERA_SHARED_DATA_DIR;
}

std::string sharedDataPath(const std::string& relative) {
  const fs::path p = fs::path(sharedDataDir()) / relative;
  return fs::exists(p) ? p.string() : std::string();
}

std::string makeTempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const fs::path p = fs::temp_directory_path() /
                     ("tessera-" + tag + "-" + std::to_string(::getpid()) + "-" +
                      std::to_string(counter++));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

}  // namespace tessera::testing
