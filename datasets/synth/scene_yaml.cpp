#include "datasets/synth/scene_yaml.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include "datasets/synth/textures.h"
#include "slam/core/atomic_file.h"
#include "slam/core/error.h"

namespace tessera::synth {

namespace {

using core::InputError;

// ------------------------------------------------------------------------------ reading

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  std::string where(const YAML::Node& n) const {
    return source_ + ":" + std::to_string(n.Mark().line + 1);
  }
  std::string where(const YAML::Mark& m) const {
    return source_ + ":" + std::to_string(m.line + 1);
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    throw InputError(where(n), what);
  }

  void requireMap(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) fail(n, what + ": expected a mapping (key: value lines)");
  }
  void requireSeq(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence()) fail(n, what + ": expected a list");
  }
  /// Every key of map `n` must be one of `allowed`.
  void checkKeys(const YAML::Node& n, const std::string& what,
                 std::initializer_list<const char*> allowed) const {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.Scalar();
      const bool ok =
          std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; });
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        throw InputError(where(it->first.Mark()),
                         "unknown key '" + key + "' in " + what + " (allowed: " + list + ")");
      }
    }
  }

  template <class T>
  T as(const YAML::Node& n, const std::string& key, const char* type) const {
    if (!n.IsScalar()) fail(n, key + ": expected " + std::string(type));
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, key + ": expected " + std::string(type) + ", got '" + n.Scalar() + "'");
    }
  }
  void get(const YAML::Node& m, const char* key, double& out) const {
    if (const YAML::Node n = m[key]) {
      out = as<double>(n, key, "a number");
      if (std::isnan(out)) fail(n, std::string(key) + ": NaN is not allowed");
    }
  }
  void get(const YAML::Node& m, const char* key, int& out) const {
    if (const YAML::Node n = m[key]) out = as<int>(n, key, "an integer");
  }
  void get(const YAML::Node& m, const char* key, std::uint64_t& out) const {
    if (const YAML::Node n = m[key]) out = as<std::uint64_t>(n, key, "a non-negative integer");
  }
  void get(const YAML::Node& m, const char* key, bool& out) const {
    if (const YAML::Node n = m[key]) out = as<bool>(n, key, "true or false");
  }
  void get(const YAML::Node& m, const char* key, std::string& out) const {
    if (const YAML::Node n = m[key]) out = as<std::string>(n, key, "a string");
  }
  void get(const YAML::Node& m, const char* key, core::Vec3& out) const {
    if (const YAML::Node n = m[key]) {
      if (!n.IsSequence() || n.size() != 3) fail(n, std::string(key) + ": expected [x, y, z]");
      for (std::size_t i = 0; i < 3; ++i)
        out[static_cast<Eigen::Index>(i)] = as<double>(n[i], key, "a number");
    }
  }
  void positive(const YAML::Node& m, const char* key, double value) const {
    if (!(value > 0.0)) fail(m[key] ? m[key] : m, std::string(key) + " must be > 0");
  }
  void positive(const YAML::Node& m, const char* key, const core::Vec3& v) const {
    if (!(v.minCoeff() > 0.0))
      fail(m[key] ? m[key] : m, std::string(key) + ": all sizes must be > 0");
  }
  template <class List>
  void oneOf(const YAML::Node& m, const char* key, const std::string& value,
             const List& allowed) const {
    if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(m[key] ? m[key] : m, std::string(key) + ": '" + value + "' is not one of " + list);
    }
  }

  TextureSpec texture(const YAML::Node& n, const std::string& what) const {
    TextureSpec t;
    if (n.IsScalar()) {
      t.kind = n.Scalar();
    } else {
      requireMap(n, what);
      checkKeys(n, what, {"kind", "seed", "colour", "text", "density"});
      if (!n["kind"]) fail(n, what + ": 'kind' is required");
      get(n, "kind", t.kind);
      get(n, "seed", t.seed);
      get(n, "colour", t.colour);
      get(n, "text", t.text);
      get(n, "density", t.density);
      if (!t.colour.empty() && !parseColour(t.colour)) {
        fail(n["colour"], what + ": colour '" + t.colour + "' is not #rrggbb");
      }
      if (t.density < 0) fail(n["density"], what + ": density must be >= 0");
    }
    const auto& kinds = textureKinds();
    if (std::find(kinds.begin(), kinds.end(), t.kind) == kinds.end()) {
      std::string list;
      for (const auto& k : kinds) list += std::string(list.empty() ? "" : ", ") + k;
      fail(n.IsScalar() ? n : n["kind"],
           what + ": unknown texture kind '" + t.kind + "' (" + list + ")");
    }
    return t;
  }
  void getTexture(const YAML::Node& m, const char* key, TextureSpec& out) const {
    if (const YAML::Node n = m[key]) out = texture(n, key);
  }

  std::vector<Waypoint> path(const YAML::Node& n, const std::string& what) const {
    requireSeq(n, what);
    if (n.size() == 0) fail(n, what + ": needs at least one waypoint");
    std::vector<Waypoint> out;
    double previous_end = -INFINITY;
    for (const YAML::Node& w : n) {
      requireMap(w, what + " waypoint");
      checkKeys(w, what + " waypoint", {"t", "x", "y", "yaw", "hold", "stop"});
      for (const char* k : {"t", "x", "y"}) {
        if (!w[k]) fail(w, what + " waypoint: '" + std::string(k) + "' is required");
      }
      Waypoint p;
      get(w, "t", p.t);
      get(w, "x", p.x);
      get(w, "y", p.y);
      get(w, "yaw", p.yaw_deg);
      get(w, "hold", p.hold);
      get(w, "stop", p.stop);
      if (!std::isfinite(p.t) || !std::isfinite(p.x) || !std::isfinite(p.y) ||
          !std::isfinite(p.yaw_deg) || !std::isfinite(p.hold)) {
        fail(w, what + " waypoint: values must be finite");
      }
      if (p.hold < 0) fail(w["hold"], what + " waypoint: hold must be >= 0");
      if (!(p.t > previous_end)) {
        fail(w["t"], what + ": waypoint time t = " + fmt::format("{}", p.t) +
                         " s does not come after the previous waypoint (t + hold = " +
                         fmt::format("{}", previous_end) + " s); times must increase");
      }
      previous_end = p.t + p.hold;
      out.push_back(p);
    }
    return out;
  }

 private:
  std::string source_;
};

