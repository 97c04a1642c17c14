#include "datasets/synth/augment.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "datasets/drifting_prior.h"
#include "datasets/synth/generator.h"
#include "datasets/synth/scene_model.h"
#include "datasets/synth/scene_yaml.h"
#include "datasets/synth/seeds.h"
#include "datasets/synth/sequence_writer.h"
#include "datasets/tum_sequence.h"
#include "datasets/tum_trajectory.h"
#include "slam/core/atomic_file.h"
#include "slam/core/error.h"
#include "slam/render/renderer.h"

namespace tessera::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The virtual-floor frame F: z up (the mean camera -y axis, since hand-held and robot
/// cameras are held roughly upright), x the first camera's viewing direction on the floor,
/// origin camera_height below the first camera. Returns T_gt_F (F to ground-truth world).
core::SE3 floorFrame(const std::vector<core::SE3>& poses, double camera_height) {
  core::Vec3 up = core::Vec3::Zero();
  for (const core::SE3& T : poses) up -= T.rotation().col(1);
  up.normalize();
  core::Vec3 fwd = poses.front().rotation().col(2);
  fwd -= up * up.dot(fwd);
  if (fwd.norm() < 1e-6) fwd = up.unitOrthogonal();
  fwd.normalize();
  core::Mat3 R;
  R.col(0) = fwd;
  R.col(1) = up.cross(fwd);
  R.col(2) = up;
  return core::SE3(R, poses.front().translation() - camera_height * up);
}

/// Waypoints once per second: `distance` ahead of the camera along its floor-projected
/// viewing direction plus a slow sideways sway, facing the camera, so the object stays in view
/// wherever the camera looks.
std::vector<Waypoint> followPath(const std::vector<double>& times,
                                 const std::vector<core::SE3>& T_F_c, double distance,
                                 double centre, double amplitude, double period, double phase) {
  std::vector<Waypoint> path;
  const double duration = times.back();
  const int n = std::max(1, static_cast<int>(std::ceil(duration)));
  double last_yaw = 0.0;
  std::size_t j = 0;
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(static_cast<double>(k), duration);
    if (k > 0 && t <= path.back().t) break;
    while (j + 1 < times.size() && times[j + 1] <= t) ++j;
    const core::SE3& T = T_F_c[j];
    core::Vec3 f = T.rotation().col(2);
    f.z() = 0.0;
    if (f.norm() < 1e-6) f = core::Vec3::UnitX();
    f.normalize();
    const core::Vec3 side(-f.y(), f.x(), 0.0);  // left of the viewing direction
    const double s = centre + amplitude * std::sin(2.0 * kPi * t / period + phase);
    const core::Vec3 p = T.translation() + distance * f + s * side;
    // Heading = viewing direction, so a stack shows its broad y-z face; unwrapped because the
    // waypoint model interpolates yaw literally.
    double yaw = std::atan2(f.y(), f.x()) * 180.0 / kPi;
    if (!path.empty()) yaw = last_yaw + std::remainder(yaw - last_yaw, 360.0);
    last_yaw = yaw;
    Waypoint w;
    w.t = t;
    w.x = p.x();
    w.y = p.y();
    w.yaw_deg = yaw;
    path.push_back(w);
  }
  if (path.size() == 1) {  // a single-frame sequence: a second, identical waypoint
    Waypoint w = path.back();
    w.t += 1.0;
    path.push_back(w);
  }
  return path;
}

