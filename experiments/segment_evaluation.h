#pragma once
// `tessera segment --evaluate`: stages 1-4 of every frame scored against the ground truth of a
// `tessera synth` sequence (surfaces/, masks/, scene.json, groundtruth.txt, objects/<id>.txt)
// with the label-image metrics of eval/plane_metrics.h. The engine results are turned into
// plain vectors here (eval never sees engine types). Rules in docs/plane-metrics.md.
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/plane_metrics.h"
#include "slam/core/se3.h"
#include "slam/core/trajectory.h"
#include "slam/motion/multimotion.h"
#include "slam/motion/plane_association.h"
#include "slam/segment/frame_segmentation.h"

namespace tessera::experiments {

/// Ground truth of a synthetic sequence (scene.json and trajectories), loaded once.
class SyntheticGroundTruth {
 public:
  /// True if `dir` has scene.json, surfaces/ and masks/.
  static bool available(const std::string& dir);
  /// Throws core::InputError naming the file for a missing or malformed scene.json/trajectory.
  explicit SyntheticGroundTruth(const std::string& dir);

  struct Surface {
    int instance = 0;
    bool object_frame = false;  ///< plane in the moving object's frame, else in the world
    core::Vec3 n = core::Vec3::UnitZ();
    double d = 0;
    std::string name;  ///< owner:face, for reports
  };
  const std::map<int, Surface>& surfaces() const { return surfaces_; }
  const std::map<int, int>& coplanarGroups() const { return coplanar_; }
  /// Coarser groups (5 deg, 3 cm): stacked boxes twisted by a few degrees, whose faces PEAC's
  /// merge threshold cannot separate at 2-4 m; the lenient recall scores them as one face.
  const std::map<int, int>& lenientGroups() const { return lenient_; }
  /// Camera-frame normals of every surface at a camera pose and stamp (object faces need the
  /// object's pose at that stamp; faces of objects without one are left out).
  std::map<int, core::Vec3> cameraNormals(const core::SE3& camera, double stamp) const;
  /// Object-to-world pose of instance `id` at `stamp` (within 1 ms), if it has a trajectory.
  std::optional<core::SE3> objectPose(int id, double stamp) const;
  bool isPerson(int id) const { return persons_.count(id) > 0; }
  /// Reads masks/<name> and surfaces/<name> (CV_16UC1) of the frame whose rgb file is `rgb_path`.
  void loadLabels(const std::string& rgb_path, cv::Mat* masks, cv::Mat* surfaces) const;

 private:
  std::string dir_;
  std::map<int, Surface> surfaces_;
  std::map<int, int> coplanar_, lenient_;
  std::map<int, core::Trajectory> objects_;
  std::map<int, bool> persons_;
};

/// Accumulates the metrics of consecutive frames and writes metrics.json.
class SegmentEvaluator {
 public:
  /// `gt` null: a static real sequence with ground-truth camera poses only; every plane counts
  /// as background (rigid-body static share and the static body's motion error only).
  SegmentEvaluator(std::shared_ptr<const SyntheticGroundTruth> gt, int width, int height);

  /// One frame. `association`/`multimotion` are null for the first frame (or without motion).
  /// `camera` is the GT camera-to-world pose of the frame. Returns the frame's JSON entry.
  nlohmann::ordered_json addFrame(double stamp, const std::string& rgb_path, const cv::Mat& depth,
                                  const core::SE3& camera, const segment::FrameSegmentation& s,
                                  const motion::PlaneAssociation* association,
                                  const motion::MultimotionResult* multimotion);

  /// Totals, medians and means over all frames added.
  nlohmann::ordered_json summary() const;
  /// Multi-line text for the terminal.
  std::string report() const;

 private:
  std::shared_ptr<const SyntheticGroundTruth> gt_;
  eval::PlaneMetricOptions options_;
  // Previous frame, for the association and the GT motions.
  std::vector<int> prev_faces_;
  std::optional<core::SE3> prev_camera_;
  double prev_stamp_ = 0;
  // Totals.
  int frames_ = 0, planes_ = 0, correct_planes_ = 0, large_faces_ = 0, found_faces_ = 0;
  int pure_planes_ = 0, lenient_faces_ = 0, lenient_found_ = 0, lenient_correct_ = 0;
  int straddling_ = 0, frames_with_straddling_ = 0;
  std::vector<double> normal_errors_;
  eval::AssociationCounts association_;
  eval::RigidBodyCounts bodies_;
  std::vector<double> static_t_, static_r_, moving_t_, moving_r_;
  std::vector<double> static_chi2_, moving_chi2_;
  std::vector<double> precise_t_, precise_r_;  // moving bodies with translation sigma < 2 cm
  // Stage 3 alone: every measured plane's own motion (PlaneMotion::own_T) against the GT
  // motion of its instance (the camera's for static planes).
  std::vector<double> own_static_t_, own_static_r_, own_moving_t_, own_moving_r_;
  std::vector<double> dense_static_t_, dense_moving_t_;  // the same planes' dense motions alone
  // The bodies' dense-refined motions (RigidBodyPrior::dense_T, else T) beside their priors.
  std::vector<double> refined_static_t_, refined_static_r_, refined_moving_t_, refined_moving_r_;
  std::vector<double> refined_precise_t_, refined_precise_r_;
  int static_bodies_missing_ = 0, moving_bodies_ = 0, moving_bodies_unreliable_ = 0;
  std::map<std::string, int> missed_by_face_;  // for the report: which GT faces are missed
};

}  // namespace tessera::experiments
