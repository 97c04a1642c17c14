#include "slam/motion/plane_features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "slam/core/error.h"
#include "slam/core/stopwatch.h"

namespace tessera::motion {

namespace {

// FeatureOptions::plane_depth_sigma: the keypoint's depth sample z_s (sigma_a, the axial noise)
// and the plane's depth along the keypoint's ray z_p = -d / (n . r), r = (x, y, 1) the ray at
// unit depth (sigma_p = plane_depth_sigma z_p), fused by inverse variance: z = w z_p + (1 - w)
// z_s, w = sigma_a^2 / (sigma_a^2 + sigma_p^2). Pixel noise (u, v) then moves the point both
// across the ray and, through z_p, along it: P = r(u, v) z(u, v), so dP/du = z dr/du + r w
// dz_p/du with dz_p/du = -z_p (n_x / f_x) / (n . r); the depth's own variance is that of the
// fused estimate. nullopt when the ray grazes the plane or the sample is off it (> 3 combined
// sigmas: a corner in front of or behind the plane keeps its own depth).
struct FusedPoint {
  core::Vec3 point;
  core::Mat3 covariance;
};

std::optional<FusedPoint> fuseWithPlane(const segment::Plane& pl, const core::Intrinsics& K,
                                        double u, double v, double z_s, double pixel_scale,
                                        const FeatureOptions& opt) {
  const core::Vec3 r = K.backProject(u, v, 1.0);
  const double nr = pl.normal.dot(r);
  if (!(nr < -1e-6)) return std::nullopt;
  const double z_p = -pl.d / nr;
  if (!(z_p > 0.0) || !std::isfinite(z_p)) return std::nullopt;
  const double sa = opt.noise.axialSigma(z_s);
  const double sp = opt.plane_depth_sigma * z_p;
  const double va = sa * sa, vp = sp * sp;
  if (std::abs(z_p - z_s) > 3.0 * std::sqrt(va + vp)) return std::nullopt;
  const double w = va / (va + vp);
  const double z = w * z_p + (1.0 - w) * z_s;
  const double vz = va * vp / (va + vp);
  core::Mat3 J;  // columns: d/du, d/dv, d/dz
  const double dzp_du = -z_p * (pl.normal.x() / K.fx) / nr;
  const double dzp_dv = -z_p * (pl.normal.y() / K.fy) / nr;
  J.col(0) = core::Vec3(z / K.fx, 0.0, 0.0) + r * (w * dzp_du);
  J.col(1) = core::Vec3(0.0, z / K.fy, 0.0) + r * (w * dzp_dv);
  J.col(2) = r;
  const double su = opt.noise.sigma_px * pixel_scale;
  const core::Vec3 var(su * su, su * su, vz);
  return FusedPoint{r * z, J * var.asDiagonal() * J.transpose()};
}

bool strongerFirst(const cv::KeyPoint& a, const cv::KeyPoint& b) {
  if (a.response != b.response) return a.response > b.response;
  if (a.pt.y != b.pt.y) return a.pt.y < b.pt.y;
  if (a.pt.x != b.pt.x) return a.pt.x < b.pt.x;
  return a.octave < b.octave;
}

int scaledFeatures(int max_features, int width, int height) {
  return std::max(50,
                  static_cast<int>(std::lround(max_features * (width * height) / (640.0 * 480.0))));
}

// distributeKeypoints on indices: the selected indices of `kps`, strongest first.
std::vector<int> distributeKeypointIndices(const std::vector<cv::KeyPoint>& kps, int max_features,
                                           int width, int height, int grid_cols, int grid_rows) {
  std::vector<int> order(kps.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  // Two keypoints of one detection never tie on (response, position, octave): FAST's
  // non-maximum suppression leaves one corner per pixel and level. The index decides anyway, so
  // that the order is total whatever the input.
  auto stronger = [&kps](int a, int b) {
    if (strongerFirst(kps[a], kps[b])) return true;
    if (strongerFirst(kps[b], kps[a])) return false;
    return a < b;
  };
  std::sort(order.begin(), order.end(), stronger);
  if (static_cast<int>(order.size()) <= max_features) return order;
  const int cells = grid_cols * grid_rows;
  const int quota = (max_features + cells - 1) / cells;
  std::vector<int> used(cells, 0);
  std::vector<char> taken(order.size(), 0);
  std::vector<int> out;
  out.reserve(max_features);
  for (std::size_t r = 0; r < order.size() && static_cast<int>(out.size()) < max_features; ++r) {
    const cv::KeyPoint& k = kps[order[r]];
    const int cx = std::clamp(static_cast<int>(k.pt.x * grid_cols / width), 0, grid_cols - 1);
    const int cy = std::clamp(static_cast<int>(k.pt.y * grid_rows / height), 0, grid_rows - 1);
    int& u = used[cy * grid_cols + cx];
    if (u < quota) {
      ++u;
      taken[r] = 1;
      out.push_back(order[r]);
    }
  }
  for (std::size_t r = 0; r < order.size() && static_cast<int>(out.size()) < max_features; ++r) {
    if (!taken[r]) out.push_back(order[r]);
  }
  std::sort(out.begin(), out.end(), stronger);
  return out;
}

}  // namespace

std::vector<cv::KeyPoint> distributeKeypoints(std::vector<cv::KeyPoint> kps, int max_features,
                                              int width, int height, int grid_cols, int grid_rows) {
  const std::vector<int> idx =
      distributeKeypointIndices(kps, max_features, width, height, grid_cols, grid_rows);
  std::vector<cv::KeyPoint> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(kps[i]);
  return out;
}

FeatureExtractor::FeatureExtractor(const FeatureOptions& o) : opt_(o) {
  o.validate();
  // Detect twice the budget, then distribute: the grid keeps weak-texture planes supplied.
  orb_ = cv::ORB::create(2 * o.max_features, static_cast<float>(o.scale_factor), o.levels, 31, 0, 2,
                         cv::ORB::HARRIS_SCORE, 31, o.fast_threshold);
  orb_low_ = cv::ORB::create(2 * o.max_features, static_cast<float>(o.scale_factor), o.levels, 31,
                             0, 2, cv::ORB::HARRIS_SCORE, 31, o.fast_threshold_min);
}

FrameFeatures FeatureExtractor::extract(const cv::Mat& bgr, const cv::Mat& depth,
                                        const core::Intrinsics& K,
                                        const segment::FrameSegmentation& seg) const {
  if (seg.segment_labels.size() != depth.size()) {
    throw core::ParameterError("FeatureExtractor: image, depth and segmentation sizes differ");
  }
  return attach(detect(bgr, depth), depth, K, seg);
}

OrbFeatures FeatureExtractor::detect(const cv::Mat& image, const cv::Mat& depth) const {
  core::Stopwatch clock;
  if (depth.type() != CV_32F || image.size() != depth.size()) {
    throw core::ParameterError(
        "FeatureExtractor: image and depth sizes differ or depth not CV_32F");
  }
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  // Only where the depth is valid (= where a segment exists): features without depth are
  // useless for eq. 2. The same predicate as the segmenter's (NaN fails both comparisons).
  cv::Mat mask(depth.size(), CV_8UC1);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    uchar* m = mask.ptr<uchar>(v);
    for (int u = 0; u < depth.cols; ++u) m[u] = (d[u] > 0.0f && d[u] < kInf) ? 255 : 0;
  }
  const int wanted = scaledFeatures(opt_.max_features, depth.cols, depth.rows);
  // One ORB pass detects and describes: detect() then compute() built, bordered and (for the
  // descriptors) blurred the 8-level pyramid twice. A descriptor depends only on its keypoint
  // and the blurred pyramid, so describing every detected keypoint and keeping the rows of the
  // ones the grid selects gives the same bits as describing only those (tested); the extra
  // descriptors (at most `2 max_features` detected) cost far less than a second pyramid.
  std::vector<cv::KeyPoint> all;
  cv::Mat all_desc;
  orb_->detectAndCompute(gray, mask, all, all_desc);
  if (static_cast<int>(all.size()) < wanted / 2) {
    all.clear();
    orb_low_->detectAndCompute(gray, mask, all, all_desc);
  }
  std::vector<int> sel = distributeKeypointIndices(all, wanted, depth.cols, depth.rows,
                                                   opt_.grid_cols, opt_.grid_rows);
  // Coarse-to-fine order as ORB's compute() returned it (grouped by octave, strongest first
  // within one): matching and the RANSACs downstream see the keypoints in the order they did
  // with detect + compute, so the pipeline's output is unchanged bit for bit.
  std::stable_sort(sel.begin(), sel.end(),
                   [&all](int a, int b) { return all[a].octave < all[b].octave; });
  OrbFeatures out;
  out.keypoints.reserve(sel.size());
  out.descriptors.create(static_cast<int>(sel.size()), all_desc.cols > 0 ? all_desc.cols : 32,
                         CV_8U);
  for (std::size_t k = 0; k < sel.size(); ++k) {
    out.keypoints.push_back(all[sel[k]]);
    all_desc.row(sel[k]).copyTo(out.descriptors.row(static_cast<int>(k)));
  }
  out.ms = clock.lap();
  return out;
}

FrameFeatures FeatureExtractor::attach(const OrbFeatures& orb, const cv::Mat& depth,
                                       const core::Intrinsics& K,
                                       const segment::FrameSegmentation& seg) const {
  core::Stopwatch clock;
  if (depth.type() != CV_32F || seg.segment_labels.size() != depth.size() ||
      orb.descriptors.rows != static_cast<int>(orb.keypoints.size())) {
    throw core::ParameterError(
        "FeatureExtractor: depth and segmentation sizes differ, or keypoints and descriptors");
  }
  FrameFeatures f;
  f.per_plane.assign(seg.planes.size(), {});
  f.keypoints.reserve(orb.keypoints.size());
  std::vector<int> keep;  // rows of orb.descriptors
  keep.reserve(orb.keypoints.size());
  for (std::size_t i = 0; i < orb.keypoints.size(); ++i) {
    const cv::KeyPoint& kp = orb.keypoints[i];
    const int u = std::clamp(static_cast<int>(std::lround(kp.pt.x)), 0, depth.cols - 1);
    const int v = std::clamp(static_cast<int>(std::lround(kp.pt.y)), 0, depth.rows - 1);
    const float z = depth.at<float>(v, u);
    const int s = seg.segment_labels.at<int>(v, u);
    if (!(z > 0.f) || !std::isfinite(z) || s < 0) continue;
    if (opt_.plane_depth_gate > 0 && seg.isPlane(s)) {
      // The plane's depth along the keypoint's ray, from thousands of pixels: a corner whose
      // own depth sample is off it (a depth edge, colour and depth not registered) would put a
      // biased 3D point into the plane's motion.
      const segment::Plane& pl = seg.planes[static_cast<std::size_t>(s)];
      const double nr = pl.normal.dot(K.backProject(kp.pt.x, kp.pt.y, 1.0));
      if (nr < -1e-9 &&
          std::abs(-pl.d / nr - z) > opt_.plane_depth_gate * opt_.noise.axialSigma(z)) {
        continue;
      }
    }
    const double scale = std::pow(opt_.scale_factor, kp.octave);
    const int idx = static_cast<int>(f.keypoints.size());
    f.keypoints.push_back(kp);
    std::optional<FusedPoint> fused;
    if (opt_.plane_depth_sigma > 0 && seg.isPlane(s)) {
      fused = fuseWithPlane(seg.planes[static_cast<std::size_t>(s)], K, kp.pt.x, kp.pt.y, z, scale,
                            opt_);
    }
    if (fused) {
      f.points.push_back(fused->point);
      f.covariances.push_back(fused->covariance);
    } else {
      f.points.push_back(K.backProject(kp.pt.x, kp.pt.y, z));
      f.covariances.push_back(opt_.noise.pointCovariance(K, kp.pt.x, kp.pt.y, z, scale));
    }
    f.segment.push_back(s);
    if (seg.isPlane(s)) f.per_plane[s].push_back(idx);
    keep.push_back(static_cast<int>(i));
  }
  f.descriptors.create(static_cast<int>(keep.size()),
                       orb.descriptors.cols > 0 ? orb.descriptors.cols : 32, CV_8U);
  for (std::size_t k = 0; k < keep.size(); ++k) {
    orb.descriptors.row(keep[k]).copyTo(f.descriptors.row(static_cast<int>(k)));
  }
  f.ms = orb.ms + clock.lap();
  return f;
}

}  // namespace tessera::motion
