#include "experiments/segment_evaluation.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "datasets/tum_trajectory.h"
#include "slam/core/error.h"

namespace tessera::experiments {

namespace fs = std::filesystem;

namespace {

// An object moves in a frame pair when its egocentric motion differs from the camera's by more
// than this: below it no motion cue can tell it from the background (docs/plane-metrics.md).
constexpr double kMovingTranslation = 0.001;  // m
constexpr double kMovingRotationDeg = 0.1;
// A moving body's prior counts as precise when its largest translation standard deviation is
// below this (the 2 cm target): single far faces get 10-50 cm and are reported apart.
constexpr double kPreciseSigma = 0.02;  // m
// chi-square 6 dof, 99.9 %: a prior is consistent with the truth below it.
constexpr double kChi2Gate = 22.46;

double consistentShare(const std::vector<double>& chi2) {
  int n = 0, ok = 0;
  for (double c : chi2) {
    if (!std::isfinite(c)) continue;
    ++n;
    ok += c < kChi2Gate ? 1 : 0;
  }
  return n ? static_cast<double>(ok) / n : std::numeric_limits<double>::quiet_NaN();
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

double ratio(int a, int b) {
  return b ? static_cast<double>(a) / b : std::numeric_limits<double>::quiet_NaN();
}

// JSON has no NaN: null instead.
nlohmann::ordered_json num(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

core::Vec3 vec3(const nlohmann::json& j, const std::string& file) {
  if (!j.is_array() || j.size() != 3) throw core::InputError(file, "expected a 3-vector");
  return core::Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

}  // namespace

bool SyntheticGroundTruth::available(const std::string& dir) {
  return fs::is_regular_file(fs::path(dir) / "scene.json") &&
         fs::is_directory(fs::path(dir) / "surfaces") && fs::is_directory(fs::path(dir) / "masks");
}

SyntheticGroundTruth::SyntheticGroundTruth(const std::string& dir) : dir_(dir) {
  const std::string file = (fs::path(dir) / "scene.json").string();
  std::ifstream in(file);
  if (!in) throw core::InputError(file, "cannot open");
  nlohmann::json j;
  try {
    in >> j;
    for (const auto& inst : j.at("instances")) {
      const int id = inst.at("id").get<int>();
      const std::string kind = inst.at("kind").get<std::string>();
      if (kind == "person") persons_[id] = true;
      if (kind == "planar_rigid" && inst.contains("trajectory") && inst["trajectory"].is_string()) {
        const std::string t = (fs::path(dir) / inst["trajectory"].get<std::string>()).string();
        if (fs::is_regular_file(t)) objects_[id] = datasets::readTumTrajectory(t);
      }
    }
    std::map<int, eval::FacePlane> planes;
    for (const auto& s : j.at("surfaces")) {
      Surface f;
      const int id = s.at("id").get<int>();
      f.instance = s.at("instance_id").get<int>();
      f.object_frame = s.at("frame").get<std::string>() == "object";
      f.n = vec3(s.at("n"), file).normalized();
      f.d = s.at("d").get<double>();
      f.name = s.value("owner", std::string("?")) + ":" + s.value("face", std::string("?"));
      surfaces_[id] = f;
      planes[id] = {f.instance, f.n, f.d};
    }
    coplanar_ = eval::mergeCoplanarFaces(planes);
    lenient_ = eval::mergeCoplanarFaces(planes, 5.0, 0.03);
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(file, std::string("malformed scene.json: ") + e.what());
  }
}

std::optional<core::SE3> SyntheticGroundTruth::objectPose(int id, double stamp) const {
  const auto it = objects_.find(id);
  if (it == objects_.end() || it->second.empty()) return std::nullopt;
  const auto k = it->second.closestIndexWithin(stamp, 1e-3);
  if (!k) return std::nullopt;
  return it->second[*k].pose;
}

std::map<int, core::Vec3> SyntheticGroundTruth::cameraNormals(const core::SE3& camera,
                                                              double stamp) const {
  std::map<int, core::Vec3> out;
  std::map<int, std::optional<core::SE3>> poses;
  for (const auto& [id, s] : surfaces_) {
    core::Vec3 n_world = s.n;
    if (s.object_frame) {
      auto it = poses.find(s.instance);
      if (it == poses.end()) it = poses.emplace(s.instance, objectPose(s.instance, stamp)).first;
      if (!it->second) continue;
      n_world = it->second->rotation() * s.n;
    }
    out[id] = camera.rotation().transpose() * n_world;
  }
  return out;
}

void SyntheticGroundTruth::loadLabels(const std::string& rgb_path, cv::Mat* masks,
                                      cv::Mat* surfaces) const {
  const std::string name = fs::path(rgb_path).filename().string();
  const std::pair<const char*, cv::Mat*> wanted[2] = {{"masks", masks}, {"surfaces", surfaces}};
  for (const auto& [folder, image] : wanted) {
    const std::string path = (fs::path(dir_) / folder / name).string();
    *image = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (image->empty()) throw core::InputError(path, "missing or unreadable label image");
    if (image->type() != CV_16UC1) throw core::InputError(path, "expected a 16-bit label PNG");
  }
}

SegmentEvaluator::SegmentEvaluator(std::shared_ptr<const SyntheticGroundTruth> gt, int width,
                                   int height)
    : gt_(std::move(gt)) {
  // Issue 4's 3000 px is at VGA; other sizes scale with the area, as the segmenter's minimum.
  options_.min_face_pixels =
      static_cast<int>(std::lround(3000.0 * width * height / (640.0 * 480.0)));
}

nlohmann::ordered_json SegmentEvaluator::addFrame(double stamp, const std::string& rgb_path,
                                                  const cv::Mat& depth, const core::SE3& camera,
                                                  const segment::FrameSegmentation& s,
                                                  const motion::PlaneAssociation* association,
                                                  const motion::MultimotionResult* multimotion) {
  const int P = static_cast<int>(s.planes.size());
  std::vector<int> pixels(P);
  for (int i = 0; i < P; ++i) pixels[i] = s.planes[i].pixels;
  nlohmann::ordered_json j;
  eval::PlaneFrameEvaluation e;
  if (!gt_) {
    // A static real sequence: every plane is background (label 0).
    e.majority_instance.assign(P, 0);
    e.majority_face.assign(P, -1);
    ++frames_;
  } else {
    cv::Mat masks, surfaces;
    gt_->loadLabels(rgb_path, &masks, &surfaces);
    std::vector<core::Vec3> normals(P);
    for (int i = 0; i < P; ++i) normals[i] = s.planes[i].normal;
    const std::map<int, core::Vec3> face_normals = gt_->cameraNormals(camera, stamp);
    cv::Mat plane_labels = s.segment_labels.clone();  // super-pixels -> -1
    plane_labels.setTo(-1, s.segment_labels >= P);
    e = eval::evaluatePlaneFrame(plane_labels, P, surfaces, masks, depth, options_, normals,
                                 face_normals, gt_->coplanarGroups());
    const eval::PlaneFrameEvaluation lenient =
        eval::evaluatePlaneFrame(plane_labels, P, surfaces, masks, depth, options_, normals,
                                 face_normals, gt_->lenientGroups());
    lenient_faces_ += lenient.large_faces;
    lenient_found_ += lenient.found_large_faces;
    lenient_correct_ += lenient.correct_planes;
    pure_planes_ += e.pure_planes;
    ++frames_;
    planes_ += e.planes;
    correct_planes_ += e.correct_planes;
    large_faces_ += e.large_faces;
    found_faces_ += e.found_large_faces;
    straddling_ += static_cast<int>(e.straddling.size());
    frames_with_straddling_ += e.straddling.empty() ? 0 : 1;
    normal_errors_.insert(normal_errors_.end(), e.normal_errors_deg.begin(),
                          e.normal_errors_deg.end());
    for (int f : e.missed_faces) {
      const auto it = gt_->surfaces().find(f);
      ++missed_by_face_[it == gt_->surfaces().end() ? std::to_string(f) : it->second.name];
    }

    j["planes"] = e.planes;
    j["correct_planes"] = e.correct_planes;
    j["large_faces"] = e.large_faces;
    j["found_large_faces"] = e.found_large_faces;
    j["missed_faces"] = e.missed_faces;
    j["straddling_planes"] = e.straddling;
    j["face_of_plane"] = e.majority_face;
    j["instance_of_plane"] = e.majority_instance;
    j["mean_normal_error_deg"] = num(mean(e.normal_errors_deg));

    if (association && !prev_faces_.empty()) {
      const eval::AssociationCounts a =
          eval::evaluateAssociation(association->prev_of_cur, prev_faces_, e.majority_face);
      association_ += a;
      j["association"] = {{"matches", a.matches},
                          {"correct", a.correct},
                          {"matchable", a.matchable},
                          {"unmapped", a.unmapped}};
    }
  }

  if (multimotion && prev_camera_) {
    // GT motion labels of the planes: an instance that does not move in this pair is static.
    const core::SE3 cam_motion = prev_camera_->inverse() * camera;
    std::map<int, std::optional<core::SE3>> ego;  // instance -> GT egocentric motion
    auto egoOf = [&](int inst) -> const std::optional<core::SE3>& {
      auto it = ego.find(inst);
      if (it != ego.end()) return it->second;
      std::optional<core::SE3> T;
      const auto o0 = gt_->objectPose(inst, prev_stamp_), o1 = gt_->objectPose(inst, stamp);
      if (o0 && o1) T = eval::egocentricMotion(*prev_camera_, camera, *o0, *o1);
      return ego.emplace(inst, T).first->second;
    };
    std::vector<int> labels(P, -1);
    for (int i = 0; i < P; ++i) {
      const int inst = e.majority_instance[i];
      if (inst <= 0) {
        labels[i] = inst;  // 0 static, -1 unknown
      } else if (gt_->isPerson(inst)) {
        labels[i] = inst;
      } else if (const auto& T = egoOf(inst); T) {
        const eval::MotionError d = eval::motionError(*T, cam_motion);
        labels[i] =
            d.translation > kMovingTranslation || d.rotation_deg > kMovingRotationDeg ? inst : 0;
      }
    }
    std::vector<bool> eligible(P, false);
    for (int i = 0; i < P && i < static_cast<int>(multimotion->planes.size()); ++i) {
      eligible[i] = multimotion->planes[i].status == motion::PlaneMotionStatus::kMeasured;
    }
    nlohmann::ordered_json own = nlohmann::ordered_json::array();
    for (int i = 0; i < P && i < static_cast<int>(multimotion->planes.size()); ++i) {
      if (!eligible[i] || labels[i] < 0 || (labels[i] > 0 && gt_->isPerson(labels[i]))) continue;
      const std::optional<core::SE3> T = labels[i] == 0 ? cam_motion : egoOf(labels[i]);
      if (!T) continue;
      const bool is_static = labels[i] == 0;
      const eval::MotionError d = eval::motionError(multimotion->planes[i].own_T, *T);
      (is_static ? own_static_t_ : own_moving_t_).push_back(d.translation);
      (is_static ? own_static_r_ : own_moving_r_).push_back(d.rotation_deg);
      own.push_back({{"plane", i},
                     {"label", labels[i]},
                     {"matches", multimotion->planes[i].matches},
                     {"error_m", d.translation},
                     {"error_deg", d.rotation_deg}});
      if (const auto& D = multimotion->planes[i].dense; D) {
        const eval::MotionError dd = eval::motionError(D->T, *T);
        own.back()["dense_error_m"] = dd.translation;
        own.back()["dense_error_deg"] = dd.rotation_deg;
        own.back()["dense_chi2"] = num(eval::motionChi2(D->T, D->covariance, *T));
        (is_static ? dense_static_t_ : dense_moving_t_).push_back(dd.translation);
      }
    }
    j["plane_motions"] = own;
    const eval::RigidBodyCounts rb =
        eval::evaluateRigidBodies(multimotion->body_of_plane, labels, eligible);
    bodies_ += rb;
    // Motion priors: the static body (label 0 with most static pixels) vs the camera motion,
    // every moving body vs its instance's egocentric motion.
    int static_body = -1;
    long static_px = -1;
    nlohmann::ordered_json bj = nlohmann::ordered_json::array();
    for (std::size_t b = 0; b < multimotion->bodies.size(); ++b) {
      const motion::RigidBody& body = multimotion->bodies[b];
      const int label = eval::bodyLabel(body.planes, labels, pixels);
      nlohmann::ordered_json entry = {{"body", b}, {"label", label}};
      if (label == 0) {
        long px = 0;
        for (int p : body.planes) px += labels[p] == 0 ? pixels[p] : 0;
        if (px > static_px) static_px = px, static_body = static_cast<int>(b);
      } else if (label > 0) {
        const auto& T = egoOf(label);
        if (T) {
          const eval::MotionError d = eval::motionError(body.prior.T, *T);
          const double chi2 = eval::motionChi2(body.prior.T, body.prior.covariance, *T);
          entry["chi2"] = num(chi2);
          ++moving_bodies_;
          if (body.prior.reliable) {
            moving_t_.push_back(d.translation);
            moving_r_.push_back(d.rotation_deg);
            moving_chi2_.push_back(chi2);
            const eval::MotionError dr =
                eval::motionError(body.prior.dense_T.value_or(body.prior.T), *T);
            refined_moving_t_.push_back(dr.translation);
            refined_moving_r_.push_back(dr.rotation_deg);
            entry["refined_error_m"] = dr.translation;
            const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(
                body.prior.covariance.topLeftCorner<3, 3>());
            if (std::sqrt(es.eigenvalues().maxCoeff()) < kPreciseSigma) {
              precise_t_.push_back(d.translation);
              precise_r_.push_back(d.rotation_deg);
              refined_precise_t_.push_back(dr.translation);
              refined_precise_r_.push_back(dr.rotation_deg);
            }
          } else {
            ++moving_bodies_unreliable_;
          }
          entry["error_m"] = d.translation;
          entry["error_deg"] = d.rotation_deg;
        }
      }
      bj.push_back(entry);
    }
    if (static_body >= 0) {
      const motion::RigidBodyPrior& prior = multimotion->bodies[static_body].prior;
      const eval::MotionError d = eval::motionError(prior.T, cam_motion);
      static_chi2_.push_back(eval::motionChi2(prior.T, prior.covariance, cam_motion));
      static_t_.push_back(d.translation);
      static_r_.push_back(d.rotation_deg);
      const eval::MotionError dr = eval::motionError(prior.dense_T.value_or(prior.T), cam_motion);
      refined_static_t_.push_back(dr.translation);
      refined_static_r_.push_back(dr.rotation_deg);
      j["static_body"] = {
          {"body", static_body}, {"error_m", d.translation}, {"error_deg", d.rotation_deg}};
    } else {
      ++static_bodies_missing_;
    }
    j["bodies"] = bj;
    j["plane_labels"] = labels;
    j["rigid_bodies"] = {{"purity", num(rb.purity())},
                         {"moving_groups", rb.moving_groups},
                         {"complete_groups", rb.complete_groups},
                         {"completeness", num(rb.completeness())},
                         {"static_share", num(rb.staticShare())}};
  }
  prev_faces_ = e.majority_face;
  prev_camera_ = camera;
  prev_stamp_ = stamp;
  return j;
}

nlohmann::ordered_json SegmentEvaluator::summary() const {
  nlohmann::ordered_json j;
  j["frames"] = frames_;
  j["min_face_pixels"] = options_.min_face_pixels;
  j["planes"] = {{"recall", num(ratio(found_faces_, large_faces_))},
                 {"precision", num(ratio(correct_planes_, planes_))},
                 {"large_faces", large_faces_},
                 {"found_large_faces", found_faces_},
                 {"planes", planes_},
                 {"correct_planes", correct_planes_},
                 {"pure_planes", pure_planes_},
                 {"precision_pure", num(ratio(pure_planes_, planes_))},
                 {"lenient_recall", num(ratio(lenient_found_, lenient_faces_))},
                 {"lenient_precision", num(ratio(lenient_correct_, planes_))},
                 {"lenient_large_faces", lenient_faces_},
                 {"mean_normal_error_deg", num(mean(normal_errors_))},
                 {"median_normal_error_deg", num(median(normal_errors_))},
                 {"straddling_planes", straddling_},
                 {"frames_with_straddling", frames_with_straddling_}};
  j["association"] = {{"precision", num(association_.precision())},
                      {"recall", num(association_.recall())},
                      {"matches", association_.matches},
                      {"correct", association_.correct},
                      {"matchable", association_.matchable},
                      {"unmapped", association_.unmapped}};
  j["rigid_bodies"] = {{"purity", num(bodies_.purity())},
                       {"pure_bodies", bodies_.pure_bodies},
                       {"bodies", bodies_.bodies},
                       {"completeness", num(bodies_.completeness())},
                       {"moving_groups", bodies_.moving_groups},
                       {"complete_groups", bodies_.complete_groups},
                       {"static_share", num(bodies_.staticShare())}};
  j["static_body"] = {{"frames", static_t_.size()},
                      {"missing", static_bodies_missing_},
                      {"median_error_m", num(median(static_t_))},
                      {"median_error_deg", num(median(static_r_))},
                      {"p90_error_m", num(quantile(static_t_, 0.9))},
                      {"p90_error_deg", num(quantile(static_r_, 0.9))},
                      {"consistent_share", num(consistentShare(static_chi2_))},
                      {"refined_median_error_m", num(median(refined_static_t_))},
                      {"refined_median_error_deg", num(median(refined_static_r_))}};
  j["moving_bodies"] = {{"bodies", moving_bodies_},
                        {"unreliable", moving_bodies_unreliable_},
                        {"median_error_m", num(median(moving_t_))},
                        {"median_error_deg", num(median(moving_r_))},
                        {"p90_error_m", num(quantile(moving_t_, 0.9))},
                        {"p90_error_deg", num(quantile(moving_r_, 0.9))},
                        {"consistent_share", num(consistentShare(moving_chi2_))},
                        {"precise", precise_t_.size()},
                        {"precise_median_error_m", num(median(precise_t_))},
                        {"precise_median_error_deg", num(median(precise_r_))},
                        {"refined_median_error_m", num(median(refined_moving_t_))},
                        {"refined_median_error_deg", num(median(refined_moving_r_))},
                        {"refined_precise_median_error_m", num(median(refined_precise_t_))},
                        {"refined_precise_median_error_deg", num(median(refined_precise_r_))}};
  j["plane_motions"] = {{"static_planes", own_static_t_.size()},
                        {"static_median_error_m", num(median(own_static_t_))},
                        {"static_median_error_deg", num(median(own_static_r_))},
                        {"moving_planes", own_moving_t_.size()},
                        {"moving_median_error_m", num(median(own_moving_t_))},
                        {"moving_median_error_deg", num(median(own_moving_r_))},
                        {"moving_p90_error_m", num(quantile(own_moving_t_, 0.9))},
                        {"dense_static_median_error_m", num(median(dense_static_t_))},
                        {"dense_moving_median_error_m", num(median(dense_moving_t_))}};
  nlohmann::ordered_json missed = nlohmann::ordered_json::object();
  for (const auto& [name, n] : missed_by_face_) missed[name] = n;
  j["missed_faces"] = missed;
  return j;
}

std::string SegmentEvaluator::report() const {
  std::string s;
  s += fmt::format(
      "planes: recall {:.3f} ({}/{} faces >= {} px), precision {:.3f} ({}/{}), normal error "
      "mean {:.2f} deg, straddling {} planes in {} frames\n",
      ratio(found_faces_, large_faces_), found_faces_, large_faces_, options_.min_face_pixels,
      ratio(correct_planes_, planes_), correct_planes_, planes_, mean(normal_errors_), straddling_,
      frames_with_straddling_);
  s += fmt::format("association: precision {:.3f} ({}/{}), recall {:.3f} ({}/{})\n",
                   association_.precision(), association_.correct, association_.matches,
                   association_.recall(), association_.correct, association_.matchable);
  s += fmt::format(
      "rigid bodies: purity {:.3f}, completeness {:.3f} ({}/{} moving groups complete), static "
      "share {:.3f}\n",
      bodies_.purity(), bodies_.completeness(), bodies_.complete_groups, bodies_.moving_groups,
      bodies_.staticShare());
  s += fmt::format(
      "static body vs camera: median {:.2f} mm {:.3f} deg ({} frames, {} without); moving "
      "bodies: median {:.2f} mm {:.3f} deg ({} reliable of {})\n",
      1000 * median(static_t_), median(static_r_), static_t_.size(), static_bodies_missing_,
      1000 * median(moving_t_), median(moving_r_), moving_t_.size(), moving_bodies_);
  s += fmt::format(
      "dense-refined body motions: static median {:.2f} mm {:.3f} deg; moving median {:.2f} mm "
      "{:.3f} deg\n",
      1000 * median(refined_static_t_), median(refined_static_r_), 1000 * median(refined_moving_t_),
      median(refined_moving_r_));
  s += fmt::format(
      "plane motions (measured planes' own): static median {:.2f} mm {:.3f} deg ({}), moving "
      "median {:.2f} mm {:.3f} deg ({})\n",
      1000 * median(own_static_t_), median(own_static_r_), own_static_t_.size(),
      1000 * median(own_moving_t_), median(own_moving_r_), own_moving_t_.size());
  return s;
}

}  // namespace tessera::experiments
