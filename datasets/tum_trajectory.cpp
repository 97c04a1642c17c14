#include "datasets/tum_trajectory.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "datasets/text_table.h"
#include "slam/core/atomic_file.h"
#include "slam/core/error.h"

namespace tessera::datasets {

using core::InputError;

namespace {

std::string slurpFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open file (missing or unreadable)");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, "read error");
  return s.str();
}

bool isSeparator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

}  // namespace

core::Trajectory readTumTrajectory(const std::string& path, const TrajectoryReadOptions& opt) {
  // A direct tokeniser over the whole buffer (same rules as readTextTable): ground-truth files
  // have 20k+ lines and per-field string allocation dominated the evaluation time.
  const std::string data = slurpFile(path);
  std::vector<core::StampedPose> poses;
  poses.reserve(data.size() / 64);
  const char* p = data.c_str();
  const char* const end = p + data.size();
  int line = 0;
  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', end - p));
    if (!eol) eol = end;
    const char* q = p;
    while (q < eol && isSeparator(*q)) ++q;
    if (q == eol || *q == '#') {
      p = eol + 1;
      continue;
    }
    // Built lazily: only error paths need it.
    const auto where = [&] { return path + ":" + std::to_string(line); };
    double v[8];
    int n = 0;
    while (q < eol) {
      const char* tok = q;
      while (q < eol && !isSeparator(*q)) ++q;
      if (n < 8) {
        // from_chars is exact (round-to-nearest like strtod) and several times faster; what it
        // rejects (a leading '+', junk) goes through parseDouble for strtod's verdict.
        const auto res = std::from_chars(tok, q, v[n]);
        if (res.ec != std::errc() || res.ptr != q) {
          v[n] = parseDouble(std::string(tok, static_cast<std::size_t>(q - tok)), where(), n + 1);
        }
      }
      ++n;
      while (q < eol && isSeparator(*q)) ++q;
    }
    if (n != 8) {
      throw InputError(where(), "expected 8 columns (timestamp tx ty tz qx qy qz qw), found " +
                                    std::to_string(n));
    }
    bool finite = true;
    for (double x : v) finite = finite && std::isfinite(x);
    const bool zero_q = v[4] == 0.0 && v[5] == 0.0 && v[6] == 0.0 && v[7] == 0.0;
    if (!finite || zero_q) {
      const std::string what = !finite ? "non-finite value in pose" : "quaternion is all zero";
      if (!opt.skip_invalid_rows) throw InputError(where(), what);
      std::cerr << "warning: " << where() << ": " << what << ", skipping line\n";
    } else {
      const Eigen::Quaterniond quat(v[7], v[4], v[5], v[6]);  // Eigen order: w, x, y, z
      poses.push_back({v[0], core::SE3(quat, core::Vec3(v[1], v[2], v[3]))});
    }
    p = eol + 1;
  }
  if (poses.empty()) throw InputError(path, "no poses in trajectory file");
  return core::Trajectory::fromUnsorted(std::move(poses));
}

core::SE3 parseTumPose(const std::string& text, const std::string& where) {
  std::string spaced = text;
  for (char& c : spaced) {
    if (c == ',' || c == '\t') c = ' ';
  }
  std::istringstream in(spaced);
  std::vector<double> v;
  for (std::string tok; in >> tok;) {
    v.push_back(parseDouble(tok, where, static_cast<int>(v.size()) + 1));
  }
  if (v.size() != 7) {
    throw InputError(where,
                     "expected 7 values (tx ty tz qx qy qz qw), found " + std::to_string(v.size()));
  }
  for (double x : v) {
    if (!std::isfinite(x)) throw InputError(where, "non-finite value in pose");
  }
  if (v[3] == 0.0 && v[4] == 0.0 && v[5] == 0.0 && v[6] == 0.0) {
    throw InputError(where, "quaternion is all zero");
  }
  return core::SE3(Eigen::Quaterniond(v[6], v[3], v[4], v[5]), core::Vec3(v[0], v[1], v[2]));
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
