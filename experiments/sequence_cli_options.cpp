#include "experiments/sequence_cli_options.h"

#include "slam/core/intrinsics.h"

namespace tessera::experiments {

void addSequenceCliOptions(CLI::App* c, SequenceCliOptions& o) {
  std::string presets;
  for (const auto& p : core::Intrinsics::presetNames())
    presets += (presets.empty() ? "" : ", ") + p;
  c->add_option("--intrinsics", o.intrinsics,
                "intrinsics file (YAML or 3x3 .txt) or preset name (" + presets +
                    "); default: the folder's file, else the preset its name names (freiburg3, "
                    "bonn), else tum-ros-default");
  c->add_option("--depth-scale", o.depth_scale,
                "raw depth units per metre (default: 1000 if camera-intrinsics.txt, else 5000)");
}

datasets::TumSequenceOptions toSequenceOptions(const SequenceCliOptions& o) {
  datasets::TumSequenceOptions s;
  s.depth_scale = o.depth_scale;
  if (!o.intrinsics.empty()) {
    const bool is_file = o.intrinsics.find_first_of("/.") != std::string::npos;
    (is_file ? s.intrinsics_file : s.intrinsics_preset) = o.intrinsics;
  }
  return s;
}

}  // namespace tessera::experiments
