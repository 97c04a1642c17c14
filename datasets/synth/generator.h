#pragma once
// Writes a synthetic RGB-D sequence with complete ground truth in the TUM layout:
//
//   rgb/<stamp>.png        8-bit colour (sensor model applied unless disabled)
//   depth/<stamp>.png      16-bit depth, 5000 units per metre, 0 = invalid
//   masks/<stamp>.png      16-bit instance ids: 0 static (incl. furniture), 1..N moving
//   surfaces/<stamp>.png   16-bit planar-face ids, unique over the scene; 0 = non-planar
//   rgb.txt, depth.txt     TUM lists, the same stamps (1000.0 s + i / fps)
//   groundtruth.txt        camera-to-world, TUM format, one pose per frame
//   objects/<id>.txt       world pose of each moving planar object while it exists
//   prior/drift-<v>.txt    odometry-like prior (datasets::makeDriftingPrior)
//   intrinsics.yaml        the camera (core::Intrinsics::toYaml)
//   scene.json             ids, kinds, sizes, surface planes, dynamic share, parameters
//   scene.yaml             the scene as a YAML scene file (regenerates the same bytes)
//
// One Renderer on the calling thread; the sensor model, PNG encoding (compression level 1) and
// writing run on a pool of worker threads. Every random stream is seeded from the scene seed
// and the frame index, so the bytes of every file depend only on the scene, never on the
// thread count. Docs: docs/synth.md.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "datasets/synth/scene.h"

namespace tessera::synth {

/// Stamp of the first frame, seconds: a fixed epoch far from 0 so that stamps look like real
/// ones (and 0 never means "missing"), small enough to keep microsecond resolution.
constexpr double kStampEpoch = 1000.0;
/// Depth PNG units per metre (TUM convention).
constexpr double kDepthScale = 5000.0;

struct GeneratorOptions {
  /// Output folder; created if needed. Stale PNGs of an earlier `tessera synth` run in it
  /// (recognised by its scene.json) are removed first.
  std::string out_dir;
  /// Number of frames to write, from the start; <= 0 = all (round(duration fps)).
  int frames = 0;
  /// Worker threads for sensor model, encoding and writing; 0 = hardware_concurrency. The
  /// output does not depend on it.
  int threads = 0;
  /// PNG compression: kPngFast (-1, sequence_writer.h: SUB filter, zlib level 1, RLE), ~2.3x
  /// faster to encode than level 1 with libpng's adaptive filters and ~5 % smaller; or a zlib
  /// level 0-9.
  int png_compression = -1;
  /// Called on the calling thread with (frames finished, total) as frames complete.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct GenerationResult {
  int frames = 0;
  /// Per frame: pixels with valid depth that show a moving object or person, over all pixels
  /// with valid depth (0 when no pixel is valid).
  std::vector<double> dynamic_share;
  double dynamic_share_mean = 0.0;
  double dynamic_share_max = 0.0;
  /// Per frame: the sensor model's exposure gain applied to the colour image (1 when the
  /// sensor model or its exposure drift is off).
  std::vector<double> exposure_gain;
  /// Wall time of the whole generation and of the scene set-up (textures, meshes), seconds.
  double seconds = 0.0;
  double setup_seconds = 0.0;
  std::string out_dir;
};


/// Generates the sequence. Throws core::ParameterError for an invalid scene or options,
/// core::InputError when a file cannot be written, core::ComputeError on a render failure.
GenerationResult generateSequence(const Scene& scene, const GeneratorOptions& options);

}  // namespace tessera::synth
