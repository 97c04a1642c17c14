#include "slam/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::core {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, WritesAndReplacesWithoutLeftovers) {
  const std::string dir = testing::makeTempDir("atomic");
  writeFileAtomically(dir + "/a.txt", "one\n");
  writeFileAtomically(dir + "/a.txt", "two\n");
  EXPECT_EQ(slurp(dir + "/a.txt"), "two\n");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, FailureKeepsExistingFileIntact) {
  const std::string dir = testing::makeTempDir("atomic-fail");
  EXPECT_THROW(writeFileAtomically(dir + "/no/such/dir/a.txt", "x"), InputError);
  // Target is a directory: the rename fails, the temp file is cleaned up.
  fs::create_directories(dir + "/target");
  std::ofstream(dir + "/target/keep") << "keep";
  EXPECT_THROW(writeFileAtomically(dir + "/target", "x"), InputError);
  EXPECT_EQ(slurp(dir + "/target/keep"), "keep");
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace tessera::core