Scene buildScene(const AugmentOptions& o, const core::Intrinsics& K,
                 const std::vector<double>& times, const std::vector<core::SE3>& T_F_c) {
  Scene scene;
  if (!o.scene_file.empty()) scene = loadSceneYaml(o.scene_file);
  scene.name = "augment";
  scene.seed = o.seed;
  scene.width = K.width;
  scene.height = K.height;
  scene.intrinsics = K;
  const double duration = std::max(times.back(), 1e-3);
  scene.fps = times.size() > 1 ? (times.size() - 1) / duration : 30.0;
  scene.duration = times.size() / scene.fps;
  scene.sensor = o.sensor;
  scene.sensor_enabled = o.sensor_noise;
  // The room only has to contain the trajectories (validation); it is never drawn.
  double extent = 4.0;
  for (const core::SE3& T : T_F_c) {
    extent = std::max({extent, std::abs(T.translation().x()) + 4.0,
                       std::abs(T.translation().y()) + 4.0});
  }
  scene.room.size = core::Vec3(2 * extent, 2 * extent, 3.0);
  for (TextureSpec* t : {&scene.room.floor, &scene.room.ceiling, &scene.room.wall_east,
                         &scene.room.wall_west, &scene.room.wall_north, &scene.room.wall_south}) {
    *t = TextureSpec("plain", 0, "#808080", "", 1.0);
  }
  scene.furniture.clear();
  scene.posters.clear();
  scene.camera.path.clear();
  Waypoint a, b;
  b.t = duration + 1.0;
  scene.camera.path = {a, b};
  if (!o.scene_file.empty()) return scene;

  std::mt19937_64 rng(deriveSeed(o.seed, "augment"));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  scene.objects.clear();
  scene.people.clear();
  for (int k = 0; k < o.objects; ++k) {
    PlanarObject obj;
    obj.name = fmt::format("stack{}", k + 1);
    const int boxes = 2 + static_cast<int>(uni(rng) * 2.0);
    for (int b2 = 0; b2 < boxes; ++b2) {
      StackBox box;
      box.size = core::Vec3(0.35 + 0.25 * uni(rng), 0.55 + 0.35 * uni(rng), 0.35 + 0.2 * uni(rng));
      box.dx = 0.04 * (uni(rng) - 0.5);
      box.dy = 0.04 * (uni(rng) - 0.5);
      box.yaw_deg = 8.0 * (uni(rng) - 0.5);
      obj.boxes.push_back(box);
    }
    const double d = o.min_distance + (o.max_distance - o.min_distance) * uni(rng);
    // Stacks start on alternating sides so that two of them fill the view between them.
    const double centre = (k % 2 == 0 ? -1.0 : 1.0) * 0.3 * (1 + k / 2);
    obj.path = followPath(times, T_F_c, d, centre, o.sway_amplitude, o.sway_period,
                          2.0 * kPi * uni(rng));
    scene.objects.push_back(obj);
  }
  if (o.person) {
    Person p;
    p.name = "walker";
    p.posture = "walk";
    p.path = followPath(times, T_F_c, o.max_distance + 0.5, 0.0, 1.2, 2.0 * o.sway_period,
                        2.0 * kPi * uni(rng));
    scene.people.push_back(p);
  }
  return scene;
}

}  // namespace

