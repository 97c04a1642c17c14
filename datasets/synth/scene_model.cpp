#include "datasets/synth/scene_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>

#include "datasets/synth/parallel_for.h"
#include "datasets/synth/scene_geometry.h"
#include "datasets/synth/seeds.h"
#include "datasets/synth/surface_meshes.h"
#include "datasets/synth/textures.h"
#include "slam/core/error.h"

namespace tessera::synth {

namespace {

using core::Mat3;
using core::SE3;
using core::Vec3;

const char* const kBoxFaces[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

/// Rotation of a quad (object z = normal n, object y = world up) standing on a wall.
Mat3 wallRotation(const Vec3& n) {
  Mat3 R;
  R.col(0) = Vec3::UnitZ().cross(n);
  R.col(1) = Vec3::UnitZ();
  R.col(2) = n;
  return R;
}

/// A mesh waiting for its texture; `done` receives the finished mesh.
struct Pending {
  render::Mesh mesh;
  std::function<cv::Mat()> texture;
  std::function<void(std::shared_ptr<const render::Mesh>)> done;
};

double speedAt(const std::function<PlanarPose(double)>& f, double t) {
  constexpr double h = 0.005;
  const PlanarPose a = f(t - h), b = f(t + h);
  return std::hypot(b.x - a.x, b.y - a.y) / (2 * h);
}

}  // namespace

SceneModel::SceneModel(const Scene& scene, int threads) : scene_(scene) {
  validateScene(scene_);
  K_ = sceneIntrinsics(scene_);
  camera_path_ = WaypointPath(scene_.camera.path);
  T_base_camera_ = cameraMount(scene_.camera);
  const double dscale = std::max(0.25, scene_.width / 640.0);
  const std::uint64_t seed = scene_.seed;
  auto tex_seed = [seed](const TextureSpec& t, const char* tag, std::uint64_t i) {
    return t.seed != 0 ? t.seed : deriveSeed(seed, tag, i);
  };

  std::vector<Pending> pending;
  std::uint32_t next_surface = 1;
  auto claim = [&](int count) {
    if (next_surface + static_cast<std::uint32_t>(count) > 65530) {
      throw core::ParameterError("scene: more than 65530 planar surfaces");
    }
    const auto id = static_cast<std::uint16_t>(next_surface);
    next_surface += static_cast<std::uint32_t>(count);
    return id;
  };
  auto add_surface = [&](std::uint16_t id, std::uint16_t instance, const std::string& owner,
                         const std::string& face, const Vec3& n, const Vec3& point, bool object) {
    surfaces_.push_back({id, instance, owner, face, n, -n.dot(point), object});
  };
  auto add_static = [&](render::Mesh mesh, const SE3& pose, std::function<cv::Mat()> texture) {
    const std::size_t slot = static_.size();
    static_.push_back({nullptr, pose, 0});
    pending.push_back(
        {std::move(mesh), std::move(texture),
         [this, slot](std::shared_ptr<const render::Mesh> m) { static_[slot].mesh = m; }});
  };
  // Box faces of a box with pose T (in the world or an object frame).
  auto add_box_surfaces = [&](std::uint16_t first, std::uint16_t instance, const std::string& owner,
                              const std::string& prefix, const SE3& T, const Vec3& size,
                              bool object) {
    for (int k = 0; k < 6; ++k) {
      Vec3 nb = Vec3::Zero();
      nb[k / 2] = k % 2 == 0 ? 1.0 : -1.0;
      const Vec3 n = T.rotation() * nb;
      add_surface(static_cast<std::uint16_t>(first + k), instance, owner, prefix + kBoxFaces[k], n,
                  T * Vec3(nb.cwiseProduct(size / 2)), object);
    }
  };

  // Room: six fitted quads facing inwards.
  const Room& room = scene_.room;
  const Vec3 L = room.size;
  {
    const std::uint16_t id = claim(1);
    add_static(makeFittedQuad(L.x(), L.y(), id), SE3(), [=] {
      return makeSurfaceTexture(room.floor, tex_seed(room.floor, "texture/room", 0), L.x(), L.y(),
                                dscale);
    });
    add_surface(id, 0, "room", "floor", Vec3::UnitZ(), Vec3::Zero(), false);
  }
  {
    const std::uint16_t id = claim(1);
    const Mat3 R = Vec3(1, -1, -1).asDiagonal();
    add_static(makeFittedQuad(L.x(), L.y(), id), SE3(R, Vec3(0, 0, L.z())), [=] {
      return makeSurfaceTexture(room.ceiling, tex_seed(room.ceiling, "texture/room", 1), L.x(),
                                L.y(), dscale);
    });
    add_surface(id, 0, "room", "ceiling", -Vec3::UnitZ(), Vec3(0, 0, L.z()), false);
  }
  struct WallDef {
    const TextureSpec* spec;
    Vec3 centre, n;
    double length;
  };
  const WallDef walls[4] = {
      {&room.wall_east, Vec3(L.x() / 2, 0, L.z() / 2), -Vec3::UnitX(), L.y()},
      {&room.wall_west, Vec3(-L.x() / 2, 0, L.z() / 2), Vec3::UnitX(), L.y()},
      {&room.wall_north, Vec3(0, L.y() / 2, L.z() / 2), -Vec3::UnitY(), L.x()},
      {&room.wall_south, Vec3(0, -L.y() / 2, L.z() / 2), Vec3::UnitY(), L.x()},
  };
  for (int w = 0; w < 4; ++w) {
    const WallDef& wd = walls[w];
    const std::uint16_t id = claim(1);
    const TextureSpec spec = *wd.spec;
    const double length = wd.length;
    add_static(makeFittedQuad(length, L.z(), id), SE3(wallRotation(wd.n), wd.centre), [=] {
      return makeSurfaceTexture(spec, tex_seed(spec, "texture/room", 2 + w), length, L.z(), dscale);
    });
    add_surface(id, 0, "room", wallNames()[static_cast<std::size_t>(w)], wd.n, wd.centre, false);
  }
  // Furniture.
  for (std::size_t i = 0; i < scene_.furniture.size(); ++i) {
    const FurnitureBox& f = scene_.furniture[i];
    const std::uint16_t first = claim(6);
    const SE3 T = planarToSE3({f.position.x(), f.position.y(), f.yaw_deg * M_PI / 180.0},
                              f.position.z() + f.size.z() / 2);
    add_static(makeAtlasBox(f.size, first), T, [=] {
      return makeBoxAtlas(f.texture, tex_seed(f.texture, "texture/furniture", i), f.size, dscale);
    });
    add_box_surfaces(first, 0, f.name, "", T, f.size, false);
  }
  // Posters, 5 mm in front of their wall (a distinct plane, no z-fighting).
  for (std::size_t i = 0; i < scene_.posters.size(); ++i) {
    const Poster& p = scene_.posters[i];
    const auto w = static_cast<std::size_t>(
        std::find(wallNames().begin(), wallNames().end(), p.wall) - wallNames().begin());
    const WallDef& wd = walls[w];
    const Mat3 R = wallRotation(wd.n);
    const Vec3 c =
        wd.centre + p.offset * R.col(0) + (p.z - L.z() / 2) * Vec3::UnitZ() + 0.005 * wd.n;
    const std::uint16_t id = claim(1);
    add_static(makeFittedQuad(p.width, p.height, id), SE3(R, c), [=] {
      return makeSurfaceTexture(p.texture, tex_seed(p.texture, "texture/poster", i), p.width,
                                p.height, dscale);
    });
    add_surface(id, 0, p.name, "front", wd.n, c, false);
  }
  // Moving stacks.
  objects_.resize(scene_.objects.size());
  for (std::size_t k = 0; k < scene_.objects.size(); ++k) {
    const PlanarObject& o = scene_.objects[k];
    Object& obj = objects_[k];
    obj.path = WaypointPath(o.path);
    obj.box_poses = stackBoxPoses(o);
    obj.meshes.resize(o.boxes.size());
    const std::uint16_t instance = objectInstanceId(k);
    for (std::size_t j = 0; j < o.boxes.size(); ++j) {
      const StackBox& b = o.boxes[j];
      const std::uint16_t first = claim(6);
      pending.push_back({makeAtlasBox(b.size, first),
                         [=] {
                           return makeBoxAtlas(b.texture,
                                               tex_seed(b.texture, "texture/object", 1000 * k + j),
                                               b.size, dscale);
                         },
                         [&obj, j](std::shared_ptr<const render::Mesh> m) { obj.meshes[j] = m; }});
      add_box_surfaces(first, instance, o.name, "box" + std::to_string(j) + ":", obj.box_poses[j],
                       b.size, true);
    }
    instances_.push_back(
        {instance, o.name, "planar_rigid", stackBounds(o).size(), o.t_begin, o.t_end, "", ""});
  }
  parallelFor(pending.size(), threads, [&](std::size_t i) {
    render::Mesh& m = pending[i].mesh;
    m.texture = pending[i].texture();
    pending[i].done(std::make_shared<const render::Mesh>(std::move(m)));
  });

  // People.
  people_.resize(scene_.people.size());
  parallelFor(people_.size(), threads, [&](std::size_t k) {
    people_[k].model =
        std::make_unique<PersonModel>(scene_.people[k], deriveSeed(seed, "person", k), dscale);
  });
  for (std::size_t k = 0; k < scene_.people.size(); ++k) {
    const Person& p = scene_.people[k];
    PersonState& ps = people_[k];
    InstanceInfo info{static_cast<std::uint16_t>(objects_.size() + k + 1),
                      p.name,
                      "person",
                      Vec3(0.5, 0.5, p.height),
                      p.t_begin,
                      p.t_end,
                      p.posture,
                      p.pushes};
    if (!p.pushes.empty()) {
      const auto it = std::find_if(scene_.objects.begin(), scene_.objects.end(),
                                   [&](const PlanarObject& o) { return o.name == p.pushes; });
      ps.pushes = static_cast<int>(it - scene_.objects.begin());
      const StackBounds b = stackBounds(*it);
      ps.setback = pusherSetback(*it, p.height);
      const double face_x = ps.setback + b.min.x();
      const double wrist_x = face_x - ps.model->handLength() - 0.005;
      const double z = std::min(pusherHandHeight(p.height), b.max.z() - 0.1);
      const double y = std::min(0.1 * p.height, 0.4 * (b.max.y() - b.min.y()));
      ps.hands = {Vec3(wrist_x, y, z), Vec3(wrist_x, -y, z)};
      info.t_begin = it->t_begin;
      info.t_end = it->t_end;
    } else {
      ps.path = WaypointPath(p.path);
    }
    instances_.push_back(info);
    const std::function<PlanarPose(double)> f = [this, k](double t) { return personPlanar(k, t); };
    ps.distance = DistanceTable(0.0, scene_.duration, [&](double t) { return speedAt(f, t); });
  }
}

core::SE3 SceneModel::cameraPose(double t) const {
  return planarToSE3(camera_path_.at(t)) * T_base_camera_;
}

bool SceneModel::objectExists(std::size_t k, double t) const {
  const PlanarObject& o = scene_.objects[k];
  return t >= o.t_begin && t <= o.t_end;
}

core::SE3 SceneModel::objectPose(std::size_t k, double t) const {
  return planarToSE3(objects_[k].path.at(t));
}

bool SceneModel::personExists(std::size_t k, double t) const {
  const InstanceInfo& info = instances_[objects_.size() + k];
  return t >= info.t_begin && t <= info.t_end;
}

PlanarPose SceneModel::personPlanar(std::size_t k, double t) const {
  const PersonState& ps = people_[k];
  if (ps.pushes < 0) return ps.path.at(t);
  const PlanarPose o = objects_[static_cast<std::size_t>(ps.pushes)].path.at(t);
  return {o.x - ps.setback * std::cos(o.yaw), o.y - ps.setback * std::sin(o.yaw), o.yaw};
}

core::SE3 SceneModel::personPose(std::size_t k, double t) const {
  return planarToSE3(personPlanar(k, t));
}

std::vector<BodyPart> SceneModel::personParts(std::size_t k, double t) const {
  const PersonState& ps = people_[k];
  BodyMotion motion;
  motion.t = t;
  motion.distance = ps.distance.at(t);
  motion.speed = speedAt([this, k](double s) { return personPlanar(k, s); }, t);
  if (ps.pushes >= 0) motion.hands = ps.hands;
  std::vector<BodyPart> parts = ps.model->pose(motion);
  const SE3 T = personPose(k, t);
  for (BodyPart& p : parts) p.T_person_part = T * p.T_person_part;
  return parts;
}

void SceneModel::instancesAt(double t, std::vector<render::MeshInstance>& out) const {
  out.assign(static_.begin(), static_.end());
  for (std::size_t k = 0; k < objects_.size(); ++k) {
    if (!objectExists(k, t)) continue;
    const SE3 T = objectPose(k, t);
    for (std::size_t j = 0; j < objects_[k].meshes.size(); ++j) {
      out.push_back({objects_[k].meshes[j], T * objects_[k].box_poses[j], objectInstanceId(k)});
    }
  }
  for (std::size_t k = 0; k < people_.size(); ++k) {
    if (!personExists(k, t)) continue;
    const auto id = static_cast<std::uint16_t>(objects_.size() + k + 1);
    for (const BodyPart& p : personParts(k, t)) {
      out.push_back({people_[k].model->meshes()[p.mesh], p.T_person_part, id});
    }
  }
}

std::pair<core::Vec3, double> SceneModel::worldPlane(const SurfaceInfo& s, double t) const {
  if (!s.object_frame) return {s.normal, s.d};
  const SE3 T = objectPose(static_cast<std::size_t>(s.instance_id - 1), t);
  const Vec3 n = T.rotation() * s.normal;
  return {n, s.d - n.dot(T.translation())};
}

}  // namespace tessera::synth
