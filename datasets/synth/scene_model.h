#pragma once
// A Scene turned into renderable geometry: meshes and textures generated once (in parallel,
// each from its own seed), the id tables (instances and planar surfaces), and the poses of the
// camera, every moving object and every person at any time.
//
// Ids: instance 0 is the static background (room, furniture, posters); planar objects get
// 1..N_objects in scene order, people N_objects + 1 .. in scene order. Surface ids number every
// planar face of the scene from 1 (room, furniture, posters, then the objects' boxes); people
// are non-planar, surface 0.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "datasets/synth/person_model.h"
#include "datasets/synth/scene.h"
#include "datasets/synth/waypoint_path.h"
#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/render/mesh.h"

namespace tessera::synth {

/// One planar face: n . x + d = 0 with n the unit normal on the side the face is seen from.
struct SurfaceInfo {
  std::uint16_t id = 0;
  /// 0 for static faces, else the moving object's instance id.
  std::uint16_t instance_id = 0;
  /// "room", or the name of the furniture piece, poster or object.
  std::string owner;
  /// floor, ceiling, east, west, north, south (room); +x, -x, +y, -y, +z, -z (boxes, with
  /// box index "box1:+x" in a stack); front (posters).
  std::string face;
  core::Vec3 normal = core::Vec3::UnitZ();
  double d = 0.0;
  /// false: the plane is in the world frame; true: in the frame of the moving object (its pose
  /// is objects/<instance_id>.txt).
  bool object_frame = false;
};

struct InstanceInfo {
  std::uint16_t id = 0;
  std::string name;
  /// planar_rigid or person.
  std::string kind;
  /// Bounding box (planar_rigid: the stack's extent in its frame; person: 0.5 x 0.5 x height).
  core::Vec3 size = core::Vec3::Zero();
  double t_begin = 0.0;
  double t_end = 0.0;
  /// person: posture and the pushed object's name (empty if none).
  std::string posture;
  std::string pushes;
};

class SceneModel {
 public:
  /// Validates the scene (core::ParameterError) and generates all meshes and textures on
  /// `threads` threads (0 = hardware_concurrency; the result does not depend on it).
  explicit SceneModel(const Scene& scene, int threads = 0);

  const Scene& scene() const { return scene_; }
  const core::Intrinsics& intrinsics() const { return K_; }
  int frames() const { return frameCount(scene_); }

  /// Camera-to-world pose at time t.
  core::SE3 cameraPose(double t) const;
  std::size_t objectCount() const { return objects_.size(); }
  bool objectExists(std::size_t k, double t) const;
  /// Object-to-world pose (origin at the centre of the stack's base).
  core::SE3 objectPose(std::size_t k, double t) const;
  std::uint16_t objectInstanceId(std::size_t k) const { return static_cast<std::uint16_t>(k + 1); }
  std::size_t personCount() const { return people_.size(); }
  bool personExists(std::size_t k, double t) const;
  /// Person-to-world pose (origin on the floor below the pelvis, x forward).
  core::SE3 personPose(std::size_t k, double t) const;
  /// The body parts of person k at time t in the world frame.
  std::vector<BodyPart> personParts(std::size_t k, double t) const;
  const PersonModel& personModel(std::size_t k) const { return *people_[k].model; }

  /// Everything drawn at time t: static background, then objects, then people.
  void instancesAt(double t, std::vector<render::MeshInstance>& out) const;

  /// Indexed by id - 1 (ids are dense).
  const std::vector<SurfaceInfo>& surfaces() const { return surfaces_; }
  const std::vector<InstanceInfo>& instances() const { return instances_; }
  /// The plane of a surface in the world frame at time t (n, d).
  std::pair<core::Vec3, double> worldPlane(const SurfaceInfo& s, double t) const;

 private:
  struct Object {
    WaypointPath path;
    std::vector<std::shared_ptr<const render::Mesh>> meshes;
    std::vector<core::SE3> box_poses;  // in the object frame
  };
  struct PersonState {
    std::unique_ptr<PersonModel> model;
    WaypointPath path;
    int pushes = -1;  // object index
    double setback = 0.0;
    std::array<core::Vec3, 2> hands;  // wrist targets in the person frame, when pushing
    DistanceTable distance;
  };
  PlanarPose personPlanar(std::size_t k, double t) const;

  Scene scene_;
  core::Intrinsics K_;
  WaypointPath camera_path_;
  core::SE3 T_base_camera_;
  std::vector<render::MeshInstance> static_;
  std::vector<Object> objects_;
  std::vector<PersonState> people_;
  std::vector<SurfaceInfo> surfaces_;
  std::vector<InstanceInfo> instances_;
};

}  // namespace tessera::synth
