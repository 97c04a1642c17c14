#pragma once
// Built-in scenes: eight after the custom sequences of Long et al. (RA-L 2022) (two box stacks
// and a person in view together, often covering most of the image), two after TUM fr3
// sitting_xyz / walking_xyz (people in front of a slowly moving camera in a static planar
// room), a fully static control, and a small smoke scene for tests. docs/synth.md lists them
// with lengths and measured dynamic shares.
#include <string>
#include <vector>

#include "datasets/synth/scene.h"

namespace tessera::synth {

struct PresetInfo {
  std::string name;
  std::string description;  ///< one line
};

/// All presets in a fixed order.
const std::vector<PresetInfo>& presetList();
/// The scene of a preset (640x480, its own seed). Throws core::ParameterError listing the
/// names for an unknown one.
Scene makePreset(const std::string& name);

}  // namespace tessera::synth