void readSensor(const Reader& r, const YAML::Node& n, Scene& s) {
  r.requireMap(n, "sensor");
  r.checkKeys(n, "sensor",
              {"enabled",        "axial_noise",     "axial_a",           "axial_b",
               "axial_z0",       "lateral_noise",   "lateral_sigma_px",  "quantisation",
               "baseline_m",     "subpixel_steps",  "range_limits",      "min_depth",
               "max_depth",      "grazing_dropout", "grazing_start_deg", "grazing_full_deg",
               "shadows",        "edge_jump_rel",   "colour_noise",      "colour_sigma",
               "exposure_drift", "exposure_step",   "exposure_range"});
  SensorOptions& o = s.sensor;
  r.get(n, "enabled", s.sensor_enabled);
  r.get(n, "axial_noise", o.axial_noise);
  r.get(n, "axial_a", o.axial_a);
  r.get(n, "axial_b", o.axial_b);
  r.get(n, "axial_z0", o.axial_z0);
  r.get(n, "lateral_noise", o.lateral_noise);
  r.get(n, "lateral_sigma_px", o.lateral_sigma_px);
  r.get(n, "quantisation", o.quantisation);
  r.get(n, "baseline_m", o.baseline_m);
  r.get(n, "subpixel_steps", o.subpixel_steps);
  r.get(n, "range_limits", o.range_limits);
  r.get(n, "min_depth", o.min_depth);
  r.get(n, "max_depth", o.max_depth);
  r.get(n, "grazing_dropout", o.grazing_dropout);
  r.get(n, "grazing_start_deg", o.grazing_start_deg);
  r.get(n, "grazing_full_deg", o.grazing_full_deg);
  r.get(n, "shadows", o.shadows);
  r.get(n, "edge_jump_rel", o.edge_jump_rel);
  r.get(n, "colour_noise", o.colour_noise);
  r.get(n, "colour_sigma", o.colour_sigma);
  r.get(n, "exposure_drift", o.exposure_drift);
  r.get(n, "exposure_step", o.exposure_step);
  r.get(n, "exposure_range", o.exposure_range);
  if (o.quantisation && !(o.subpixel_steps > 0)) r.fail(n, "sensor: subpixel_steps must be > 0");
  if (!(o.grazing_full_deg > o.grazing_start_deg)) {
    r.fail(n, "sensor: grazing_full_deg must exceed grazing_start_deg");
  }
}

