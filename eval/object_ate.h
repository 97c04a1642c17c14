#pragma once
// ATE of estimated object trajectories against ground-truth ones, with the Co-Fusion anchoring
// and the seed paper's split into continuously tracked parts (docs/EVALUATION.md, "Object
// trajectories"; the rules chosen where the papers are silent are in docs/labels.md).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "eval/ate.h"
#include "eval/frame_visibility.h"
#include "slam/core/trajectory.h"

namespace tessera::eval {

struct ObjectAteInput {
  core::Trajectory gt_camera;  ///< camera-to-world, ground-truth world
  /// Camera-to-world in the estimate's world; its stamps are the frames of the run.
  core::Trajectory est_camera;
  std::map<int, core::Trajectory> gt_objects;   ///< object-to-world, ground-truth world
  std::map<int, core::Trajectory> est_objects;  ///< object-to-world, the estimate's world
  std::map<int, int> est_to_gt;  ///< which ground-truth object each estimated object is
  /// Per-frame visible GT ids, ascending by stamp. Empty: visibility unknown, every frame counts
  /// as visible for the tracked fraction.
  std::vector<FrameVisibility> visibility;
};

struct ObjectAteOptions {
  /// Alignment of each part after anchoring. kSE3 (default, as evaluate_ate.py): the estimate's
  /// world is arbitrary, so it is fitted per part (a part of fewer than min_alignment_poses pairs
  /// instead maps the estimate's world onto the ground truth's with the camera poses of the
  /// reference frame, GTCam(f) * EstCam(f)^-1, then aligns nothing). kNone: the estimate's world
  /// is taken to be the ground-truth world (runs seeded with ground truth), no alignment at all.
  /// kSim3 is refused: a scale would hide the size error the metric is meant to show.
  AlignMode align = AlignMode::kSE3;
  /// Minimum associated pairs for the SE(3) fit of a part: 3, because fewer points leave the
  /// rotation undetermined and the fit would absorb the error entirely.
  std::size_t min_alignment_poses = 3;
  /// Max |dt| (s) associating stamps across trajectories and with the visibility frames: 0.02,
  /// the TUM associate.py default used by every other metric here.
  double max_difference = 0.02;
  /// Two stamps closer than this (s) are the same frame when looking for gaps between an
  /// object's consecutive poses: 1e-4, far below any frame interval and above the rounding of
  /// stamps written with 6 decimals.
  double same_frame_tolerance = 1e-4;
  /// The ground-truth object moves in a frame when its position changed by more than this (m)
  /// since the previous frame: 1 mm, above the noise of motion-capture ground truth.
  double moving_translation = 0.001;
  /// ... or its orientation by more than this (deg): 0.1 deg, same reason.
  double moving_rotation_deg = 0.1;
};

/// One continuously tracked part of an estimated object trajectory.
struct ObjectAtePart {
  double first_stamp = 0.0;
  double last_stamp = 0.0;
  std::size_t poses = 0;         ///< estimated poses in the part
  bool evaluated = false;        ///< false when no reference frame or no GT pair was found
  std::string note;              ///< why it was not evaluated
  double reference_stamp = 0.0;  ///< frame f of the anchoring
  core::SE3 anchor;              ///< C = EstObj(f)^-1 EstCam(f) GTCam(f)^-1 GTObj(f)
  /// "se3", "none", or "camera" (fewer than min_alignment_poses pairs, see ObjectAteOptions).
  std::string alignment;
  AteResult ate;  ///< against the ground-truth object trajectory, TUM rules
};

/// The result for one matched estimated object.
struct ObjectAteEntry {
  int est_id = 0;
  int gt_id = 0;
  std::vector<ObjectAtePart> parts;
  std::size_t evaluated_parts = 0;
  double max_rmse = 0.0;                  ///< max ATE RMSE over evaluated parts (m), NaN when none
  std::size_t tracked_frames = 0;         ///< visible-and-moving frames with an estimated pose
  std::size_t visible_moving_frames = 0;  ///< frames where the GT object is visible and moving
  double tracked_fraction = 0.0;          ///< the ratio of the two, NaN when the denominator is 0
};

struct ObjectAteResult {
  std::vector<ObjectAteEntry> objects;  ///< ascending by gt id, then est id
  std::vector<int> unmatched_gt;        ///< GT objects no estimate was matched to
};

/// Object ATE of every matched estimate. Throws core::ParameterError for a matching that names
/// an id without a trajectory, kSim3, or an empty estimated camera trajectory.
ObjectAteResult computeObjectAte(const ObjectAteInput& in, const ObjectAteOptions& opt = {});

/// Splits an object trajectory into the parts where it is continuously tracked: a new part
/// starts after a camera frame (a stamp of `frames`) that lies strictly between two consecutive
/// object poses. Object poses between the same two frames are never split.
std::vector<core::Trajectory> splitTrackedParts(const core::Trajectory& object,
                                                const core::Trajectory& frames,
                                                double same_frame_tolerance = 1e-4);

/// The anchor C = EstObj(f)^-1 * EstCam(f) * GTCam(f)^-1 * GTObj(f) of Co-Fusion's evaluation.
core::SE3 coFusionAnchor(const core::SE3& est_object, const core::SE3& est_camera,
                         const core::SE3& gt_camera, const core::SE3& gt_object);

}  // namespace tessera::eval
