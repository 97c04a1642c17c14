#pragma once
// A printable summary of a TumSequence (what `tessera info` shows): enough to see at a glance
// whether a folder was read the way its author meant (intrinsics source, depth scale,
// association, ground-truth coverage) before spending hours running on it.
#include <cstddef>
#include <functional>
#include <string>

#include "datasets/tum_sequence.h"

namespace tessera::datasets {

struct SequenceSummary {
  std::size_t frames = 0;
  double first_stamp = 0.0, last_stamp = 0.0;
  double duration = 0.0;      ///< s, from the frame stamps
  double fps = 0.0;           ///< (frames - 1) / duration
  int width = 0, height = 0;  ///< of frame 0 (decoded)
  /// Fraction of frame 0's pixels with valid depth, in [0, 1].
  double valid_depth_fraction = 0.0;
  /// Frames decoded successfully by the optional full check (0 when not run).
  std::size_t frames_checked = 0;
};

/// Decodes frame 0 (and, with check_all_frames, every frame, so that a corrupt image deep in a
/// sequence is found now rather than mid-run; errors propagate as core::InputError). `visit`,
/// when given, sees every frame the full check decodes, in order (callers add their own checks
/// without a second decoding pass).
SequenceSummary summarizeSequence(
    const TumSequence& seq, bool check_all_frames = false,
    const std::function<void(std::size_t, const TumFrame&)>& visit = {});

/// One "key value" line per item, stable for scripts: frames, stamps, duration, fps, image
/// size, intrinsics and source, depth scale and source, association, ground truth and coverage.
std::string formatSequenceSummary(const TumSequence& seq, const SequenceSummary& s);

}  // namespace tessera::datasets
