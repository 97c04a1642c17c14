#pragma once
// The description of a synthetic dynamic planar scene: a room with static furniture and
// posters, moving stacks of boxes, people, and a camera on a robot base, all driven by timed
// planar waypoints. Plain data: presets build it in code, scene_yaml.h reads and writes it, and
// SceneModel turns it into meshes. docs/synth.md documents every field with its YAML key.
//
// World frame: z up, floor at z = 0, the room centred on the origin in x and y.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "datasets/synth/sensor_model.h"
#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"

namespace tessera::synth {

/// One timed waypoint of a planar trajectory (robot base, box stack or person).
struct Waypoint {
  /// Arrival time, seconds from the start of the sequence. Strictly after the previous
  /// waypoint's t + hold.
  double t = 0.0;
  /// Position on the floor, metres, world frame.
  double x = 0.0;
  double y = 0.0;
  /// Heading about world z, degrees, counter-clockwise from +x. Not wrapped: 0 followed by 360
  /// is a full turn, so write the turn you want.
  double yaw_deg = 0.0;
  /// Seconds spent standing still here after arriving (a stop; then the motion restarts).
  double hold = 0.0;
  /// Arrive with zero velocity even when hold is 0 (a reversal or a stop-and-go). Implied by
  /// hold > 0 and at the first and last waypoint.
  bool stop = false;
};

/// Recipe of a procedural texture (textures.h); generated once per scene.
struct TextureSpec {
  TextureSpec() = default;
  TextureSpec(std::string kind_, std::uint64_t seed_ = 0, std::string colour_ = "",
              std::string text_ = "", double density_ = 0.0)
      : kind(std::move(kind_)),
        seed(seed_),
        colour(std::move(colour_)),
        text(std::move(text_)),
        density(density_) {}
  /// One of textureKinds(): wood, carpet, concrete, blocks, plaster, ceiling, cardboard,
  /// poster, metal, fabric, skin, plain.
  std::string kind = "plain";
  /// Seed of the pattern; 0 = derived from the scene seed and the surface's place in the
  /// scene (so `--seed` varies every texture, and a preset need not invent seeds).
  std::uint64_t seed = 0;
  /// Base colour "#rrggbb"; empty = the kind's default (a seeded variation of it).
  std::string colour;
  /// Text printed on cardboard labels and posters; empty = chosen from the seed.
  std::string text;
  /// Texels per metre at 640 px image width; 0 = the kind's default. Scaled with the image
  /// width (a 160 px image needs a quarter of the detail).
  double density = 0.0;
};

/// The room: a box seen from inside, centred on the origin, floor at z = 0.
struct Room {
  /// Extent along x, y and height along z, metres.
  core::Vec3 size{10.0, 8.0, 3.0};
  /// Floor and ceiling textures, each mapped once over the whole surface (no repetition).
  /// Concrete: the warehouse default; presets use carpet for offices.
  TextureSpec floor{"concrete"};
  TextureSpec ceiling{"ceiling"};
  /// Walls at x = +size.x/2 (east), x = -size.x/2 (west), y = +size.y/2 (north), y = -size.y/2
  /// (south).
  TextureSpec wall_east{"blocks"};
  TextureSpec wall_west{"blocks"};
  TextureSpec wall_north{"blocks"};
  TextureSpec wall_south{"blocks"};
};

/// Static furniture: cabinets, shelves, tables and static box piles are all boxes (part of the
/// static background, instance id 0, one planar surface id per face).
struct FurnitureBox {
  /// Unique name (reports, plausibility messages, scene.json surface owners).
  std::string name;
  /// Edge lengths along the box's own x, y (after yaw) and z, metres.
  core::Vec3 size{1.0, 0.5, 2.0};
  /// Centre of the box's base, world frame; z = 0 stands on the floor.
  core::Vec3 position{0.0, 0.0, 0.0};
  /// Rotation about world z, degrees.
  double yaw_deg = 0.0;
  /// Printed over the box's six faces (each face its own cell of an atlas).
  TextureSpec texture{"wood"};
};

/// A poster (or sign, whiteboard, window blind): a textured quad 5 mm in front of a wall.
struct Poster {
  /// Unique name.
  std::string name;
  /// east, west, north or south (see Room).
  std::string wall = "north";
  /// Position of its centre along the wall, metres from the wall's middle, positive to the
  /// right of a viewer facing the wall from inside.
  double offset = 0.0;
  /// Height of its centre above the floor, metres.
  double z = 1.5;
  /// Width and height, metres.
  double width = 0.6;
  double height = 0.8;
  /// Mapped once over the quad, upright.
  TextureSpec texture{"poster"};
};

/// One box of a moving stack.
struct StackBox {
  /// Edge lengths, metres, in the stack's frame (x = the stack's heading).
  core::Vec3 size{0.6, 0.4, 0.4};
  /// Offset of its centre from the stack's vertical axis, metres (a slightly messy stack).
  double dx = 0.0;
  double dy = 0.0;
  /// Twist about z relative to the stack, degrees.
  double yaw_deg = 0.0;
  /// Cardboard by default: each box gets its own labels and tape.
  TextureSpec texture{"cardboard"};
};

/// A moving planar rigid object: boxes stacked bottom to top, each resting on the one below.
/// Its pose (objects/<id>.txt) has its origin at the centre of the stack's base on the floor.
struct PlanarObject {
  /// Unique, required (people refer to it in `pushes`).
  std::string name;
  /// Bottom to top; at least one.
  std::vector<StackBox> boxes;
  /// Trajectory of the base centre and heading.
  std::vector<Waypoint> path;
  /// The object exists (is drawn, has poses) only for t in [t_begin, t_end], seconds; the
  /// default is always (appearing and disappearing objects set these).
  double t_begin = 0.0;
  double t_end = std::numeric_limits<double>::infinity();
};

/// A person: articulated capsules and ellipsoids (non-planar, surface id 0).
struct Person {
  /// Unique name.
  std::string name;
  /// Standing height, metres; the body proportions scale with it.
  double height = 1.75;
  /// walk: legs and arms swing with the distance walked; stand: standing, gesturing; sit:
  /// seated on a chair (add the chair as furniture), gesturing and turning.
  std::string posture = "walk";
  /// Trajectory of the point on the floor below the pelvis and the body's heading. Ignored when
  /// `pushes` is set.
  std::vector<Waypoint> path;
  /// Name of a PlanarObject this person pushes: walks behind it (its local -x side) with both
  /// hands on its back face, and exists exactly while it does.
  std::string pushes;
  /// Amplitude of gestures (arms, head, torso) when standing or sitting, 0 = still, 1 = lively
  /// conversation.
  double gesture = 1.0;
  /// Clothes, tiled over the limbs (0.5 m per repeat); trousers dark blue by default.
  TextureSpec shirt{"fabric"};
  TextureSpec trousers{"fabric", 0, "#30354a"};
  /// Skin colour "#rrggbb"; empty = chosen from the seed.
  std::string skin;
  /// Exists only for t in [t_begin, t_end] (a pusher exists while its object does).
  double t_begin = 0.0;
  double t_end = std::numeric_limits<double>::infinity();
};

/// The RGB-D camera on an omnidirectional robot base.
struct CameraRig {
  /// Optical centre above the floor, metres.
  double height = 1.0;
  /// Downward pitch of the optical axis, degrees.
  double tilt_deg = 5.0;
  /// Base trajectory; yaw is the viewing direction (the base is omnidirectional, so it need
  /// not be the direction of travel).
  std::vector<Waypoint> path;
};

struct Scene {
  /// Name written to scene.json (a preset's name, or the YAML file's stem).
  std::string name = "custom";
  /// One line for `tessera synth --list` and docs.
  std::string description;
  /// Image size, pixels.
  int width = 640;
  int height = 480;
  /// Frame rate, Hz, and length, seconds: frames at t = i / fps for i < round(duration fps).
  double fps = 30.0;
  double duration = 10.0;
  /// Seed of everything random: textures, sensor noise per frame, exposure, odometry prior.
  std::uint64_t seed = 1;
  /// core::Intrinsics preset scaled to width x height, used when `intrinsics` is unset.
  std::string intrinsics_preset = "tum-ros-default";
  /// Explicit fx fy cx cy for width x height (width/height fields inside are overwritten).
  std::optional<core::Intrinsics> intrinsics;
  /// false: write the ideal renders (exact depth, no noise, no holes).
  bool sensor_enabled = true;
  /// The Kinect-like sensor model's options (sensor_model.h), all effects on by default.
  SensorOptions sensor;
  /// Drift of the odometry prior written to prior/drift-<value>.txt, m/s (paper: 0.07).
  double prior_drift = 0.07;
  Room room;
  /// Static background (instance 0, planar faces with surface ids).
  std::vector<FurnitureBox> furniture;
  std::vector<Poster> posters;
  /// Moving planar rigid objects: instance ids 1..N in this order.
  std::vector<PlanarObject> objects;
  /// People: instance ids N + 1.. in this order.
  std::vector<Person> people;
  CameraRig camera;
};

/// Number of frames: round(duration * fps), at least 1.
int frameCount(const Scene& scene);
/// Time of frame i, seconds from the start.
inline double frameTime(const Scene& scene, int i) { return i / scene.fps; }
/// The camera intrinsics at the scene's image size (explicit ones, or the preset scaled).
core::Intrinsics sceneIntrinsics(const Scene& scene);
/// Changes the image size keeping the field of view (explicit intrinsics are rescaled).
void resizeScene(Scene& scene, int width, int height);
/// Checks what the YAML reader cannot see through types alone (sizes, times, references);
/// throws core::ParameterError naming the element ("objects[1] 'tall': ..."). The YAML reader
/// reports the same problems with file:line.
void validateScene(const Scene& scene);

/// The wall names in Room order: east, west, north, south.
const std::vector<std::string>& wallNames();
/// The person postures: walk, stand, sit.
const std::vector<std::string>& postureNames();

}  // namespace tessera::synth
