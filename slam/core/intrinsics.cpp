#include "slam/core/intrinsics.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <sstream>

#include "slam/core/atomic_file.h"
#include "slam/core/error.h"

namespace tessera::core {

namespace {

// Calibrations published with the datasets (TUM: "Intrinsic Camera Calibration of the Kinect";
// distortion ignored as in most RGB-D SLAM evaluations; fr3's images are already undistorted).
// 7-Scenes: its own camera-intrinsics.txt. Bonn RGB-D Dynamic (Palazzolo et al., IROS 2019,
// an ASUS Xtion, TUM layout and depth factor): the calibration on its web page, whose small
// distortion (k1 0.04, k2 -0.10) is ignored likewise.
const std::map<std::string, Intrinsics>& presets() {
  static const std::map<std::string, Intrinsics> p = {
      {"tum-fr1", {517.3, 516.5, 318.6, 255.3, 640, 480}},
      {"tum-fr2", {520.9, 521.0, 325.1, 249.7, 640, 480}},
      {"tum-fr3", {535.4, 539.2, 320.1, 247.6, 640, 480}},
      {"tum-ros-default", {525.0, 525.0, 319.5, 239.5, 640, 480}},
      {"7scenes", {585.0, 585.0, 320.0, 240.0, 640, 480}},
      {"bonn", {542.822841, 542.576870, 315.593520, 237.756098, 640, 480}},
  };
  return p;
}

double readNumber(const YAML::Node& n, const std::string& key, const std::string& path) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) throw InputError(path, "key '" + key + "' is not finite");
    return v;
  } catch (const YAML::Exception&) {
    const int line = n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
    throw InputError(line ? path + ":" + std::to_string(line) : path,
                     "key '" + key + "' is not a number");
  }
}

}  // namespace

Intrinsics Intrinsics::preset(const std::string& name) {
  auto it = presets().find(name);
  if (it == presets().end()) {
    std::string names;
    for (const auto& n : presetNames()) names += (names.empty() ? "" : ", ") + n;
    throw ParameterError("unknown intrinsics preset '" + name + "' (valid: " + names + ")");
  }
  return it->second;
}

std::vector<std::string> Intrinsics::presetNames() {
  std::vector<std::string> n;
  for (const auto& kv : presets()) n.push_back(kv.first);
  return n;
}

Intrinsics Intrinsics::fromYaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, "cannot open intrinsics file");
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path, "intrinsics file is not a YAML map");
  YAML::Node node = root["camera"] ? root["camera"] : root;
  std::string prefix;
  if (!node["fx"] && root["Camera.fx"]) {
    node = root;
    prefix = "Camera.";
  }
  Intrinsics K;
  double* fields[] = {&K.fx, &K.fy, &K.cx, &K.cy};
  const char* names[] = {"fx", "fy", "cx", "cy"};
  for (int i = 0; i < 4; ++i) {
    const std::string key = prefix + names[i];
    if (!node[key]) throw InputError(path, "missing key '" + key + "'");
    *fields[i] = readNumber(node[key], key, path);
  }
  const std::string wkey = prefix + "width", hkey = prefix + "height";
  if (node[wkey]) K.width = static_cast<int>(readNumber(node[wkey], wkey, path));
  if (node[hkey]) K.height = static_cast<int>(readNumber(node[hkey], hkey, path));
  if (!K.isValid()) {
    throw InputError(path, "invalid intrinsics (focal lengths and size must be positive)");
  }
  return K;
}

void Intrinsics::toYaml(const std::string& path) const {
  std::ostringstream s;
  s.precision(17);
  s << "# pinhole intrinsics, pixels; principal point relative to the top-left pixel centre\n"
    << "fx: " << fx << "\nfy: " << fy << "\ncx: " << cx << "\ncy: " << cy << "\nwidth: " << width
    << "\nheight: " << height << "\n";
  writeFileAtomically(path, s.str());
}

Intrinsics Intrinsics::scaled(double factor) const {
  Intrinsics K = *this;
  K.fx = fx * factor;
  K.fy = fy * factor;
  K.cx = (cx + 0.5) * factor - 0.5;
  K.cy = (cy + 0.5) * factor - 0.5;
  K.width = static_cast<int>(std::lround(width * factor));
  K.height = static_cast<int>(std::lround(height * factor));
  return K;
}

bool Intrinsics::isValid() const {
  return std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy) &&
         fx > 0 && fy > 0 && width > 0 && height > 0;
}

bool operator==(const Intrinsics& a, const Intrinsics& b) {
  return a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy && a.width == b.width &&
         a.height == b.height;
}

}  // namespace tessera::core
