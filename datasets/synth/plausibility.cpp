#include "datasets/synth/plausibility.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "datasets/synth/scene_geometry.h"
#include "datasets/synth/waypoint_path.h"

namespace tessera::synth {

namespace {

using Vec2 = Eigen::Vector2d;

/// An oriented rectangle on the floor.
struct Rect {
  Vec2 c;
  Vec2 half;
  double yaw;
  std::array<Vec2, 4> corners() const {
    const Vec2 ax(std::cos(yaw), std::sin(yaw)), ay(-std::sin(yaw), std::cos(yaw));
    return {c + half.x() * ax + half.y() * ay, c - half.x() * ax + half.y() * ay,
            c - half.x() * ax - half.y() * ay, c + half.x() * ax - half.y() * ay};
  }
};

/// Separating axis test of two rectangles (touching counts as overlapping only beyond 1 mm).
bool overlaps(const Rect& a, const Rect& b) {
  const auto ca = a.corners(), cb = b.corners();
  for (const Rect* r : {&a, &b}) {
    for (const double ang : {r->yaw, r->yaw + M_PI / 2}) {
      const Vec2 axis(std::cos(ang), std::sin(ang));
      double amin = 1e18, amax = -1e18, bmin = 1e18, bmax = -1e18;
      for (const Vec2& p : ca)
        amin = std::min(amin, p.dot(axis)), amax = std::max(amax, p.dot(axis));
      for (const Vec2& p : cb)
        bmin = std::min(bmin, p.dot(axis)), bmax = std::max(bmax, p.dot(axis));
      if (amax < bmin + 1e-3 || bmax < amin + 1e-3) return false;
    }
  }
  return true;
}

/// Distance from a point to a rectangle (0 inside).
double distance(const Rect& r, const Vec2& p) {
  const Vec2 d = p - r.c;
  const Vec2 local(d.x() * std::cos(r.yaw) + d.y() * std::sin(r.yaw),
                   -d.x() * std::sin(r.yaw) + d.y() * std::cos(r.yaw));
  const Vec2 q = (local.cwiseAbs() - r.half).cwiseMax(0.0);
  return q.norm();
}

struct Body {
  std::string what;
  bool circle = false;
  Rect rect{};
  Vec2 centre{};
  double radius = 0.0;
};

bool collide(const Body& a, const Body& b) {
  if (a.circle && b.circle) return (a.centre - b.centre).norm() < a.radius + b.radius - 1e-3;
  if (a.circle) return distance(b.rect, a.centre) < a.radius - 1e-3;
  if (b.circle) return distance(a.rect, b.centre) < b.radius - 1e-3;
  return overlaps(a.rect, b.rect);
}

/// Outside the room's inner area (by more than 1 mm).
bool outside(const Body& b, const core::Vec3& room) {
  const double hx = room.x() / 2, hy = room.y() / 2;
  if (b.circle) {
    return std::abs(b.centre.x()) + b.radius > hx + 1e-3 ||
           std::abs(b.centre.y()) + b.radius > hy + 1e-3;
  }
  for (const Vec2& p : b.rect.corners()) {
    if (std::abs(p.x()) > hx + 1e-3 || std::abs(p.y()) > hy + 1e-3) return true;
  }
  return false;
}

Rect stackRect(const PlanarObject& o, const PlanarPose& p) {
  const StackBounds b = stackBounds(o);
  const Vec2 local_c(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()));
  const Vec2 c(p.x + std::cos(p.yaw) * local_c.x() - std::sin(p.yaw) * local_c.y(),
               p.y + std::sin(p.yaw) * local_c.x() + std::cos(p.yaw) * local_c.y());
  return Rect{c, Vec2(0.5 * (b.max.x() - b.min.x()), 0.5 * (b.max.y() - b.min.y())), p.yaw};
}

}  // namespace

