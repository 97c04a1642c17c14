#include "tests/testing/test_data.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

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

namespace {

// The folders this process made; removed by the destructor at normal exit (static destruction
// runs after main returns, i.e. after every test and every test's files are closed).
class TempDirRegistry {
 public:
  void add(const fs::path& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(p);
  }
  ~TempDirRegistry() {
    if (const char* keep = std::getenv("TESSERA_KEEP_TEST_DIRS"); keep && *keep) return;
    for (const fs::path& p : dirs_) {
      std::error_code ec;  // best effort: a folder already gone is fine
      fs::remove_all(p, ec);
    }
  }

 private:
  std::mutex mutex_;
  std::vector<fs::path> dirs_;
};

TempDirRegistry& registry() {
  static TempDirRegistry r;
  return r;
}

}  // namespace

std::string makeTempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const fs::path p =
      fs::temp_directory_path() /
      ("tessera-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(p);
  fs::create_directories(p);
  registry().add(p);
  return p.string();
}

}  // namespace tessera::testing