cv::Mat compositeFrame(cv::Mat& depth, cv::Mat& bgr, const cv::Mat& rd, const cv::Mat& rbgr,
                       const cv::Mat& rinst, double fb, double edge_jump_rel) {
  const int W = depth.cols, H = depth.rows;
  cv::Mat mask(depth.size(), CV_16U, cv::Scalar(0));
  for (int v = 0; v < H; ++v) {
    float* z = depth.ptr<float>(v);
    const float* r = rd.ptr<float>(v);
    const auto* id = rinst.ptr<std::uint16_t>(v);
    auto* m = mask.ptr<std::uint16_t>(v);
    auto* c = bgr.ptr<cv::Vec3b>(v);
    const auto* rc = rbgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < W; ++u) {
      if (id[u] != 0 && r[u] > 0.f && (z[u] <= 0.f || r[u] < z[u])) {
        z[u] = r[u];
        c[u] = rc[u];
        m[u] = id[u];
      }
    }
  }
  if (fb <= 0.0) return mask;
  // The sensor model's projector-shadow scan (sensor_model.cpp), but occluders are the object
  // pixels only: the real depth already carries the shadows of the real scene.
  cv::Mat drop(depth.size(), CV_8U, cv::Scalar(0));
  for (int v = 0; v < H; ++v) {
    const float* z = depth.ptr<float>(v);
    const auto* m = mask.ptr<std::uint16_t>(v);
    auto* d = drop.ptr<std::uint8_t>(v);
    double running_min = std::numeric_limits<double>::infinity();
    for (int u = W - 1; u >= 0; --u) {
      if (z[u] <= 0.f) continue;
      const double s_u = u - fb / z[u];
      if (m[u] == 0 && running_min < s_u - 0.5) d[u] = 1;
      if (m[u] != 0) running_min = std::min(running_min, s_u);
    }
  }
  // Mixed pixels: real depth next to an object edge with a depth jump.
  auto edge = [&](int v0, int u0, int v1, int u1) {
    const std::uint16_t a = mask.at<std::uint16_t>(v0, u0), b = mask.at<std::uint16_t>(v1, u1);
    if ((a != 0) == (b != 0)) return;
    const float za = depth.at<float>(v0, u0), zb = depth.at<float>(v1, u1);
    if (za <= 0.f || zb <= 0.f || std::abs(za - zb) <= edge_jump_rel * std::min(za, zb)) return;
    if (a == 0) drop.at<std::uint8_t>(v0, u0) = 1;
    if (b == 0) drop.at<std::uint8_t>(v1, u1) = 1;
  };
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      if (u > 0) edge(v, u - 1, v, u);
      if (v > 0) edge(v - 1, u, v, u);
    }
  }
  depth.setTo(0.f, drop);
  return mask;
}

