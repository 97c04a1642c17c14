#pragma once
// JSON outputs of the command line (schemas documented in docs/json-schemas.md).
#include <nlohmann/json.hpp>
#include <string>

#include "eval/statistics.h"

namespace tessera::experiments {

/// {"pairs": N, "rmse", "mean", "median", "std", "min", "max"}; "pairs" only when with_count.
nlohmann::ordered_json statsToJson(const eval::ErrorStatistics& s, bool with_count = true);
/// Pretty-printed, written atomically.
void writeJson(const std::string& path, const nlohmann::ordered_json& j);

}  // namespace tessera::experiments