void readRoom(const Reader& r, const YAML::Node& n, Room& room) {
  r.requireMap(n, "room");
  r.checkKeys(n, "room", {"size", "floor", "ceiling", "walls"});
  r.get(n, "size", room.size);
  r.positive(n, "size", room.size);
  r.getTexture(n, "floor", room.floor);
  r.getTexture(n, "ceiling", room.ceiling);
  if (const YAML::Node w = n["walls"]) {
    if (w.IsScalar()) {  // one texture for all four walls
      room.wall_east = room.wall_west = room.wall_north = room.wall_south = r.texture(w, "walls");
    } else {
      r.requireMap(w, "walls");
      r.checkKeys(w, "walls", {"east", "west", "north", "south"});
      r.getTexture(w, "east", room.wall_east);
      r.getTexture(w, "west", room.wall_west);
      r.getTexture(w, "north", room.wall_north);
      r.getTexture(w, "south", room.wall_south);
    }
  }
}

void readTimes(const Reader& r, const YAML::Node& n, double& t_begin, double& t_end) {
  r.get(n, "t_begin", t_begin);
  r.get(n, "t_end", t_end);
  if (!(t_end >= t_begin)) r.fail(n["t_end"] ? n["t_end"] : n, "t_end must be >= t_begin");
}

Scene readScene(const YAML::Node& root, const Reader& r) {
  Scene s;
  r.requireMap(root, "scene");
  r.checkKeys(
      root, "scene",
      {"name", "description", "width", "height", "fps", "duration", "seed", "intrinsics", "sensor",
       "prior_drift", "room", "camera", "furniture", "posters", "objects", "people"});
  r.get(root, "name", s.name);
  r.get(root, "description", s.description);
  r.get(root, "width", s.width);
  r.get(root, "height", s.height);
  if (s.width <= 0 || s.width > 16384) r.fail(root["width"], "width must be in [1, 16384]");
  if (s.height <= 0 || s.height > 16384) r.fail(root["height"], "height must be in [1, 16384]");
  r.get(root, "fps", s.fps);
  r.positive(root, "fps", s.fps);
  r.get(root, "duration", s.duration);
  r.positive(root, "duration", s.duration);
  if (!std::isfinite(s.duration)) r.fail(root["duration"], "duration must be finite");
  r.get(root, "seed", s.seed);
  r.get(root, "prior_drift", s.prior_drift);
  if (!(s.prior_drift >= 0)) r.fail(root["prior_drift"], "prior_drift must be >= 0");
  if (const YAML::Node k = root["intrinsics"]) {
    if (k.IsScalar()) {
      s.intrinsics_preset = k.Scalar();
      r.oneOf(root, "intrinsics", s.intrinsics_preset, core::Intrinsics::presetNames());
    } else {
      r.requireMap(k, "intrinsics");
      r.checkKeys(k, "intrinsics", {"fx", "fy", "cx", "cy"});
      core::Intrinsics K;
      for (const char* key : {"fx", "fy", "cx", "cy"}) {
        if (!k[key]) r.fail(k, std::string("intrinsics: '") + key + "' is required");
      }
      r.get(k, "fx", K.fx);
      r.get(k, "fy", K.fy);
      r.get(k, "cx", K.cx);
      r.get(k, "cy", K.cy);
      if (!(K.fx > 0) || !(K.fy > 0)) r.fail(k, "intrinsics: fx and fy must be > 0");
      s.intrinsics = K;
    }
  }
  if (const YAML::Node n = root["sensor"]) readSensor(r, n, s);
  if (const YAML::Node n = root["room"]) readRoom(r, n, s.room);

  const YAML::Node cam = root["camera"];
  if (!cam) r.fail(root, "scene: 'camera' with a 'path' is required");
  r.requireMap(cam, "camera");
  r.checkKeys(cam, "camera", {"height", "tilt", "path"});
  r.get(cam, "height", s.camera.height);
  r.positive(cam, "height", s.camera.height);
  r.get(cam, "tilt", s.camera.tilt_deg);
  if (!cam["path"]) r.fail(cam, "camera: 'path' is required");
  s.camera.path = r.path(cam["path"], "camera path");

  if (const YAML::Node list = root["furniture"]) {
    r.requireSeq(list, "furniture");
    for (const YAML::Node& n : list) {
      r.requireMap(n, "furniture item");
      r.checkKeys(n, "furniture item", {"name", "size", "position", "yaw", "texture"});
      FurnitureBox f;
      r.get(n, "name", f.name);
      r.get(n, "size", f.size);
      r.positive(n, "size", f.size);
      r.get(n, "position", f.position);
      r.get(n, "yaw", f.yaw_deg);
      r.getTexture(n, "texture", f.texture);
      s.furniture.push_back(f);
    }
  }
  if (const YAML::Node list = root["posters"]) {
    r.requireSeq(list, "posters");
    for (const YAML::Node& n : list) {
      r.requireMap(n, "poster");
      r.checkKeys(n, "poster", {"name", "wall", "offset", "z", "width", "height", "texture"});
      Poster p;
      r.get(n, "name", p.name);
      r.get(n, "wall", p.wall);
      r.oneOf(n, "wall", p.wall, wallNames());
      r.get(n, "offset", p.offset);
      r.get(n, "z", p.z);
      r.get(n, "width", p.width);
      r.positive(n, "width", p.width);
      r.get(n, "height", p.height);
      r.positive(n, "height", p.height);
      r.getTexture(n, "texture", p.texture);
      s.posters.push_back(p);
    }
  }
  if (const YAML::Node list = root["objects"]) {
    r.requireSeq(list, "objects");
    for (const YAML::Node& n : list) {
      r.requireMap(n, "object");
      r.checkKeys(n, "object", {"name", "boxes", "path", "t_begin", "t_end"});
      PlanarObject o;
      r.get(n, "name", o.name);
      if (o.name.empty()) r.fail(n, "object: 'name' is required");
      const YAML::Node boxes = n["boxes"];
      if (!boxes) r.fail(n, "object '" + o.name + "': 'boxes' is required");
      r.requireSeq(boxes, "boxes");
      if (boxes.size() == 0) r.fail(boxes, "object '" + o.name + "': needs at least one box");
      for (const YAML::Node& b : boxes) {
        r.requireMap(b, "box");
        r.checkKeys(b, "box", {"size", "dx", "dy", "yaw", "texture"});
        StackBox box;
        r.get(b, "size", box.size);
        r.positive(b, "size", box.size);
        r.get(b, "dx", box.dx);
        r.get(b, "dy", box.dy);
        r.get(b, "yaw", box.yaw_deg);
        r.getTexture(b, "texture", box.texture);
        o.boxes.push_back(box);
      }
      if (!n["path"]) r.fail(n, "object '" + o.name + "': 'path' is required");
      o.path = r.path(n["path"], "object '" + o.name + "' path");
      readTimes(r, n, o.t_begin, o.t_end);
      s.objects.push_back(o);
    }
  }
  if (const YAML::Node list = root["people"]) {
    r.requireSeq(list, "people");
    for (const YAML::Node& n : list) {
      r.requireMap(n, "person");
      r.checkKeys(n, "person",
                  {"name", "height", "posture", "path", "pushes", "gesture", "shirt", "trousers",
                   "skin", "t_begin", "t_end"});
      Person p;
      r.get(n, "name", p.name);
      r.get(n, "height", p.height);
      if (!(p.height > 0.5 && p.height < 2.5))
        r.fail(n["height"], "person height must be in (0.5, 2.5) m");
      r.get(n, "posture", p.posture);
      r.oneOf(n, "posture", p.posture, postureNames());
      r.get(n, "pushes", p.pushes);
      if (!p.pushes.empty()) {
        const bool found = std::any_of(s.objects.begin(), s.objects.end(),
                                       [&](const PlanarObject& o) { return o.name == p.pushes; });
        if (!found)
          r.fail(n["pushes"],
                 "pushes: no object named '" + p.pushes + "' (objects come before people)");
      }
      if (n["path"]) {
        p.path = r.path(n["path"], "person '" + p.name + "' path");
      } else if (p.pushes.empty()) {
        r.fail(n,
               "person '" + p.name + "': 'path' is required unless the person 'pushes' an object");
      }
      r.get(n, "gesture", p.gesture);
      r.getTexture(n, "shirt", p.shirt);
      r.getTexture(n, "trousers", p.trousers);
      r.get(n, "skin", p.skin);
      if (!p.skin.empty() && !parseColour(p.skin))
        r.fail(n["skin"], "skin: '" + p.skin + "' is not #rrggbb");
      readTimes(r, n, p.t_begin, p.t_end);
      s.people.push_back(p);
    }
  }
  return s;
}