AugmentResult augmentSequence(const AugmentOptions& o) {
  if (o.out_dir.empty()) throw core::ParameterError("augment: no output folder");
  if (o.objects < 0) throw core::ParameterError("augment: --objects must be >= 0");
  if (o.png_compression != kPngFast && (o.png_compression < 0 || o.png_compression > 9))
    throw core::ParameterError("augment: png_compression must be -1 (fast) or in [0, 9]");
  if (!(o.min_distance > 0.0 && o.max_distance >= o.min_distance))
    throw core::ParameterError("augment: need 0 < min_distance <= max_distance");
  const datasets::TumSequence seq(o.sequence_dir);
  const core::Intrinsics& K = seq.intrinsics().K;
  const std::size_t n =
      o.frames > 0 ? std::min(seq.size(), static_cast<std::size_t>(o.frames)) : seq.size();
  std::vector<core::SE3> T_gt_c;
  std::vector<double> times;
  for (std::size_t i = 0; i < n; ++i) {
    const datasets::TumFrameInfo& f = seq.frame(i);
    if (!f.groundtruth) {
      throw core::InputError(f.rgb_path + ": frame " + std::to_string(i),
                             "no ground-truth pose (augmentation renders from ground truth)");
    }
    T_gt_c.push_back(*f.groundtruth);
    times.push_back(f.stamp - seq.frame(0).stamp);
  }
  const core::SE3 T_gt_F = floorFrame(T_gt_c, o.camera_height);
  const core::SE3 T_F_gt = T_gt_F.inverse();
  std::vector<core::SE3> T_F_c;
  for (const core::SE3& T : T_gt_c) T_F_c.push_back(T_F_gt * T);

  const Scene input = buildScene(o, K, times, T_F_c);
  const SceneModel model(input, 1);
  const Scene& scene = model.scene();

  const std::string& dir = o.out_dir;
  prepareSequenceFolder(dir);

  render::Renderer renderer;
  AugmentResult result;
  result.out_dir = dir;
  result.frames = static_cast<int>(n);
  core::Trajectory gt;
  std::vector<core::Trajectory> objects(model.objectCount());
  std::vector<std::string> names;
  std::vector<render::MeshInstance> all, moving;
  std::vector<unsigned char> png;
  SensorOptions sensor_opt = o.sensor;
  sensor_opt.shadows = false;        // cast on the composite below
  sensor_opt.exposure_drift = false;  // the real frames carry their own exposure
  const SensorModel sensor(sensor_opt);
  const double fb = o.shadows ? K.fx * o.sensor.baseline_m : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = times[i];
    const double stamp = seq.frame(i).stamp;
    gt.push_back(stamp, T_gt_c[i]);
    for (std::size_t k = 0; k < objects.size(); ++k) {
      if (model.objectExists(k, t)) objects[k].push_back(stamp, T_gt_F * model.objectPose(k, t));
    }
    model.instancesAt(t, all);
    moving.clear();
    for (const render::MeshInstance& m : all)
      if (m.instance_id != 0) moving.push_back(m);
    datasets::TumFrame frame = seq.loadFrame(i);
    render::RenderOutput r = renderer.render(moving, T_F_c[i], K);
    if (o.sensor_noise) {
      sensor.applyDepth(r.depth, cv::Mat(), K, deriveSeed(o.seed, "frame", i));
      sensor.applyColour(r.rgb, deriveSeed(o.seed, "colour", i), 1.0);
    }
    cv::Mat mask = compositeFrame(frame.depth, frame.rgb, r.depth, r.rgb, r.instance, fb,
                                  o.sensor.edge_jump_rel);
    cv::Mat surface = r.surface.clone();
    surface.setTo(0, mask == 0);
    cv::Mat depth16;
    const double share = toDepth16(frame.depth, mask, kDepthScale, depth16);
    result.dynamic_share.push_back(share);
    result.dynamic_share_mean += share / static_cast<double>(n);
    result.dynamic_share_max = std::max(result.dynamic_share_max, share);
    const std::string name = datasets::formatStamp(stamp) + ".png";
    names.push_back(name);
    writePng(dir + "/rgb/" + name, frame.rgb, o.png_compression, png);
    writePng(dir + "/depth/" + name, depth16, o.png_compression, png);
    writePng(dir + "/masks/" + name, mask, o.png_compression, png);
    writePng(dir + "/surfaces/" + name, surface, o.png_compression, png);
  }

  SequenceTrajectories traj;
  traj.groundtruth = gt;
  traj.groundtruth_header = "camera-to-world ground truth of " + o.sequence_dir +
                            " at the frame stamps (tessera augment)";
  traj.objects = std::move(objects);
  traj.object_note = "ground-truth world frame";
  traj.prior_seed = deriveSeed(o.seed, "prior");
  traj.tool = "tessera augment";
  writeSequenceTrajectories(dir, model, names, traj);
  K.toYaml(dir + "/intrinsics.yaml");

  nlohmann::ordered_json j;
  j["generator"] = "tessera augment";
  j["source"] = o.sequence_dir;
  j["seed"] = o.seed;
  j["frames"] = n;
  j["width"] = K.width;
  j["height"] = K.height;
  j["depth_scale"] = kDepthScale;
  j["source_depth_scale"] = seq.depthScale();
  nlohmann::ordered_json inst = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    inst.push_back({{"id", model.objectInstanceId(k)}, {"kind", "planar"},
                    {"name", scene.objects[k].name}});
  for (std::size_t k = 0; k < scene.people.size(); ++k)
    inst.push_back({{"id", scene.objects.size() + k + 1}, {"kind", "person"},
                    {"name", scene.people[k].name}});
  j["instances"] = inst;
  const core::Mat3& R = T_gt_F.rotation();
  const core::Vec3& p = T_gt_F.translation();
  j["floor_to_world"] = {R(0, 0), R(0, 1), R(0, 2), p.x(), R(1, 0), R(1, 1), R(1, 2), p.y(),
                         R(2, 0), R(2, 1), R(2, 2), p.z(), 0.0,     0.0,     0.0,     1.0};
  j["dynamic_share"] = {{"per_frame", result.dynamic_share},
                        {"mean", result.dynamic_share_mean},
                        {"max", result.dynamic_share_max}};
  core::writeFileAtomically(dir + "/scene.json", j.dump(2) + "\n");
  return result;
}

}  // namespace tessera::synth