std::vector<std::string> checkPlausibility(const Scene& scene, const PlausibilityOptions& opt) {
  std::vector<std::string> problems;
  std::set<std::string> reported;
  auto report = [&](double t, const std::string& key, const std::string& what) {
    if (reported.insert(key).second) problems.push_back(fmt::format("t = {:.1f} s: {}", t, what));
  };
  std::vector<Body> furniture;
  for (const FurnitureBox& f : scene.furniture) {
    if (f.position.z() > 0.3) continue;  // on a table or a pile: its support is checked instead
    furniture.push_back({"furniture '" + f.name + "'", false,
                         Rect{Vec2(f.position.x(), f.position.y()),
                              Vec2(f.size.x() / 2, f.size.y() / 2), f.yaw_deg * M_PI / 180.0}});
  }
  std::vector<WaypointPath> object_paths;
  for (const PlanarObject& o : scene.objects) object_paths.emplace_back(o.path);
  std::vector<WaypointPath> person_paths;
  std::vector<int> pushes;
  for (const Person& p : scene.people) {
    person_paths.push_back(p.path.empty() ? WaypointPath() : WaypointPath(p.path));
    int k = -1;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      if (scene.objects[i].name == p.pushes) k = static_cast<int>(i);
    }
    pushes.push_back(k);
  }
  const WaypointPath camera(scene.camera.path);
  auto person_at = [&](std::size_t k, double t) {
    if (pushes[k] < 0) return person_paths[k].at(t);
    const PlanarObject& o = scene.objects[static_cast<std::size_t>(pushes[k])];
    const PlanarPose p = object_paths[static_cast<std::size_t>(pushes[k])].at(t);
    const double back = pusherSetback(o, scene.people[k].height);
    return PlanarPose{p.x - back * std::cos(p.yaw), p.y - back * std::sin(p.yaw), p.yaw};
  };
  auto exists = [&](double t, double b, double e) { return t >= b && t <= e; };

  for (double t = 0.0; t <= scene.duration + 1e-9; t += opt.dt) {
    std::vector<Body> objects, people;
    std::vector<int> object_index, person_index;
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
      const PlanarObject& o = scene.objects[k];
      if (!exists(t, o.t_begin, o.t_end)) continue;
      objects.push_back({"object '" + o.name + "'", false, stackRect(o, object_paths[k].at(t))});
      object_index.push_back(static_cast<int>(k));
      const PlanarPose v = object_paths[k].velocity(t);
      if (std::hypot(v.x, v.y) > opt.object_max_speed) {
        report(t, "speed" + o.name,
               fmt::format("object '{}' moves at {:.2f} m/s (limit {:.2f})", o.name,
                           std::hypot(v.x, v.y), opt.object_max_speed));
      }
    }
    for (std::size_t k = 0; k < scene.people.size(); ++k) {
      const Person& p = scene.people[k];
      double b = p.t_begin, e = p.t_end;
      if (pushes[k] >= 0) {
        b = scene.objects[static_cast<std::size_t>(pushes[k])].t_begin;
        e = scene.objects[static_cast<std::size_t>(pushes[k])].t_end;
      }
      if (!exists(t, b, e)) continue;
      const PlanarPose q = person_at(k, t);
      people.push_back({"person '" + p.name + "'", true, {}, Vec2(q.x, q.y), opt.person_radius});
      person_index.push_back(static_cast<int>(k));
      const PlanarPose q2 = person_at(k, t + 0.01);
      const double speed = std::hypot(q2.x - q.x, q2.y - q.y) / 0.01;
      if (speed > opt.person_max_speed) {
        report(t, "speed" + p.name,
               fmt::format("person '{}' walks at {:.2f} m/s (limit {:.2f})", p.name, speed,
                           opt.person_max_speed));
      }
    }
    const PlanarPose c = camera.at(t);
    const Body robot{"the robot", true, {}, Vec2(c.x, c.y), opt.robot_radius};
    const PlanarPose cv = camera.velocity(t);
    if (std::hypot(cv.x, cv.y) > opt.robot_max_speed) {
      report(t, "robot-speed",
             fmt::format("the robot drives at {:.2f} m/s (limit {:.2f})", std::hypot(cv.x, cv.y),
                         opt.robot_max_speed));
    }
    if (std::abs(cv.yaw) * 180.0 / M_PI > opt.robot_max_yaw_rate) {
      report(t, "robot-yaw",
             fmt::format("the robot turns at {:.0f} deg/s (limit {:.0f})",
                         std::abs(cv.yaw) * 180.0 / M_PI, opt.robot_max_yaw_rate));
    }
    auto check = [&](const Body& a, const Body& b) {
      if (collide(a, b)) report(t, a.what + "|" + b.what, a.what + " intersects " + b.what);
    };
    if (outside(robot, scene.room.size)) report(t, "robot-wall", "the robot is outside the room");
    for (const Body& f : furniture) check(robot, f);
    for (const Body& o : objects) check(robot, o);
    for (const Body& p : people) check(robot, p);
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (outside(objects[i], scene.room.size))
        report(t, objects[i].what + "wall", objects[i].what + " is inside a wall");
      for (const Body& f : furniture) check(objects[i], f);
      for (std::size_t j = i + 1; j < objects.size(); ++j) check(objects[i], objects[j]);
    }
    for (std::size_t i = 0; i < people.size(); ++i) {
      const Person& p = scene.people[static_cast<std::size_t>(person_index[i])];
      if (outside(people[i], scene.room.size))
        report(t, people[i].what + "wall", people[i].what + " is inside a wall");
      if (p.posture != "sit") {
        for (const Body& f : furniture) check(people[i], f);
      }
      for (std::size_t j = 0; j < objects.size(); ++j) {
        if (object_index[j] == pushes[static_cast<std::size_t>(person_index[i])]) continue;
        check(people[i], objects[j]);
      }
      for (std::size_t j = i + 1; j < people.size(); ++j) check(people[i], people[j]);
    }
  }
  return problems;
}

}  // namespace tessera::synth
