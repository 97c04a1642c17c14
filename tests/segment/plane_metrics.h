#pragma once
// Scores of extracted planes against the ground-truth faces of a synthetic rendering.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "slam/segment/plane.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment::testing {

struct FaceScore {
  int face = -1;
  int gt_pixels = 0;  ///< valid pixels of the face
  int plane = -1;     ///< plane with the largest IoU
  double iou = 0;
  double normal_error_deg = 180;
};

struct PlaneScores {
  std::vector<FaceScore> faces;  ///< faces with at least min_pixels valid pixels
  int planes = 0;
  int matched_planes = 0;           ///< planes with IoU >= 0.5 against some face
  double recall = 0;                ///< faces found with IoU >= 0.5 / faces
  double precision = 0;             ///< matched planes / planes (1 when there is no plane)
  double max_normal_error_deg = 0;  ///< over found faces
  /// Share of a plane's pixels on the second face of a crease (f, g), max over planes and
  /// creases: min(|P n f|, |P n g|) / |P|. Includes the pixels within noise of the edge.
  double worst_crease_share = 0;
  /// Pixels of planes on the second face of a crease, summed over planes and creases:
  /// sum of min(|P n f|, |P n g|).
  int crease_pixels = 0;
  /// The same counting only the pixels on the second face more than `band` px away from the
  /// first (the plane's larger share): a plane that really straddles the edge reaches deep into
  /// the other face, boundary noise does not.
  double worst_straddle = 0;
  int worst_plane = -1, worst_face = -1;  ///< where worst_straddle is: plane, and its second face
  double mean_iou = 0;                    ///< over the faces
  std::string describe() const;
};

PlaneScores scorePlanes(const Rendering& gt, const std::vector<std::pair<int, int>>& creases,
                        const cv::Mat& plane_labels, const std::vector<Plane>& planes,
                        int min_pixels, double band = 4.0);

}  // namespace tessera::segment::testing
