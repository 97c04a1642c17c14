#include "datasets/synth/scene.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "datasets/synth/textures.h"
#include "datasets/synth/waypoint_path.h"
#include "slam/core/error.h"

namespace tessera::synth {

namespace {

using core::ParameterError;

void checkPath(const std::vector<Waypoint>& path, const std::string& what) {
  if (path.empty()) throw ParameterError(what + ": path has no waypoints");
  try {
    WaypointPath check(path);
  } catch (const core::Error& e) {
    throw ParameterError(what + ": " + e.what());
  }
}

void checkTexture(const TextureSpec& t, const std::string& what) {
  const auto& kinds = textureKinds();
  if (std::find(kinds.begin(), kinds.end(), t.kind) == kinds.end()) {
    throw ParameterError(what + ": unknown texture kind '" + t.kind + "'");
  }
  if (!t.colour.empty() && !parseColour(t.colour)) {
    throw ParameterError(what + ": colour '" + t.colour + "' is not #rrggbb");
  }
  if (!(t.density >= 0.0)) throw ParameterError(what + ": negative texture density");
}

void checkSize(const core::Vec3& s, const std::string& what) {
  if (!(s.minCoeff() > 0.0) || !s.allFinite()) throw ParameterError(what + ": sizes must be > 0");
}

}  // namespace

const std::vector<std::string>& wallNames() {
  static const std::vector<std::string> names{"east", "west", "north", "south"};
  return names;
}

const std::vector<std::string>& postureNames() {
  static const std::vector<std::string> names{"walk", "stand", "sit"};
  return names;
}

int frameCount(const Scene& scene) {
  return std::max(1, static_cast<int>(std::lround(scene.duration * scene.fps)));
}

core::Intrinsics sceneIntrinsics(const Scene& scene) {
  core::Intrinsics K;
  if (scene.intrinsics) {
    K = *scene.intrinsics;
    K.width = scene.width;
    K.height = scene.height;
    return K;
  }
  const core::Intrinsics base = core::Intrinsics::preset(scene.intrinsics_preset);
  const double sx = static_cast<double>(scene.width) / base.width;
  const double sy = static_cast<double>(scene.height) / base.height;
  // Pixel-centre convention as Intrinsics::scaled: c' = (c + 0.5) s - 0.5.
  K.fx = base.fx * sx;
  K.fy = base.fy * sy;
  K.cx = (base.cx + 0.5) * sx - 0.5;
  K.cy = (base.cy + 0.5) * sy - 0.5;
  K.width = scene.width;
  K.height = scene.height;
  return K;
}

void resizeScene(Scene& scene, int width, int height) {
  if (width <= 0 || height <= 0) throw ParameterError("image size must be positive");
  if (scene.intrinsics) {
    core::Intrinsics& K = *scene.intrinsics;
    const double sx = static_cast<double>(width) / scene.width;
    const double sy = static_cast<double>(height) / scene.height;
    K.fx *= sx;
    K.fy *= sy;
    K.cx = (K.cx + 0.5) * sx - 0.5;
    K.cy = (K.cy + 0.5) * sy - 0.5;
  }
  scene.width = width;
  scene.height = height;
}

void validateScene(const Scene& s) {
  if (s.width <= 0 || s.height <= 0 || s.width > 16384 || s.height > 16384) {
    throw ParameterError("scene: image size must be in [1, 16384]");
  }
  if (!(s.fps > 0.0) || !(s.duration > 0.0)) {
    throw ParameterError("scene: fps and duration must be > 0");
  }
  if (!s.intrinsics) core::Intrinsics::preset(s.intrinsics_preset);  // throws on a bad name
  if (!sceneIntrinsics(s).isValid()) throw ParameterError("scene: invalid intrinsics");
  if (!(s.prior_drift >= 0.0)) throw ParameterError("scene: prior_drift must be >= 0");
  checkSize(s.room.size, "room");
  for (const TextureSpec* t : {&s.room.floor, &s.room.ceiling, &s.room.wall_east, &s.room.wall_west,
                               &s.room.wall_north, &s.room.wall_south}) {
    checkTexture(*t, "room");
  }
  std::set<std::string> names;
  auto named = [&](const std::string& kind, std::size_t i, const std::string& name) {
    const std::string what = kind + "[" + std::to_string(i) + "] '" + name + "'";
    if (!name.empty() && !names.insert(name).second) {
      throw ParameterError(what + ": name used twice");
    }
    return what;
  };
  for (std::size_t i = 0; i < s.furniture.size(); ++i) {
    const std::string what = named("furniture", i, s.furniture[i].name);
    checkSize(s.furniture[i].size, what);
    checkTexture(s.furniture[i].texture, what);
  }
  for (std::size_t i = 0; i < s.posters.size(); ++i) {
    const Poster& p = s.posters[i];
    const std::string what = named("posters", i, p.name);
    const auto& walls = wallNames();
    if (std::find(walls.begin(), walls.end(), p.wall) == walls.end()) {
      throw ParameterError(what + ": wall must be east, west, north or south");
    }
    if (!(p.width > 0.0) || !(p.height > 0.0)) throw ParameterError(what + ": sizes must be > 0");
    checkTexture(p.texture, what);
  }
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const PlanarObject& o = s.objects[i];
    const std::string what = named("objects", i, o.name);
    if (o.name.empty()) throw ParameterError(what + ": objects need a name");
    if (o.boxes.empty()) throw ParameterError(what + ": no boxes");
    for (const StackBox& b : o.boxes) {
      checkSize(b.size, what);
      checkTexture(b.texture, what);
    }
    checkPath(o.path, what);
    if (!(o.t_end >= o.t_begin)) throw ParameterError(what + ": t_end < t_begin");
  }
  for (std::size_t i = 0; i < s.people.size(); ++i) {
    const Person& p = s.people[i];
    const std::string what = named("people", i, p.name);
    const auto& postures = postureNames();
    if (std::find(postures.begin(), postures.end(), p.posture) == postures.end()) {
      throw ParameterError(what + ": posture must be walk, stand or sit");
    }
    if (!(p.height > 0.5 && p.height < 2.5)) throw ParameterError(what + ": height out of range");
    if (!p.pushes.empty()) {
      const bool found = std::any_of(s.objects.begin(), s.objects.end(),
                                     [&](const PlanarObject& o) { return o.name == p.pushes; });
      if (!found) throw ParameterError(what + ": pushes unknown object '" + p.pushes + "'");
    } else {
      checkPath(p.path, what);
    }
    checkTexture(p.shirt, what);
    checkTexture(p.trousers, what);
    if (!p.skin.empty() && !parseColour(p.skin)) {
      throw ParameterError(what + ": skin '" + p.skin + "' is not #rrggbb");
    }
    if (!(p.t_end >= p.t_begin)) throw ParameterError(what + ": t_end < t_begin");
  }
  if (s.objects.size() + s.people.size() > 65000) throw ParameterError("scene: too many instances");
  checkPath(s.camera.path, "camera");
  if (!(s.camera.height > 0.0)) throw ParameterError("camera: height must be > 0");
}

}  // namespace tessera::synth
