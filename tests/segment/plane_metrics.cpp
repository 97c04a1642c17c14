#include "tests/segment/plane_metrics.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace tessera::segment::testing {

std::string PlaneScores::describe() const {
  std::ostringstream s;
  s << planes << " planes, recall " << recall << ", precision " << precision << ", mean IoU "
    << mean_iou << ", max normal error " << max_normal_error_deg << " deg, worst crease share "
    << worst_crease_share << ", worst straddle " << worst_straddle << " (plane " << worst_plane
    << " on face " << worst_face << ");";
  for (const FaceScore& f : faces) {
    s << " face " << f.face << " (" << f.gt_pixels << " px): plane " << f.plane << " IoU " << f.iou
      << " err " << f.normal_error_deg << " deg;";
  }
  return s.str();
}

PlaneScores scorePlanes(const Rendering& gt, const std::vector<std::pair<int, int>>& creases,
                        const cv::Mat& labels, const std::vector<Plane>& planes, int min_pixels,
                        double band) {
  const int F = static_cast<int>(gt.normals.size());
  const int P = static_cast<int>(planes.size());
  // Contingency table: inter[p][f]; column P = no plane, row F = no face.
  std::vector<std::vector<int>> inter(P + 1, std::vector<int>(F + 1, 0));
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) {
      if (!(gt.depth.at<float>(v, u) > 0.0f)) continue;
      const int p = labels.at<int>(v, u), f = gt.face_ids.at<int>(v, u);
      inter[p >= 0 ? p : P][f >= 0 ? f : F] += 1;
    }
  }
  std::vector<int> face_px(F, 0), plane_px(P, 0);
  for (int p = 0; p <= P; ++p) {
    for (int f = 0; f <= F; ++f) {
      if (f < F) face_px[f] += inter[p][f];
      if (p < P) plane_px[p] += inter[p][f];
    }
  }
  auto iou = [&](int p, int f) {
    const int i = inter[p][f];
    return static_cast<double>(i) / (face_px[f] + plane_px[p] - i);
  };
  PlaneScores s;
  s.planes = P;
  int found = 0;
  for (int f = 0; f < F; ++f) {
    if (face_px[f] < min_pixels) continue;
    FaceScore fs;
    fs.face = f;
    fs.gt_pixels = face_px[f];
    for (int p = 0; p < P; ++p) {
      if (iou(p, f) > fs.iou) fs.iou = iou(p, f), fs.plane = p;
    }
    if (fs.plane >= 0) {
      const double c = std::clamp(planes[fs.plane].normal.dot(gt.normals[f]), -1.0, 1.0);
      fs.normal_error_deg = std::acos(c) * 180.0 / M_PI;
    }
    s.mean_iou += fs.iou;
    if (fs.iou >= 0.5) {
      ++found;
      s.max_normal_error_deg = std::max(s.max_normal_error_deg, fs.normal_error_deg);
    }
    s.faces.push_back(fs);
  }
  // Distance (px) of every pixel to each face's mask, for the band test.
  std::vector<cv::Mat> dist_to_face(F);
  for (int f = 0; f < F; ++f) {
    cv::Mat outside = gt.face_ids != f;  // 255 off the face, 0 on it
    cv::distanceTransform(outside, dist_to_face[f], cv::DIST_L2, 3);
  }
  for (int p = 0; p < P; ++p) {
    bool matched = false;
    for (int f = 0; f < F; ++f) matched = matched || iou(p, f) >= 0.5;
    s.matched_planes += matched;
    if (plane_px[p] == 0) continue;
    for (auto [f, g] : creases) {
      if (f >= F || g >= F) continue;
      s.worst_crease_share =
          std::max(s.worst_crease_share,
                   static_cast<double>(std::min(inter[p][f], inter[p][g])) / plane_px[p]);
      s.crease_pixels += std::min(inter[p][f], inter[p][g]);
      if (inter[p][f] < inter[p][g]) std::swap(f, g);  // f: the plane's face of the two
      int deep = 0;
      for (int v = 0; v < labels.rows; ++v) {
        for (int u = 0; u < labels.cols; ++u) {
          deep += labels.at<int>(v, u) == p && gt.face_ids.at<int>(v, u) == g &&
                  dist_to_face[f].at<float>(v, u) > band;
        }
      }
      if (static_cast<double>(deep) / plane_px[p] > s.worst_straddle) {
        s.worst_straddle = static_cast<double>(deep) / plane_px[p];
        s.worst_plane = p;
        s.worst_face = g;
      }
    }
  }
  if (!s.faces.empty()) s.mean_iou /= s.faces.size();
  s.recall = s.faces.empty() ? 1.0 : static_cast<double>(found) / s.faces.size();
  s.precision = P == 0 ? 1.0 : static_cast<double>(s.matched_planes) / P;
  return s;
}

}  // namespace tessera::segment::testing
