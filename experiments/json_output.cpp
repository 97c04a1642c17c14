#include "experiments/json_output.h"

#include "slam/core/atomic_file.h"

namespace tessera::experiments {

nlohmann::ordered_json statsToJson(const eval::ErrorStatistics& s, bool with_count) {
  nlohmann::ordered_json j;
  if (with_count) j["pairs"] = s.count;
  j["rmse"] = s.rmse;
  j["mean"] = s.mean;
  j["median"] = s.median;
  j["std"] = s.std;
  j["min"] = s.min;
  j["max"] = s.max;
  return j;
}

void writeJson(const std::string& path, const nlohmann::ordered_json& j) {
  core::writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace tessera::experiments
