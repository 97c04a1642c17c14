#include "datasets/synth/person_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "datasets/synth/seeds.h"
#include "datasets/synth/textures.h"
#include "slam/render/mesh_builders.h"

namespace tessera::synth {

namespace {

using core::Mat3;
using core::SE3;
using core::Vec3;

constexpr double kDeg = M_PI / 180.0;
enum Part : std::size_t {
  kPartTorso,
  kPartPelvis,
  kPartHead,
  kPartHair,
  kPartNeck,
  kPartUpperArm,
  kPartForearm,
  kPartHand,
  kPartThigh,
  kPartShin,
  kPartFoot,
  kPartParts
};

// Proportions as fractions of the standing height (after Winter's anthropometric table,
// rounded): segment lengths and joint heights.
constexpr double kThigh = 0.245, kShin = 0.246, kAnkle = 0.039, kUpperArmLen = 0.186,
                 kForearmLen = 0.146, kHipHalfWidth = 0.05, kShoulderHalfWidth = 0.105,
                 kShoulderAbovePivot = 0.288, kHandLen = 0.05;

Mat3 rotZ(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 rotY(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }

/// Pose of a capsule/ellipsoid whose z axis runs from a to b, centred between them.
SE3 along(const Vec3& a, const Vec3& b) {
  Vec3 z = b - a;
  const double n = z.norm();
  z = n > 1e-9 ? Vec3(z / n) : Vec3(0, 0, 1);
  Vec3 ref = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = (ref - ref.dot(z) * z).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return SE3(R, 0.5 * (a + b));
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

std::shared_ptr<const render::Mesh> finish(render::Mesh m, const cv::Mat& texture) {
  m.texture = texture;
  return std::make_shared<const render::Mesh>(std::move(m));
}

}  // namespace

PersonModel::PersonModel(const Person& person, std::uint64_t seed, double density_scale)
    : person_(person), H_(person.height) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> freq(0.9, 2.6), phase(0.0, 2.0 * M_PI);
  for (std::size_t k = 0; k < gesture_freq_.size(); ++k) {
    gesture_freq_[k] = freq(rng);
    gesture_phase_[k] = phase(rng);
  }
  constexpr double kTile = 0.5;  // metres covered by one repeat of a clothing texture
  const cv::Mat shirt =
      makeTileTexture(person.shirt, deriveSeed(seed, "shirt"), kTile, density_scale);
  const cv::Mat trousers =
      makeTileTexture(person.trousers, deriveSeed(seed, "trousers"), kTile, density_scale);
  const cv::Mat skin = makeTileTexture(TextureSpec{"skin", 0, person.skin},
                                       deriveSeed(seed, "skin"), kTile, density_scale);
  static const char* kHairColours[] = {"#1a1410", "#3b2a1c", "#7a5a34", "#8c8c8c", "#c9a86a"};
  const cv::Mat hair = makeTileTexture(
      TextureSpec{"skin", 0, kHairColours[std::uniform_int_distribution<int>(0, 4)(rng)]},
      deriveSeed(seed, "hair"), kTile, density_scale);
  const cv::Mat shoes = makeTileTexture(TextureSpec{"fabric", 0, "#202020"},
                                        deriveSeed(seed, "shoes"), kTile, density_scale);
  const bool short_sleeves = std::uniform_real_distribution<double>(0, 1)(rng) < 0.4;
  const double H = H_;
  meshes_.resize(kPartParts);
  meshes_[kPartTorso] =
      finish(render::makeEllipsoid({0.068 * H, 0.108 * H, 0.165 * H}, 28, 14, kTile), shirt);
  meshes_[kPartPelvis] =
      finish(render::makeEllipsoid({0.062 * H, 0.098 * H, 0.065 * H}, 24, 12, kTile), trousers);
  meshes_[kPartHead] =
      finish(render::makeEllipsoid({0.05 * H, 0.044 * H, 0.064 * H}, 24, 12, kTile), skin);
  meshes_[kPartHair] =
      finish(render::makeEllipsoid({0.053 * H, 0.047 * H, 0.05 * H}, 24, 12, kTile), hair);
  meshes_[kPartNeck] = finish(render::makeCapsule(0.024 * H, 0.1 * H, 16, 4, kTile), skin);
  meshes_[kPartUpperArm] =
      finish(render::makeCapsule(0.025 * H, (kUpperArmLen + 0.05) * H, 16, 4, kTile), shirt);
  meshes_[kPartForearm] =
      finish(render::makeCapsule(0.021 * H, (kForearmLen + 0.042) * H, 16, 4, kTile),
             short_sleeves ? skin : shirt);
  meshes_[kPartHand] =
      finish(render::makeEllipsoid({0.024 * H, 0.014 * H, kHandLen * H}, 16, 8, kTile), skin);
  meshes_[kPartThigh] =
      finish(render::makeCapsule(0.038 * H, (kThigh + 0.076) * H, 18, 4, kTile), trousers);
  meshes_[kPartShin] =
      finish(render::makeCapsule(0.029 * H, (kShin + 0.058) * H, 16, 4, kTile), trousers);
  meshes_[kPartFoot] =
      finish(render::makeEllipsoid({0.07 * H, 0.028 * H, 0.024 * H}, 16, 8, kTile), shoes);
}

double PersonModel::shoulderHeight() const {
  return (kAnkle + kThigh + kShin + 0.03 + kShoulderAbovePivot) * H_;
}
double PersonModel::handLength() const { return 2.0 * kHandLen * H_; }
std::size_t PersonModel::handMesh() { return kPartHand; }
std::size_t PersonModel::footMesh() { return kPartFoot; }

std::vector<BodyPart> PersonModel::pose(const BodyMotion& m) const {
  const double H = H_, G = person_.gesture;
  const double L_th = kThigh * H, L_sh = kShin * H, L_ua = kUpperArmLen * H, L_fa = kForearmLen * H;
  auto g = [&](std::size_t k) { return std::sin(gesture_freq_[k] * m.t + gesture_phase_[k]); };
  auto g01 = [&](std::size_t k) { return 0.5 + 0.5 * g(k); };
  const bool sit = person_.posture == "sit";
  double lean = 0.0, twist = 0.0, head_yaw = 0.0, head_pitch = 0.0, hip_z = 0.0;
  std::array<double, 2> hip{}, knee{}, shoulder{}, elbow{};
  if (sit) {
    double lowest = 0.0;
    for (int i = 0; i < 2; ++i) {
      hip[i] = (88.0 - 4.0 * G * g01(static_cast<std::size_t>(i))) * kDeg;
      knee[i] = hip[i];  // shins stay vertical
      lowest = std::max(lowest, L_th * std::cos(hip[i]) + L_sh);
    }
    hip_z = kAnkle * H + lowest;  // feet on the floor (seat top ~0.25 H: sittingSeatHeight)
    lean = (4.0 + 6.0 * G * g(0)) * kDeg;
    twist = 12.0 * G * g(1) * kDeg;
    head_yaw = 30.0 * G * g(2) * kDeg;
    head_pitch = 8.0 * G * g(3) * kDeg;
    // Forearms between resting forward (lap, armrest) and raised in a gesture.
    shoulder = {(15.0 + 20.0 * G * g01(4)) * kDeg, (12.0 + 20.0 * G * g01(5)) * kDeg};
    elbow = {(55.0 + 35.0 * G * g01(5)) * kDeg, (60.0 + 35.0 * G * g01(0)) * kDeg};
  } else {
    const double phase = 2.0 * M_PI * m.distance / (0.8 * H);
    const double a = smoothstep(m.speed / 0.6);
    double lowest = 0.0;
    for (int i = 0; i < 2; ++i) {
      const double ph = phase + i * M_PI;
      hip[i] = a * 25.0 * kDeg * std::sin(ph);
      const double c = std::max(0.0, std::cos(ph));
      knee[i] = (4.0 + a * 55.0 * c * c) * kDeg;
      lowest = std::max(lowest, L_th * std::cos(hip[i]) + L_sh * std::cos(hip[i] - knee[i]));
      shoulder[i] = -a * 22.0 * kDeg * std::sin(ph);
      elbow[i] = (12.0 + a * 15.0 * (0.5 + 0.5 * std::sin(ph))) * kDeg;
    }
    hip_z = kAnkle * H + lowest;  // the stance foot touches the floor: the pelvis bobs
    if (person_.posture == "stand") {
      shoulder[0] += 25.0 * G * g01(4) * kDeg;
      shoulder[1] += 15.0 * G * g01(5) * kDeg;
      elbow[0] += 60.0 * G * g01(5) * kDeg;
      elbow[1] += 30.0 * G * g01(0) * kDeg;
      head_yaw = 25.0 * G * g(2) * kDeg;
      head_pitch = 6.0 * G * g(3) * kDeg;
      lean = 3.0 * G * g(1) * kDeg;
    }
    if (m.hands) lean = 10.0 * kDeg;
  }

  std::vector<BodyPart> parts;
  parts.reserve(16);
  auto add = [&](Part p, const SE3& T) { parts.push_back({p, T}); };
  // Legs.
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;  // left = +y
    const Vec3 hj(0, side * kHipHalfWidth * H, hip_z);
    const Vec3 knee_p = hj + L_th * Vec3(std::sin(hip[i]), 0, -std::cos(hip[i]));
    const double shin_a = hip[i] - knee[i];
    const Vec3 ankle_p = knee_p + L_sh * Vec3(std::sin(shin_a), 0, -std::cos(shin_a));
    add(kPartThigh, along(hj, knee_p));
    add(kPartShin, along(knee_p, ankle_p));
    add(kPartFoot, SE3(Mat3::Identity(), ankle_p + Vec3(0.035 * H, 0, -0.012 * H)));
  }
  // Pelvis and torso.
  add(kPartPelvis, SE3(Mat3::Identity(), Vec3(0, 0, hip_z + 0.02 * H)));
  const Vec3 pivot(0, 0, hip_z + 0.03 * H);
  const Mat3 Rt = rotZ(twist) * rotY(lean);
  add(kPartTorso, SE3(Rt, pivot + Rt * Vec3(0, 0, 0.15 * H)));
  add(kPartNeck, SE3(Rt, pivot + Rt * Vec3(0, 0, 0.32 * H)));
  const Mat3 Rh = Rt * rotZ(head_yaw) * rotY(head_pitch);
  const Vec3 head_c = pivot + Rt * Vec3(0, 0, 0.335 * H) + Rh * Vec3(0, 0, 0.064 * H);
  add(kPartHead, SE3(Rh, head_c));
  add(kPartHair, SE3(Rh, head_c + Rh * Vec3(-0.01 * H, 0, 0.022 * H)));
  // Arms.
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    const Vec3 s = pivot + Rt * Vec3(0, side * kShoulderHalfWidth * H, kShoulderAbovePivot * H);
    Vec3 e, w;
    if (m.hands) {
      const Vec3 target = (*m.hands)[static_cast<std::size_t>(i)];
      const Vec3 st = target - s;
      const double d = st.norm();
      const Vec3 u = st / std::max(d, 1e-9);
      if (d >= L_ua + L_fa - 1e-9) {
        e = s + L_ua * u;
        w = s + (L_ua + L_fa) * u;
      } else {
        const double ca =
            std::clamp((L_ua * L_ua + d * d - L_fa * L_fa) / (2 * L_ua * d), -1.0, 1.0);
        Vec3 perp = Vec3(0, side * 0.3, -1.0);  // elbows down and a little out
        perp = (perp - perp.dot(u) * u).normalized();
        e = s + L_ua * (ca * u + std::sqrt(1 - ca * ca) * perp);
        w = target;
      }
    } else {
      const double abd = 0.08;
      e = s +
          L_ua *
              (Rt * Vec3(std::sin(shoulder[i]), side * abd, -std::cos(shoulder[i]))).normalized();
      const double f = shoulder[i] + elbow[i];
      w = e + L_fa * (Rt * Vec3(std::sin(f), side * abd, -std::cos(f))).normalized();
    }
    add(kPartUpperArm, along(s, e));
    add(kPartForearm, along(e, w));
    // Pushing palms point straight ahead onto the face; otherwise hands follow the forearm.
    const Vec3 dir = m.hands ? Vec3::UnitX() : Vec3((w - e).normalized());
    add(kPartHand, along(w, w + 2.0 * kHandLen * H * dir));
  }
  return parts;
}

}  // namespace tessera::synth
