#pragma once
// scene.json of a generated sequence: what a consumer needs besides the images, in one file:
// instance ids and kinds, sizes, the surface-id -> (instance id, plane) table, the dynamic
// share of valid pixels per frame and its mean and max, and the generator's parameters.
// Deterministic (no times, no paths): two generations of one scene give identical bytes.
#include <string>

#include "datasets/synth/generator.h"
#include "datasets/synth/scene_model.h"

namespace tessera::synth {

struct SceneJsonInputs {
  const SceneModel* model = nullptr;
  const GenerationResult* result = nullptr;
  int frames = 0;
  int png_compression = -1;
  /// render::Renderer::description() (the rasteriser decides the exact bits).
  std::string renderer;
};

std::string formatSceneJson(const SceneJsonInputs& in);

}  // namespace tessera::synth
