#pragma once
// Geometry shared by the scene model and the plausibility check: planar poses as SE(3), the
// camera mount, the extent of a box stack and where a pushing person stands.
#include "datasets/synth/scene.h"
#include "datasets/synth/waypoint_path.h"
#include "slam/core/se3.h"

namespace tessera::synth {

/// Rotation about world z by yaw and translation (x, y, z).
core::SE3 planarToSE3(const PlanarPose& p, double z = 0.0);

/// Camera-to-base transform of the rig: optical centre `height` above the base origin, optical
/// axis along base +x pitched down by tilt, image x to the base's right (-y).
core::SE3 cameraMount(const CameraRig& rig);

/// Axis-aligned bounds of a stack in its own frame (all box corners), metres.
struct StackBounds {
  core::Vec3 min = core::Vec3::Zero();
  core::Vec3 max = core::Vec3::Zero();
  core::Vec3 size() const { return max - min; }
};
StackBounds stackBounds(const PlanarObject& object);

/// Pose of each box of a stack in the stack's frame (centre of the box).
std::vector<core::SE3> stackBoxPoses(const PlanarObject& object);

/// Horizontal distance from the pushed object's origin back to the pusher's origin (the person
/// stands on the object's local -x side): the stack's back face plus an arm's length.
double pusherSetback(const PlanarObject& object, double person_height);
/// Height of the pusher's hands on the back face, metres (about hip-to-chest height).
double pusherHandHeight(double person_height);

}  // namespace tessera::synth
