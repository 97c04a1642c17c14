#pragma once
// The command-line options that say how a sequence folder is read, shared by every subcommand
// that opens one (info, segment, run): the same spelling, help text and meaning everywhere.
#include <CLI/CLI.hpp>
#include <string>

#include "datasets/tum_sequence.h"

namespace tessera::experiments {

struct SequenceCliOptions {
  std::string intrinsics;    ///< a file (YAML or 3x3 .txt) or a preset name; empty = the folder's
  double depth_scale = 0.0;  ///< raw depth units per metre; <= 0 = automatic
};

/// Adds --intrinsics and --depth-scale to `c`, writing into `o` (which must outlive parsing).
void addSequenceCliOptions(CLI::App* c, SequenceCliOptions& o);

/// The TumSequenceOptions of these choices. --intrinsics is a file when it contains '/' or '.',
/// else a preset name: preset names have neither, file names practically always do, and deciding
/// by the spelling (not by existence) makes a mistyped path fail as a missing file, not as an
/// unknown preset.
datasets::TumSequenceOptions toSequenceOptions(const SequenceCliOptions& o);

}  // namespace tessera::experiments
