#include "datasets/object_trajectories.h"

#include <charconv>
#include <filesystem>
#include <optional>

#include "datasets/tum_trajectory.h"
#include "slam/core/error.h"

namespace tessera::datasets {

namespace {

std::optional<int> positiveId(const std::string& s) {
  int v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

}  // namespace

std::map<int, core::Trajectory> readObjectTrajectories(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw core::InputError(dir, "folder not found");
  std::map<int, core::Trajectory> objects;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".txt") continue;
    const std::optional<int> id = positiveId(entry.path().stem().string());
    if (!id) {
      throw core::InputError(entry.path().string(),
                             "object trajectory files must be named <id>.txt with a positive "
                             "integer id");
    }
    objects[*id] = readTumTrajectory(entry.path().string());
  }
  return objects;
}

}  // namespace tessera::datasets
