#pragma once
// A person as an articulated body of capsules and ellipsoids (torso, pelvis, neck, head with
// hair, upper and lower arms, hands, thighs, shins, feet), all non-planar (surface id 0).
// Walking swings legs and arms with a phase taken from the distance walked (so feet do not
// skate when the speed changes); standing and sitting people gesture and turn their heads;
// a pushing person reaches both hands to given targets with a two-link arm.
//
// Person frame: x forward, y left, z up, origin on the floor below the pelvis.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "datasets/synth/scene.h"
#include "slam/core/se3.h"
#include "slam/render/mesh.h"

namespace tessera::synth {

/// One drawn part: an index into PersonModel::meshes() and its pose in the person frame.
struct BodyPart {
  std::size_t mesh = 0;
  core::SE3 T_person_part;
};

/// What drives the pose of one frame.
struct BodyMotion {
  /// Seconds from the start (gestures).
  double t = 0.0;
  /// Metres walked so far (gait phase).
  double distance = 0.0;
  /// Current walking speed, m/s (gait amplitude: legs close when standing still).
  double speed = 0.0;
  /// Wrist targets of the left and right hand in the person frame, when pushing.
  std::optional<std::array<core::Vec3, 2>> hands;
};

class PersonModel {
 public:
  /// Builds the meshes and textures (shirt, trousers, skin, hair, shoes) from `seed`;
  /// `density_scale` as in textures.h.
  PersonModel(const Person& person, std::uint64_t seed, double density_scale);

  const std::vector<std::shared_ptr<const render::Mesh>>& meshes() const { return meshes_; }
  /// The parts for one frame.
  std::vector<BodyPart> pose(const BodyMotion& motion) const;
  /// Shoulder height above the floor when standing upright, metres.
  double shoulderHeight() const;
  /// Distance from the wrist to the hand's far end, metres (hand targets are wrists).
  double handLength() const;
  /// BodyPart::mesh of the hands and of the feet (ellipsoids along their part z axis; a hand
  /// reaches handLength() / 2 from its centre along +z).
  static std::size_t handMesh();
  static std::size_t footMesh();

 private:
  Person person_;
  double H_;                               // height
  std::array<double, 6> gesture_freq_{};   // rad/s
  std::array<double, 6> gesture_phase_{};  // rad
  std::vector<std::shared_ptr<const render::Mesh>> meshes_;
};

}  // namespace tessera::synth
