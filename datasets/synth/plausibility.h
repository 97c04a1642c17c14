#pragma once
// Physical plausibility of a scene, checked on its footprints over time: no box stack inside a
// wall, a piece of furniture, another stack, a person or the robot; no person inside a wall,
// furniture (except a seated person on the chair they sit on), a stack (except the one they
// push) or another person; the robot (a 0.3 m radius base carrying the camera) never inside
// anything; speeds within what robots and people do. Presets must pass (tested); users get
// the report from `tessera synth --check`.
#include <string>
#include <vector>

#include "datasets/synth/scene.h"

namespace tessera::synth {

struct PlausibilityOptions {
  /// Sampling period, s. 0.1 s: at walking speed a footprint moves 0.15 m between samples,
  /// less than any margin below, so a contact cannot slip between two samples unnoticed.
  double dt = 0.1;
  /// Radius of the robot base around the camera's floor point, m (a small omnidirectional
  /// base such as the paper's).
  double robot_radius = 0.3;
  /// Radius of a walking or standing person's footprint, m (shoulders ~0.45 m wide).
  double person_radius = 0.22;
  /// Speed limits, m/s: the robot base (the paper's robot: 0.2-0.5 m/s), pushed or driven
  /// stacks (walking speed), people (brisk walking).
  double robot_max_speed = 0.55;
  double object_max_speed = 1.3;
  double person_max_speed = 1.6;
  /// Yaw rate limit of the robot, deg/s.
  double robot_max_yaw_rate = 60.0;
};

/// Problems found, each "t = 3.2 s: ..." (at most one per kind and pair); empty = plausible.
std::vector<std::string> checkPlausibility(const Scene& scene, const PlausibilityOptions& opt = {});

}  // namespace tessera::synth