// ------------------------------------------------------------------------------ writing

std::string num(double x) { return fmt::format("{}", x); }

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string vec3(const core::Vec3& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

std::string texture(const TextureSpec& t) {
  std::string s = "{kind: " + t.kind;
  if (t.seed != 0) s += ", seed: " + std::to_string(t.seed);
  if (!t.colour.empty()) s += ", colour: " + quote(t.colour);
  if (!t.text.empty()) s += ", text: " + quote(t.text);
  if (t.density != 0.0) s += ", density: " + num(t.density);
  return s + "}";
}

void writePath(std::ostringstream& o, const std::vector<Waypoint>& path,
               const std::string& indent) {
  o << indent << "path:\n";
  for (const Waypoint& w : path) {
    o << indent << "  - {t: " << num(w.t) << ", x: " << num(w.x) << ", y: " << num(w.y)
      << ", yaw: " << num(w.yaw_deg);
    if (w.hold != 0.0) o << ", hold: " << num(w.hold);
    if (w.stop) o << ", stop: true";
    o << "}\n";
  }
}

void writeTimes(std::ostringstream& o, double t_begin, double t_end, const std::string& indent) {
  if (t_begin != 0.0) o << indent << "t_begin: " << num(t_begin) << "\n";
  if (std::isfinite(t_end)) o << indent << "t_end: " << num(t_end) << "\n";
}

const char* boolean(bool b) { return b ? "true" : "false"; }

}  // namespace

