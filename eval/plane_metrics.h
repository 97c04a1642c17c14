#pragma once
// Quality of a plane segmentation, of plane association between frames and of the grouping of
// planes into rigid bodies against synthetic ground truth (label images only: a per-pixel
// planar-face id image and a per-pixel instance mask, docs/labels.md and docs/synth.md). Usable
// with any plane segmenter: the prediction is a label image of plane indices. Rules and why in
// docs/plane-metrics.md. No engine code: the caller converts its planes and bodies to plain
// vectors.
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "slam/core/se3.h"

namespace tessera::eval {

struct PlaneMetricOptions {
  /// A GT face counts for recall when it has at least this many valid-depth pixels in the frame
  /// (issue 4: 3000 px at VGA; scale it with the image area for other sizes).
  int min_face_pixels = 3000;
  /// A plane and a face match when the IoU of their masks reaches this (issue 4: 0.5). IoU >
  /// 0.5 makes the match unique in both directions.
  double min_iou = 0.5;
  /// A plane straddles two faces when each of two faces that meet at an edge holds at least
  /// this share of the plane's pixels ...
  double straddle_min_share = 0.1;
  /// ... and at least this many pixels: the boundary refinement legitimately leaves strips of a
  /// few hundred pixels along a crease.
  int straddle_min_pixels = 300;
  /// Two faces meet at an edge when their normals differ by more than this (coplanar faces, a
  /// poster on its wall, do not form an edge) ...
  double edge_min_angle_deg = 20.0;
  /// ... and at least this many 4-neighbour pixel pairs join them in the image ...
  int edge_min_pairs = 20;
  /// ... with a depth step below edge_max_gap_abs + edge_max_gap_rel z (with depth given): an
  /// occlusion boundary is not an edge.
  double edge_max_gap_abs = 0.03;
  double edge_max_gap_rel = 0.03;
  /// A plane is assigned to its majority face / instance when that holds at least this share of
  /// its pixels (association and rigid-body metrics); otherwise it maps to none (-1).
  double min_majority_share = 0.5;
  /// A plane is pure when at least this share of its pixels lies on one GT face. A pure plane
  /// with IoU < min_iou is a fragment (a face cut in two by an occluder: no image-connected
  /// segmentation can join the parts), not a wrong plane; reported separately.
  double pure_share = 0.8;
};

/// Per frame: the prediction against the GT faces.
struct PlaneFrameEvaluation {
  int planes = 0;                      ///< predicted planes
  int correct_planes = 0;              ///< with IoU >= min_iou against some GT face (any size)
  int pure_planes = 0;                 ///< with >= pure_share of their pixels on one face
  int large_faces = 0;                 ///< GT faces with >= min_face_pixels valid pixels
  int found_large_faces = 0;           ///< of them, matched by a plane with IoU >= min_iou
  std::vector<int> face_of_plane;      ///< per plane: matched face id (IoU >= min_iou) or -1
  std::vector<double> iou_of_plane;    ///< per plane: its best IoU with any face
  std::vector<int> majority_face;      ///< per plane: face with >= min_majority_share, or -1
  std::vector<int> majority_instance;  ///< per plane: instance with >= min_majority_share, or -1
  std::vector<int> straddling;         ///< planes straddling two faces that meet at an edge
  std::vector<int> missed_faces;       ///< large faces without a match
  /// Per matched plane (face_of_plane >= 0 and both normals known): angle between the normals.
  std::vector<double> normal_errors_deg;
};

/// `planes`: CV_32SC1 plane index per pixel (-1 = none), `num_planes` planes. `faces`:
/// CV_16UC1 or CV_32SC1 GT face id (0 = non-planar). `instances`: CV_16UC1 GT instance id
/// (or empty). `depth`: CV_32FC1 metres (0/NaN invalid), or empty (every pixel valid, no 3D
/// edge test). `plane_normals` (optional, per plane) and `face_normals` (face id -> camera-frame
/// normal) give the normal errors and the edge test (without a face's normal any two adjacent
/// faces form an edge); the sign of the normals is ignored. `coplanar` (face id -> group id,
/// mergeCoplanarFaces): faces of one group that touch in this frame (edge_min_pairs pairs with
/// continuous depth) are scored as one face. Throws core::ParameterError for mismatched sizes
/// or types.
PlaneFrameEvaluation evaluatePlaneFrame(const cv::Mat& planes, int num_planes, const cv::Mat& faces,
                                        const cv::Mat& instances, const cv::Mat& depth,
                                        const PlaneMetricOptions& options,
                                        const std::vector<core::Vec3>& plane_normals = {},
                                        const std::map<int, core::Vec3>& face_normals = {},
                                        const std::map<int, int>& coplanar = {});

/// Plane association between two frames against the faces the planes map to.
struct AssociationCounts {
  int matches = 0;    ///< predicted matches whose both planes map to a face
  int correct = 0;    ///< of them, both planes on the same face
  int unmapped = 0;   ///< predicted matches with a plane that maps to no face (not judged)
  int matchable = 0;  ///< sum over faces of min(#previous planes, #current planes) on it
  AssociationCounts& operator+=(const AssociationCounts& o);
  double precision() const;  ///< correct / matches (NaN without matches)
  double recall() const;     ///< correct / matchable (NaN without matchable planes)
};

/// `prev_of_cur[i]`: previous plane of current plane i, or -1. `face_prev`, `face_cur`: the
/// face of every plane (-1 = none), e.g. PlaneFrameEvaluation::majority_face.
AssociationCounts evaluateAssociation(const std::vector<int>& prev_of_cur,
                                      const std::vector<int>& face_prev,
                                      const std::vector<int>& face_cur);

/// Rigid bodies of one frame against GT motion labels of the planes.
struct RigidBodyCounts {
  int bodies = 0;               ///< bodies with at least one labelled plane
  int pure_bodies = 0;          ///< of them, all labelled planes with one label
  int labelled_planes = 0;      ///< planes with a label, in some body
  int planes_in_majority = 0;   ///< of them, with their body's majority label
  int moving_groups = 0;        ///< moving labels with >= 2 eligible planes
  int complete_groups = 0;      ///< of them, all eligible planes in one body
  double completeness_sum = 0;  ///< sum over moving groups of (largest body share)
  int static_planes = 0;        ///< eligible planes of label 0 ...
  int static_in_largest = 0;    ///< ... in the body holding most of them
  RigidBodyCounts& operator+=(const RigidBodyCounts& o);
  double purity() const;        ///< planes_in_majority / labelled_planes
  double completeness() const;  ///< completeness_sum / moving_groups
  double staticShare() const;   ///< static_in_largest / static_planes
};

/// `body_of_plane[i]`: body index of plane i (-1 = none). `label_of_plane[i]`: GT motion label
/// (0 = static, > 0 a moving instance; -1 = unknown, ignored): the caller gives instances that
/// do not move in this frame pair label 0, since no motion cue can separate them. `eligible[i]`:
/// the plane has enough keypoints for its motion to be measured (completeness counts only
/// these; empty = all).
RigidBodyCounts evaluateRigidBodies(const std::vector<int>& body_of_plane,
                                    const std::vector<int>& label_of_plane,
                                    const std::vector<bool>& eligible = {});

/// The GT label of a body: the label holding most of its planes' pixels (-1 if none).
int bodyLabel(const std::vector<int>& planes_of_body, const std::vector<int>& label_of_plane,
              const std::vector<int>& pixels_of_plane);

/// Egocentric motion of a rigid object between frames t-1 and t: maps its current camera-frame
/// points into the previous camera frame, T = (C_{t-1}^-1 O_{t-1}) (C_t^-1 O_t)^-1, with camera
/// and object poses object/camera-to-world. For a static object it is C_{t-1}^-1 C_t.
core::SE3 egocentricMotion(const core::SE3& camera_prev, const core::SE3& camera_cur,
                           const core::SE3& object_prev, const core::SE3& object_cur);

struct MotionError {
  double translation = 0;   ///< m, |t| of gt^-1 est
  double rotation_deg = 0;  ///< angle of gt^-1 est
};
MotionError motionError(const core::SE3& estimate, const core::SE3& truth);

/// Mahalanobis distance xi^T C^-1 xi of the truth from an estimate with covariance C of xi in
/// truth = exp(xi) estimate (left perturbation, xi = [v; w]): chi-square with 6 dof when the
/// covariance is honest (< 22.46 in 99.9 % of cases). NaN if C is not positive definite.
double motionChi2(const core::SE3& estimate, const core::Mat6& covariance, const core::SE3& truth);

/// Merges GT faces of one instance that are coplanar (normals within max_angle_deg, offsets
/// within max_offset m): they are one plane to any plane segmenter (stacked boxes flush with
/// each other, a poster 5 mm in front of its wall). Input: face id -> (instance, n, d) in one
/// common frame per instance. Returns face id -> representative face id (the smallest).
struct FacePlane {
  int instance = 0;
  core::Vec3 n = core::Vec3::UnitZ();
  double d = 0;
};
std::map<int, int> mergeCoplanarFaces(const std::map<int, FacePlane>& faces,
                                      double max_angle_deg = 2.0, double max_offset = 0.015);

}  // namespace tessera::eval
