#include "datasets/tum_trajectory.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "slam/core/atomic_file.h"
#include "slam/core/error.h"
#include "datasets/text_table.h"

namespace tessera::datasets {

using core::InputError;

core::Trajectory readTumTrajectory(const std::string& path, const TrajectoryReadOptions& opt) {
  const std::vector<TextRow> rows = readTextTable(path);
  std::vector<core::StampedPose> poses;
  poses.reserve(rows.size());
  for (const TextRow& row : rows) {
    const std::string where = path + ":" + std::to_string(row.line);
    if (row.fields.size() != 8) {
      throw InputError(where, "expected 8 columns (timestamp tx ty tz qx qy qz qw), found " +
                                  std::to_string(row.fields.size()));
    }
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = parseDouble(row.fields[i], where, i + 1);
    bool has_nan = false;
    for (double x : v) has_nan = has_nan || std::isnan(x) || std::isinf(x);
    const bool zero_q = v[4] == 0.0 && v[5] == 0.0 && v[6] == 0.0 && v[7] == 0.0;
    if (has_nan || zero_q) {
      const std::string what = has_nan ? "non-finite value in pose" : "quaternion is all zero";
      if (!opt.skip_invalid_rows) throw InputError(where, what);
      std::cerr << "warning: " << where << ": " << what << ", skipping line\n";
      continue;
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // Eigen order: w, x, y, z
    poses.push_back({v[0], core::SE3(q, core::Vec3(v[1], v[2], v[3]))});
  }
  if (poses.empty()) throw InputError(path, "no poses in trajectory file");
  return core::Trajectory::fromUnsorted(std::move(poses));
}

std::string formatStamp(double stamp) {
  char buf[64];
  for (int decimals = 6; decimals <= 12; ++decimals) {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, stamp);
    if (std::strtod(buf, nullptr) == stamp) return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", stamp);
  return buf;
}

std::string formatTumLine(const core::StampedPose& p) {
  const Eigen::Quaterniond q = p.pose.quaternion();
  const core::Vec3& t = p.pose.translation();
  char buf[256];
  std::snprintf(buf, sizeof buf, " %.9f %.9f %.9f %.9f %.9f %.9f %.9f", t.x(), t.y(), t.z(), q.x(),
                q.y(), q.z(), q.w());
  return formatStamp(p.stamp) + buf;
}

std::string formatTumTrajectory(const core::Trajectory& t, const std::string& header) {
  std::string out;
  out.reserve(t.size() * 96 + header.size() + 4);
  if (!header.empty()) out += "# " + header + "\n";
  for (const auto& p : t) {
    out += formatTumLine(p);
    out += '\n';
  }
  return out;
}

void writeTumTrajectory(const std::string& path, const core::Trajectory& t,
                        const std::string& header) {
  core::writeFileAtomically(path, formatTumTrajectory(t, header));
}

}  // namespace tessera::datasets
