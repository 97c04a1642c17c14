#pragma once
// Seed derivation for the synthetic generator: every random stream (one texture, one frame's
// sensor noise, the exposure walk, the odometry prior) gets its own seed computed from the
// scene seed and a stream tag, so streams never share an engine and the output of a frame
// depends only on (scene seed, frame index), not on the order in which threads ran.
#include <cstdint>
#include <string_view>

namespace tessera::synth {

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective mix with full avalanche, so
/// neighbouring inputs (frame 7 and frame 8) give unrelated seeds.
constexpr std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// FNV-1a of a tag, so stream names can be written as text ("frame", "prior", "texture").
constexpr std::uint64_t hashTag(std::string_view tag) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const char c : tag) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
  return h;
}

/// Seed of stream (tag, index) of a scene with seed `seed`.
constexpr std::uint64_t deriveSeed(std::uint64_t seed, std::string_view tag,
                                   std::uint64_t index = 0) {
  return mixSeed(mixSeed(seed ^ hashTag(tag)) + index);
}

}  // namespace tessera::synth
