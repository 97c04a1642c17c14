#pragma once
// Trajectory files in the TUM RGB-D format: `timestamp tx ty tz qx qy qz qw` per line.
#include <string>

#include "slam/core/trajectory.h"

namespace tessera::datasets {

struct TrajectoryReadOptions {
  /// What to do with rows whose quaternion is all zero or that contain NaN. false (default):
  /// throw core::InputError naming file and line, because such rows are almost always a bug of
  /// the writer. true: drop them with a warning on stderr, as the TUM RPE script does.
  bool skip_invalid_rows = false;
};

/// Reads a TUM trajectory the way the TUM scripts do: commas and tabs count as spaces, lines
/// starting with '#' and blank lines are skipped, a repeated stamp replaces the earlier line.
/// Quaternions are normalised. Errors (core::InputError, "file:line: what"): missing file, a
/// non-numeric field, a row without exactly 8 columns, NaN or zero quaternion, no poses at all.
core::Trajectory readTumTrajectory(const std::string& path, const TrajectoryReadOptions& opt = {});

/// Formats one pose line: stamp with the fewest decimals (at least 6) that read back to the same
/// double, values with 9 decimals, single spaces, no trailing separator.
std::string formatTumLine(const core::StampedPose& p);
/// The whole file content (optional '#' header line first), newline-terminated lines.
std::string formatTumTrajectory(const core::Trajectory& t, const std::string& header = "");
/// Writes atomically (temp file, then rename): an error never leaves a half-written file.
void writeTumTrajectory(const std::string& path, const core::Trajectory& t,
                        const std::string& header = "");

/// One pose in a TUM row's order without the stamp, "tx ty tz qx qy qz qw" (spaces or commas;
/// the quaternion is normalised). Throws core::InputError naming `where` for a count other than
/// 7, a non-numeric or non-finite value, or an all-zero quaternion.
core::SE3 parseTumPose(const std::string& text, const std::string& where);

/// Formats a stamp like formatTumLine does (shared by every TUM-style list writer).
std::string formatStamp(double stamp);

}  // namespace tessera::datasets