Scene parseSceneYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
  }
  const Reader reader(source);
  Scene s = readScene(root, reader);
  try {
    validateScene(s);
  } catch (const core::ParameterError& e) {
    throw InputError(source, e.what());
  }
  return s;
}

Scene loadSceneYaml(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open scene file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseSceneYaml(text.str(), path);
}

std::string sceneToYaml(const Scene& s) {
  std::ostringstream o;
  o << "# tessera synth scene (docs/synth.md); world frame z up, metres, degrees, seconds\n";
  o << "name: " << quote(s.name) << "\n";
  o << "description: " << quote(s.description) << "\n";
  o << "width: " << s.width << "\nheight: " << s.height << "\n";
  o << "fps: " << num(s.fps) << "\nduration: " << num(s.duration) << "\n";
  o << "seed: " << s.seed << "\n";
  if (s.intrinsics) {
    o << "intrinsics: {fx: " << num(s.intrinsics->fx) << ", fy: " << num(s.intrinsics->fy)
      << ", cx: " << num(s.intrinsics->cx) << ", cy: " << num(s.intrinsics->cy) << "}\n";
  } else {
    o << "intrinsics: " << s.intrinsics_preset << "\n";
  }
  const SensorOptions& q = s.sensor;
  o << "sensor:\n"
    << "  enabled: " << boolean(s.sensor_enabled) << "\n"
    << "  axial_noise: " << boolean(q.axial_noise) << "\n"
    << "  axial_a: " << num(q.axial_a) << "\n  axial_b: " << num(q.axial_b) << "\n"
    << "  axial_z0: " << num(q.axial_z0) << "\n"
    << "  lateral_noise: " << boolean(q.lateral_noise) << "\n"
    << "  lateral_sigma_px: " << num(q.lateral_sigma_px) << "\n"
    << "  quantisation: " << boolean(q.quantisation) << "\n"
    << "  baseline_m: " << num(q.baseline_m) << "\n  subpixel_steps: " << num(q.subpixel_steps)
    << "\n"
    << "  range_limits: " << boolean(q.range_limits) << "\n"
    << "  min_depth: " << num(q.min_depth) << "\n  max_depth: " << num(q.max_depth) << "\n"
    << "  grazing_dropout: " << boolean(q.grazing_dropout) << "\n"
    << "  grazing_start_deg: " << num(q.grazing_start_deg) << "\n"
    << "  grazing_full_deg: " << num(q.grazing_full_deg) << "\n"
    << "  shadows: " << boolean(q.shadows) << "\n  edge_jump_rel: " << num(q.edge_jump_rel) << "\n"
    << "  colour_noise: " << boolean(q.colour_noise) << "\n  colour_sigma: " << num(q.colour_sigma)
    << "\n"
    << "  exposure_drift: " << boolean(q.exposure_drift) << "\n"
    << "  exposure_step: " << num(q.exposure_step)
    << "\n  exposure_range: " << num(q.exposure_range) << "\n";
  o << "prior_drift: " << num(s.prior_drift) << "\n";
  o << "room:\n  size: " << vec3(s.room.size) << "\n  floor: " << texture(s.room.floor)
    << "\n  ceiling: " << texture(s.room.ceiling) << "\n  walls:\n"
    << "    east: " << texture(s.room.wall_east) << "\n    west: " << texture(s.room.wall_west)
    << "\n    north: " << texture(s.room.wall_north)
    << "\n    south: " << texture(s.room.wall_south) << "\n";
  o << "camera:\n  height: " << num(s.camera.height) << "\n  tilt: " << num(s.camera.tilt_deg)
    << "\n";
  writePath(o, s.camera.path, "  ");
  if (!s.furniture.empty()) o << "furniture:\n";
  for (const FurnitureBox& f : s.furniture) {
    o << "  - {name: " << quote(f.name) << ", size: " << vec3(f.size)
      << ", position: " << vec3(f.position) << ", yaw: " << num(f.yaw_deg)
      << ", texture: " << texture(f.texture) << "}\n";
  }
  if (!s.posters.empty()) o << "posters:\n";
  for (const Poster& p : s.posters) {
    o << "  - {name: " << quote(p.name) << ", wall: " << p.wall << ", offset: " << num(p.offset)
      << ", z: " << num(p.z) << ", width: " << num(p.width) << ", height: " << num(p.height)
      << ", texture: " << texture(p.texture) << "}\n";
  }
  if (!s.objects.empty()) o << "objects:\n";
  for (const PlanarObject& ob : s.objects) {
    o << "  - name: " << quote(ob.name) << "\n";
    writeTimes(o, ob.t_begin, ob.t_end, "    ");
    o << "    boxes:\n";
    for (const StackBox& b : ob.boxes) {
      o << "      - {size: " << vec3(b.size);
      if (b.dx != 0.0) o << ", dx: " << num(b.dx);
      if (b.dy != 0.0) o << ", dy: " << num(b.dy);
      if (b.yaw_deg != 0.0) o << ", yaw: " << num(b.yaw_deg);
      o << ", texture: " << texture(b.texture) << "}\n";
    }
    writePath(o, ob.path, "    ");
  }
  if (!s.people.empty()) o << "people:\n";
  for (const Person& p : s.people) {
    o << "  - name: " << quote(p.name) << "\n    height: " << num(p.height)
      << "\n    posture: " << p.posture << "\n    gesture: " << num(p.gesture)
      << "\n    shirt: " << texture(p.shirt) << "\n    trousers: " << texture(p.trousers) << "\n";
    if (!p.skin.empty()) o << "    skin: " << quote(p.skin) << "\n";
    writeTimes(o, p.t_begin, p.t_end, "    ");
    if (!p.pushes.empty()) o << "    pushes: " << quote(p.pushes) << "\n";
    if (!p.path.empty()) writePath(o, p.path, "    ");
  }
  return o.str();
}

void saveSceneYaml(const std::string& path, const Scene& scene) {
  core::writeFileAtomically(path, sceneToYaml(scene));
}

}  // namespace tessera::synth
