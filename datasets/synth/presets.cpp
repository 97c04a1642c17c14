#include "datasets/synth/presets.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "slam/core/error.h"

namespace tessera::synth {

namespace {

using core::Vec3;

// ------------------------------------------------------------------ path helpers

/// (t, x, y, hold) stops of a walker or pushed object.
struct Stop {
  double t, x, y, hold = 0.0;
};

/// `angle` (deg) plus the multiple of 360 that brings it closest to `reference`.
double unwrapNear(double angle, double reference) {
  while (angle - reference > 180.0) angle -= 360.0;
  while (angle - reference < -180.0) angle += 360.0;
  return angle;
}

/// Waypoints whose yaw is the direction of travel, so bodies face where they go: at a
/// pass-through stop the mean of the incoming and outgoing directions, and at a stop with a
/// hold the body arrives facing the incoming direction and turns on the spot during the hold.
std::vector<Waypoint> facing(const std::vector<Stop>& stops, double initial_yaw_deg) {
  auto direction = [&](std::size_t a, std::size_t b, double fallback) {
    const double dx = stops[b].x - stops[a].x, dy = stops[b].y - stops[a].y;
    if (std::hypot(dx, dy) < 1e-6) return fallback;
    return unwrapNear(std::atan2(dy, dx) * 180.0 / M_PI, fallback);
  };
  std::vector<Waypoint> out;
  double yaw = initial_yaw_deg;
  for (std::size_t i = 0; i < stops.size(); ++i) {
    const Stop& s = stops[i];
    const double in =
        i > 0 ? direction(i - 1, i, yaw) : (i + 1 < stops.size() ? direction(i, i + 1, yaw) : yaw);
    const double out_dir = i + 1 < stops.size() ? direction(i, i + 1, in) : in;
    if (s.hold > 0.0) {
      out.push_back({s.t, s.x, s.y, in, 0.0, true});
      out.push_back({s.t + s.hold, s.x, s.y, unwrapNear(out_dir, in), 0.0, true});
      yaw = out.back().yaw_deg;
    } else {
      yaw = 0.5 * (in + unwrapNear(out_dir, in));
      out.push_back({s.t, s.x, s.y, yaw, 0.0, false});
    }
  }
  return out;
}

/// Waypoints with a fixed heading (robot bases and stacks moved sideways).
std::vector<Waypoint> fixed(const std::vector<Stop>& stops, double yaw_deg) {
  std::vector<Waypoint> out;
  for (const Stop& s : stops) out.push_back({s.t, s.x, s.y, yaw_deg, s.hold, false});
  return out;
}

/// A straight move from a to b during [t0, t1] with evenly spaced pass-through waypoints, so
/// the speed is nearly constant (a lone Hermite segment peaks at 1.5x its mean speed).
void appendLine(std::vector<Stop>& out, double t0, double t1, double x0, double y0, double x1,
                double y1, int pieces) {
  for (int k = out.empty() ? 0 : 1; k <= pieces; ++k) {
    const double s = static_cast<double>(k) / pieces;
    out.push_back({t0 + s * (t1 - t0), x0 + s * (x1 - x0), y0 + s * (y1 - y0)});
  }
}

// ------------------------------------------------------------------ scene pieces

TextureSpec tex(const std::string& kind, const std::string& colour = "",
                const std::string& text = "") {
  TextureSpec t;
  t.kind = kind;
  t.colour = colour;
  t.text = text;
  return t;
}

/// A piece of furniture standing against a wall (yaw 0: size.x along x).
FurnitureBox box(const std::string& name, Vec3 size, double x, double y, double z,
                 const TextureSpec& t, double yaw = 0.0) {
  return FurnitureBox{name, size, Vec3(x, y, z), yaw, t};
}

/// A static pile: a pallet with two boxes side by side and one on top, at (x, y), long side
/// along x when yaw = 0.
void addPile(Scene& s, const std::string& name, double x, double y, double yaw_deg) {
  const double c = std::cos(yaw_deg * M_PI / 180.0), sn = std::sin(yaw_deg * M_PI / 180.0);
  auto at = [&](double lx, double ly) {
    return std::array<double, 2>{x + c * lx - sn * ly, y + sn * lx + c * ly};
  };
  s.furniture.push_back(
      box(name + "-pallet", {1.2, 0.6, 0.14}, x, y, 0.0, tex("wood", "#5a7fa6"), yaw_deg));
  const auto l = at(-0.3, 0.0), r = at(0.3, 0.0), top = at(-0.05, 0.02);
  s.furniture.push_back(
      box(name + "-a", {0.58, 0.55, 0.5}, l[0], l[1], 0.14, tex("cardboard"), yaw_deg));
  s.furniture.push_back(
      box(name + "-b", {0.58, 0.5, 0.42}, r[0], r[1], 0.14, tex("cardboard"), yaw_deg + 2));
  s.furniture.push_back(
      box(name + "-c", {0.6, 0.45, 0.4}, top[0], top[1], 0.64, tex("cardboard"), yaw_deg - 3));
}

/// The warehouse hall of the paper-like presets: 12 x 9 x 3.2 m, block walls, concrete floor
/// with painted lanes, cabinets, shelves, tables and static box piles along the walls (none
/// deeper than 0.6 m into the room except the piles in the corners), posters and signs.
Scene warehouse(const std::string& name, const std::string& description, std::uint64_t seed,
                double duration) {
  Scene s;
  s.name = name;
  s.description = description;
  s.seed = seed;
  s.duration = duration;
  s.room.size = Vec3(12.0, 9.0, 3.2);
  s.room.floor = tex("concrete");
  s.room.ceiling = tex("ceiling");
  s.room.wall_east = tex("blocks");
  s.room.wall_west = tex("blocks");
  s.room.wall_north = tex("blocks", "#c8d2d7");
  s.room.wall_south = tex("blocks", "#d7cfc4");
  // North wall (y = 4.5).
  s.furniture.push_back(box("cabinet-n1", {1.0, 0.5, 1.9}, -4.8, 4.23, 0, tex("metal")));
  s.furniture.push_back(box("cabinet-n2", {1.0, 0.5, 1.9}, -3.75, 4.23, 0, tex("metal")));
  s.furniture.push_back(box("shelf-n", {1.8, 0.45, 2.1}, -1.6, 4.25, 0, tex("wood")));
  s.furniture.push_back(box("table-n", {1.6, 0.6, 0.75}, 1.0, 4.18, 0, tex("wood", "#6d8fb0")));
  s.furniture.push_back(box("parcel-n", {0.4, 0.3, 0.25}, 0.7, 4.2, 0.75, tex("cardboard")));
  addPile(s, "pile-ne", 4.2, 4.15, 0);
  // East wall (x = 6), seen by robots driving +x.
  s.furniture.push_back(box("cabinet-e", {0.5, 1.2, 1.9}, 5.73, -2.8, 0, tex("metal")));
  addPile(s, "pile-e", 5.65, -0.9, 90);
  s.furniture.push_back(box("shelf-e", {0.45, 1.8, 2.2}, 5.75, 1.4, 0, tex("wood")));
  s.furniture.push_back(box("locker-e", {0.5, 0.8, 1.8}, 5.73, 3.2, 0, tex("metal", "#4f6f9a")));
  // South wall (y = -4.5).
  s.furniture.push_back(box("table-s", {1.6, 0.6, 0.75}, -3.0, -4.18, 0, tex("wood")));
  s.furniture.push_back(box("parcel-s", {0.5, 0.35, 0.3}, -3.3, -4.2, 0.75, tex("cardboard")));
  s.furniture.push_back(box("cabinet-s", {1.0, 0.5, 1.9}, 0.0, -4.23, 0, tex("metal")));
  addPile(s, "pile-s", 2.8, -4.15, 0);
  s.furniture.push_back(box("cabinet-s2", {1.0, 0.5, 1.4}, 4.6, -4.23, 0, tex("metal", "#7a8a5a")));
  // West wall (x = -6).
  s.furniture.push_back(box("cabinet-w", {0.5, 1.2, 1.9}, -5.73, 2.4, 0, tex("metal")));
  addPile(s, "pile-w", -5.65, -1.6, 90);
  s.furniture.push_back(box("shelf-w", {0.45, 1.6, 2.1}, -5.75, -3.4, 0, tex("wood")));
  // Posters and signs.
  const std::array<std::tuple<const char*, double, double, double, double>, 12> posters{{
      {"north", -2.6, 1.7, 0.6, 0.8},
      {"north", 0.2, 1.8, 0.9, 0.6},
      {"north", 2.6, 1.6, 0.6, 0.85},
      {"east", -3.6, 1.6, 0.7, 0.9},
      {"east", -0.2, 1.9, 1.0, 0.7},
      {"east", 2.6, 1.5, 0.6, 0.8},
      {"south", 2.2, 1.7, 0.8, 0.6},
      {"south", -1.0, 1.6, 0.6, 0.8},
      {"south", -4.0, 1.8, 0.7, 0.5},
      {"west", -0.4, 1.7, 0.9, 0.7},
      {"west", 1.6, 1.6, 0.6, 0.8},
      {"west", -3.2, 2.3, 0.6, 0.5},
  }};
  int k = 0;
  for (const auto& [wall, offset, z, w, h] : posters) {
    s.posters.push_back(
        Poster{"poster-" + std::to_string(k++), wall, offset, z, w, h, tex("poster")});
  }
  return s;
}

/// The taller stack: 1.2 m wide (across its heading), 0.8 m deep, 1.6 m tall.
PlanarObject tallStack(const std::string& name) {
  PlanarObject o;
  o.name = name;
  o.boxes = {StackBox{{0.8, 1.2, 0.6}, 0, 0, 0, tex("cardboard")},
             StackBox{{0.78, 1.12, 0.5}, 0.01, -0.02, 1.5, tex("cardboard", "", "TESSERA")},
             StackBox{{0.7, 1.0, 0.5}, -0.02, 0.03, -2.5, tex("cardboard")}};
  return o;
}

/// The shorter stack: 1.0 m wide, 0.7 m deep, 1.1 m tall.
PlanarObject shortStack(const std::string& name) {
  PlanarObject o;
  o.name = name;
  o.boxes = {StackBox{{0.7, 1.0, 0.6}, 0, 0, 0, tex("cardboard")},
             StackBox{{0.62, 0.9, 0.5}, 0.02, 0.02, -2.0, tex("cardboard", "", "ORION")}};
  return o;
}

Person person(const std::string& name, double height, const std::string& shirt,
              const std::string& trousers) {
  Person p;
  p.name = name;
  p.height = height;
  p.shirt = tex("fabric", shirt);
  p.trousers = tex("fabric", trousers);
  return p;
}

Person pusher(const std::string& name, const std::string& object, const std::string& shirt) {
  Person p = person(name, 1.76, shirt, "#2a3142");
  p.pushes = object;
  return p;
}

std::vector<Waypoint> robot(const std::vector<Stop>& stops, double yaw_deg) {
  return fixed(stops, yaw_deg);
}

// ------------------------------------------------------------------ the presets

Scene pushClear() {
  Scene s = warehouse("push-clear",
                      "seq1-like: a person pushes the taller stack out of the robot's way while "
                      "the other stack drives ahead; the robot waits, then passes",
                      101, 23.0);
  s.camera.path = robot({{0, -5.0, 0}, {5, -3.4, 0, 4}, {14.5, -1.2, 0}, {22, 1.0, 0}}, 0);
  PlanarObject tall = tallStack("tall");
  tall.path = fixed({{0, -1.6, 0.0, 4.5}, {11, -1.6, 2.7}}, 90);
  PlanarObject low = shortStack("short");
  low.path = facing({{0, 0.4, -1.4, 3}, {14, 4.4, -1.4}}, 0);
  s.objects = {tall, low};
  s.people = {pusher("pusher", "tall", "#b03a2e")};
  return s;
}

Scene overtake() {
  Scene s = warehouse("overtake",
                      "seq5-like: the robot overtakes two stacks moving ahead of it in the same "
                      "direction, one pushed by a person, one by a hidden robot",
                      105, 24.0);
  std::vector<Stop> cam;
  appendLine(cam, 2, 23, -5.0, 0, 3.4, 0, 6);
  s.camera.path = robot(cam, 0);
  std::vector<Stop> a, b;
  appendLine(a, 1, 22, -3.2, 1.25, 2.6, 1.25, 4);
  appendLine(b, 0, 21, -2.6, -1.25, 3.4, -1.25, 4);
  PlanarObject tall = tallStack("tall");
  tall.path = facing(a, 0);
  PlanarObject low = shortStack("short");
  low.path = facing(b, 0);
  s.objects = {tall, low};
  s.people = {pusher("pusher", "tall", "#2e6db0")};
  return s;
}

Scene towardEachOther() {
  Scene s = warehouse("toward-each-other",
                      "two stacks move toward each other across the view at different depths, "
                      "pass and continue, while the robot creeps forward",
                      103, 16.0);
  s.camera.path = robot({{0, -3.3, 0, 1}, {15, -2.1, 0.2}}, 0);
  PlanarObject tall = tallStack("tall");
  tall.path = fixed({{0, -0.5, 2.6, 4}, {15.5, -0.5, -2.4}}, -90);
  PlanarObject low = shortStack("short");
  low.path = fixed({{0, 1.3, -3.0, 1.5}, {13, 1.3, 3.0}}, 90);
  s.objects = {tall, low};
  s.people = {pusher("pusher", "tall", "#3e8e41")};
  return s;
}

Scene transfer() {
  Scene s = warehouse("transfer",
                      "a person pushes the taller stack right across the view close to the "
                      "robot; the other stack crosses farther back the other way",
                      104, 16.0);
  s.camera.path = robot({{0, -3.6, -0.3, 1}, {15, -2.6, 0.3}}, 5);
  PlanarObject tall = tallStack("tall");
  tall.path = fixed({{0, -1.2, 2.6, 1}, {12, -1.2, -2.6}}, -90);
  PlanarObject low = shortStack("short");
  low.path = fixed({{0, 1.8, -3.0, 2.5}, {14, 1.8, 3.0}}, 90);
  s.objects = {tall, low};
  s.people = {pusher("pusher", "tall", "#c48a1c")};
  return s;
}

Scene stopRestart() {
  Scene s = warehouse("stop-restart",
                      "the robot follows the pushed stack, which stops for 4 s and restarts, "
                      "while the other stack passes across",
                      106, 22.0);
  std::vector<Stop> cam;
  appendLine(cam, 1, 10, -5.0, -0.2, -2.2, -0.2, 2);
  cam.back().hold = 3.0;
  appendLine(cam, 13, 21.5, -2.2, -0.2, 0.9, -0.2, 3);
  s.camera.path = robot(cam, 0);
  PlanarObject tall = tallStack("tall");
  tall.path = facing({{0, -1.8, 0.2, 1}, {7, -0.4, 0.2, 4}, {18, 3.6, 0.2}}, 0);
  PlanarObject low = shortStack("short");
  low.path = fixed({{0, 4.0, 3.0, 4}, {13, 4.0, -3.0}}, -90);
  s.objects = {tall, low};
  s.people = {pusher("pusher", "tall", "#6a3d9a")};
  return s;
}

Scene passBehind() {
  Scene s = warehouse("pass-behind",
                      "the shorter stack passes behind the taller one, which a person pushes "
                      "slowly toward the robot's side; the robot moves sideways",
                      107, 18.0);
  s.camera.path = robot({{0, -2.7, 1.0, 1}, {17, -2.4, -1.0}}, 0);
  PlanarObject tall = tallStack("tall");
  tall.path = fixed({{0, -0.8, 1.4, 2}, {16, -0.8, -0.8}}, -90);
  PlanarObject low = shortStack("short");
  low.path = fixed({{0, 1.6, -3.0, 2}, {15, 1.6, 3.0}}, 90);
  s.objects = {tall, low};
  s.people = {pusher("pusher", "tall", "#1f7a7a")};
  return s;
}

Scene robotTurn() {
  Scene s = warehouse("robot-turn",
                      "the robot turns by 110 degrees on an arc while a pushed stack and a "
                      "driven stack move through the hall",
                      108, 20.0);
  s.camera.path = {{0, -3.5, -2.0, 0, 1, false},
                   {7, -1.6, -1.6, 30, 0, false},
                   {13, -0.4, -0.2, 80, 0, false},
                   {19, -0.2, 1.0, 110, 0, false}};
  PlanarObject tall = tallStack("tall");
  tall.path = facing({{0, -0.8, 2.6, 1}, {18, 3.6, 2.0}}, 0);
  PlanarObject low = shortStack("short");
  low.path = facing({{0, 1.2, -2.8, 1}, {8, 1.6, -0.2}, {18, 1.0, 2.0}}, 90);
  low.t_end = 19.0;
  s.objects = {tall, low};
  s.people = {pusher("pusher", "tall", "#a83279")};
  return s;
}

Scene longLoop() {
  Scene s = warehouse("long-loop",
                      "80 s loop around the hall, back to the start (loop closure); a person "
                      "pushes the taller stack to and fro and turns it, the other stack shuttles, "
                      "a second person walks by",
                      109, 80.0);
  // Rectangle, counter-clockwise at ~0.4 m/s, turning in place at the corners (36 deg/s).
  std::vector<Stop> loop;
  const double xs[5] = {-4.0, 4.1, 4.1, -4.0, -4.0}, ys[5] = {-2.6, -2.6, 2.4, 2.4, -2.6};
  const double yaws[4] = {0, 90, 180, 270};
  double t = 1.0;
  for (int side = 0; side < 4; ++side) {
    const double len = std::hypot(xs[side + 1] - xs[side], ys[side + 1] - ys[side]);
    const double t1 = t + len / 0.4;
    std::vector<Stop> line;
    appendLine(line, t, t1, xs[side], ys[side], xs[side + 1], ys[side + 1], 4);
    for (std::size_t k = 0; k < line.size(); ++k) {
      // Omnidirectional base: drive along the side, look 50 deg inwards at the middle.
      s.camera.path.push_back(
          {line[k].t, line[k].x, line[k].y, yaws[side] + 50.0, 0, k == 0 || k + 1 == line.size()});
    }
    t = t1 + 2.5;  // the turn
  }
  s.camera.path.push_back({t, xs[4], ys[4], 410, 0, true});
  PlanarObject tall = tallStack("tall");
  tall.path = {{0, -2.2, 0, 0, 2, false},    {16, 1.2, 0, 0, 1, false},
               {20, 1.2, 0, 180, 2, false},  {38, -2.2, 0, 180, 1, false},
               {42, -2.2, 0, 360, 2, false}, {58, 1.2, 0, 360, 1, false},
               {62, 1.2, 0, 540, 2, false},  {79, -1.0, 0, 540, 0, false}};
  PlanarObject low = shortStack("short");
  low.path = fixed({{0, 3.1, -1.0, 5},
                    {16, 3.1, 1.0, 8},
                    {34, 3.1, -1.0, 8},
                    {52, 3.1, 1.0, 8},
                    {70, 3.1, -1.0}},
                   90);
  s.objects = {tall, low};
  Person walker = person("walker", 1.7, "#d0d0c0", "#3a3a3a");
  std::vector<Stop> w;
  appendLine(w, 4, 11, 3.0, 3.3, -3.0, 3.3, 4);
  w.back().hold = 8;
  appendLine(w, 19, 26, -3.0, 3.3, 3.0, 3.3, 4);
  w.back().hold = 20;
  appendLine(w, 46, 53, 3.0, 3.3, -3.0, 3.3, 4);
  walker.path = facing(w, 180);
  s.people = {pusher("pusher", "tall", "#b03a2e"), walker};
  return s;
}

/// The office of the TUM-like presets: 6 x 5 x 2.8 m, plaster walls, carpet, a desk with two
/// chairs behind it, cabinets and shelves, posters and a whiteboard.
Scene office(const std::string& name, const std::string& description, std::uint64_t seed,
             double duration) {
  Scene s;
  s.name = name;
  s.description = description;
  s.seed = seed;
  s.duration = duration;
  s.room.size = Vec3(6.0, 5.0, 2.8);
  s.room.floor = tex("carpet");
  s.room.ceiling = tex("ceiling");
  s.room.wall_east = tex("plaster");
  s.room.wall_west = tex("plaster");
  s.room.wall_north = tex("plaster", "#cfd9e0");
  s.room.wall_south = tex("plaster");
  s.camera.height = 1.25;
  s.camera.tilt_deg = 12.0;
  s.furniture.push_back(box("desk", {0.8, 1.8, 0.74}, 0.7, 0.0, 0, tex("wood", "#5f86ad")));
  s.furniture.push_back(
      box("binder", {0.3, 0.25, 0.3}, 0.55, 0.55, 0.74, tex("cardboard", "#3050b0")));
  s.furniture.push_back(box("parcel", {0.35, 0.3, 0.2}, 0.6, -0.6, 0.74, tex("cardboard")));
  s.furniture.push_back(box("cabinet-e", {0.45, 1.2, 1.1}, 2.75, -1.5, 0, tex("metal", "#9aa3a8")));
  s.furniture.push_back(box("shelf-e", {0.4, 1.4, 2.0}, 2.78, 1.3, 0, tex("wood")));
  s.furniture.push_back(box("cabinet-n", {1.2, 0.45, 1.2}, -1.4, 2.25, 0, tex("metal")));
  s.furniture.push_back(box("cabinet-s", {1.0, 0.45, 0.9}, 1.2, -2.25, 0, tex("metal", "#6a7f9a")));
  s.furniture.push_back(box("plant-box", {0.4, 0.4, 0.5}, -2.6, -2.1, 0, tex("wood", "#3a6a4a")));
  s.posters.push_back(
      Poster{"whiteboard", "east", 0.1, 1.5, 1.4, 0.9, tex("poster", "#f0f0f0", "MEETING")});
  s.posters.push_back(Poster{"poster-e", "east", -1.6, 1.7, 0.5, 0.7, tex("poster")});
  s.posters.push_back(Poster{"poster-n1", "north", 0.3, 1.6, 0.7, 0.9, tex("poster")});
  s.posters.push_back(Poster{"poster-n2", "north", 1.6, 1.7, 0.6, 0.5, tex("poster")});
  s.posters.push_back(Poster{"poster-s", "south", 0.2, 1.6, 0.8, 0.6, tex("poster")});
  s.posters.push_back(Poster{"poster-w", "west", 0.0, 1.6, 0.7, 0.9, tex("poster")});
  return s;
}

/// The TUM xyz motion: slow translations along the view axes with a little yaw (~0.15 m/s).
std::vector<Waypoint> xyzCamera(double duration) {
  std::vector<Waypoint> w;
  const double dx[] = {0.0, 0.25, 0.0, -0.2, 0.1, 0.0};
  const double dy[] = {0.0, 0.0, 0.35, 0.0, -0.35, 0.0};
  const double yaw[] = {0.0, 2.0, 8.0, 0.0, -8.0, 0.0};
  const int n = static_cast<int>(duration / 4.0);
  for (int i = 0; i <= n; ++i) {
    const int k = i % 6;
    w.push_back({i * duration / n, -1.6 + dx[k], dy[k], yaw[k], 0, false});
  }
  return w;
}

Scene sitting() {
  Scene s =
      office("sitting",
             "TUM fr3 sitting_xyz-like: two people sit in front of a desk gesturing and turning, "
             "the camera moves slowly along x, y and yaw in a static planar office",
             110, 24.0);
  s.camera.path = xyzCamera(s.duration);
  for (int i = 0; i < 2; ++i) {
    const double y = i == 0 ? 0.55 : -0.55;
    Person p = person(i == 0 ? "left" : "right", i == 0 ? 1.78 : 1.66,
                      i == 0 ? "#7a2e2e" : "#2e4a7a", i == 0 ? "#303030" : "#45506a");
    p.posture = "sit";
    p.gesture = i == 0 ? 1.0 : 0.8;
    // Seated in front of the desk, turned towards the camera, swivelling now and then.
    const double base = 180.0, x = -0.1;
    p.path = {{0, x, y, base + (i == 0 ? -8 : 8), 3, false},
              {7, x, y, base + (i == 0 ? 15 : -12), 2, false},
              {14, x, y, base + (i == 0 ? -20 : 25), 3, false},
              {22, x, y, base, 0, false}};
    s.people.push_back(p);
    const std::string side = i == 0 ? "l" : "r";
    const double seat = 0.255 * p.height;  // where PersonModel's pelvis rests
    s.furniture.push_back(
        box("seat-" + side, {0.45, 0.45, seat}, x - 0.12, y, 0, tex("fabric", "#202428")));
    s.furniture.push_back(
        box("back-" + side, {0.06, 0.45, 0.5}, x + 0.2, y, seat, tex("fabric", "#202428")));
  }
  return s;
}

Scene walking() {
  Scene s = office(
      "walking",
      "TUM fr3 walking_xyz-like: two people walk to and fro across the view and past the desk "
      "in front of a slowly moving camera in a static planar office",
      111, 24.0);
  s.camera.path = xyzCamera(s.duration);
  Person a = person("walker-a", 1.8, "#8c2d19", "#1f2a44");
  a.path = facing({{0, -0.45, -1.8, 1},
                   {5, -0.45, 1.8, 1.5},
                   {11.5, -0.45, -1.8, 1},
                   {17.5, -0.45, 1.8, 1},
                   {23, -0.45, -0.6}},
                  90);
  Person b = person("walker-b", 1.68, "#e0c040", "#404040");
  b.path = facing({{0, 2.2, 1.3, 6}, {11, -0.7, 1.3, 1}, {15.5, 2.2, 1.3, 2}, {22, 0.9, 1.3}}, 180);
  s.people = {a, b};
  return s;
}

Scene staticControl() {
  Scene s = warehouse("static",
                      "fully static control: the robot drives and turns through the warehouse, "
                      "nothing moves (dynamic share 0)",
                      112, 20.0);
  s.duration = 24.0;
  s.camera.path = {{0, -4.8, -0.5, 0, 1, false},
                   {11, -1.2, -0.5, 10, 0, false},
                   {17, 1.0, 0.4, 45, 0, false},
                   {23, 1.7, 1.6, 80, 0, false}};
  return s;
}

struct Entry {
  PresetInfo info;
  Scene (*make)();
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> e = [] {
    std::vector<Entry> list;
    for (Scene (*f)() : {pushClear, overtake, towardEachOther, transfer, stopRestart, passBehind,
                         robotTurn, longLoop, sitting, walking, staticControl}) {
      const Scene s = f();
      list.push_back({{s.name, s.description}, f});
    }
    return list;
  }();
  return e;
}

}  // namespace

const std::vector<PresetInfo>& presetList() {
  static const std::vector<PresetInfo> list = [] {
    std::vector<PresetInfo> l;
    for (const Entry& e : entries()) l.push_back(e.info);
    return l;
  }();
  return list;
}

Scene makePreset(const std::string& name) {
  for (const Entry& e : entries()) {
    if (e.info.name == name) return e.make();
  }
  std::string names;
  for (const Entry& e : entries()) names += (names.empty() ? "" : ", ") + e.info.name;
  throw core::ParameterError("unknown preset '" + name + "' (presets: " + names + ")");
}

}  // namespace tessera::synth
