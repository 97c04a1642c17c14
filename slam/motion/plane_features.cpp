#include "slam/motion/plane_features.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "slam/core/error.h"
#include "slam/core/stopwatch.h"

namespace tessera::motion {

namespace {

bool strongerFirst(const cv::KeyPoint& a, const cv::KeyPoint& b) {
  if (a.response != b.response) return a.response > b.response;
  if (a.pt.y != b.pt.y) return a.pt.y < b.pt.y;
  if (a.pt.x != b.pt.x) return a.pt.x < b.pt.x;
  return a.octave < b.octave;
}

int scaledFeatures(int max_features, int width, int height) {
  return std::max(50, static_cast<int>(std::lround(max_features * (width * height) / (640.0 * 480.0))));
}

}  // namespace

std::vector<cv::KeyPoint> distributeKeypoints(std::vector<cv::KeyPoint> kps, int max_features,
                                              int width, int height, int grid_cols, int grid_rows) {
  std::sort(kps.begin(), kps.end(), strongerFirst);
  if (static_cast<int>(kps.size()) <= max_features) return kps;
  const int cells = grid_cols * grid_rows;
  const int quota = (max_features + cells - 1) / cells;
  std::vector<int> used(cells, 0);
  std::vector<char> taken(kps.size(), 0);
  std::vector<cv::KeyPoint> out;
  out.reserve(max_features);
  for (std::size_t i = 0; i < kps.size() && static_cast<int>(out.size()) < max_features; ++i) {
    const int cx = std::clamp(static_cast<int>(kps[i].pt.x * grid_cols / width), 0, grid_cols - 1);
    const int cy = std::clamp(static_cast<int>(kps[i].pt.y * grid_rows / height), 0, grid_rows - 1);
    int& u = used[cy * grid_cols + cx];
    if (u < quota) {
      ++u;
      taken[i] = 1;
      out.push_back(kps[i]);
    }
  }
  for (std::size_t i = 0; i < kps.size() && static_cast<int>(out.size()) < max_features; ++i) {
    if (!taken[i]) out.push_back(kps[i]);
  }
  std::sort(out.begin(), out.end(), strongerFirst);
  return out;
}

FeatureExtractor::FeatureExtractor(const FeatureOptions& o) : opt_(o) {
  if (o.max_features < 1 || o.levels < 1 || !(o.scale_factor > 1.0) || o.grid_cols < 1 ||
      o.grid_rows < 1) {
    throw core::ParameterError("FeatureOptions: max_features, levels, grid must be >= 1, scale > 1");
  }
  // Detect twice the budget, then distribute: the grid keeps weak-texture planes supplied.
  orb_ = cv::ORB::create(2 * o.max_features, static_cast<float>(o.scale_factor), o.levels, 31, 0,
                         2, cv::ORB::HARRIS_SCORE, 31, o.fast_threshold);
  orb_low_ = cv::ORB::create(2 * o.max_features, static_cast<float>(o.scale_factor), o.levels, 31,
                             0, 2, cv::ORB::HARRIS_SCORE, 31, o.fast_threshold_min);
}

FrameFeatures FeatureExtractor::extract(const cv::Mat& bgr, const cv::Mat& depth,
                                        const core::Intrinsics& K,
                                        const segment::FrameSegmentation& seg) const {
  core::Stopwatch clock;
  if (depth.type() != CV_32F || seg.segment_labels.size() != depth.size() ||
      (bgr.size() != depth.size())) {
    throw core::ParameterError("FeatureExtractor: image, depth and segmentation sizes differ");
  }
  cv::Mat gray;
  if (bgr.channels() == 3) {
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = bgr;
  }
  // Only where a segment exists (valid depth): features without depth are useless for eq. 2.
  cv::Mat mask = seg.segment_labels >= 0;
  const int wanted = scaledFeatures(opt_.max_features, depth.cols, depth.rows);
  std::vector<cv::KeyPoint> kps;
  orb_->detect(gray, kps, mask);
  if (static_cast<int>(kps.size()) < wanted / 2) {
    kps.clear();
    orb_low_->detect(gray, kps, mask);
  }
  kps = distributeKeypoints(std::move(kps), wanted, depth.cols, depth.rows, opt_.grid_cols,
                            opt_.grid_rows);
  FrameFeatures f;
  cv::Mat desc;
  orb_->compute(gray, kps, desc);  // may drop keypoints near the border
  f.per_plane.assign(seg.planes.size(), {});
  f.keypoints.reserve(kps.size());
  std::vector<int> keep;
  keep.reserve(kps.size());
  for (std::size_t i = 0; i < kps.size(); ++i) {
    const int u = std::clamp(static_cast<int>(std::lround(kps[i].pt.x)), 0, depth.cols - 1);
    const int v = std::clamp(static_cast<int>(std::lround(kps[i].pt.y)), 0, depth.rows - 1);
    const float z = depth.at<float>(v, u);
    const int s = seg.segment_labels.at<int>(v, u);
    if (!(z > 0.f) || !std::isfinite(z) || s < 0) continue;
    const double scale = std::pow(opt_.scale_factor, kps[i].octave);
    const int idx = static_cast<int>(f.keypoints.size());
    f.keypoints.push_back(kps[i]);
    f.points.push_back(K.backProject(kps[i].pt.x, kps[i].pt.y, z));
    f.covariances.push_back(opt_.noise.pointCovariance(K, kps[i].pt.x, kps[i].pt.y, z, scale));
    f.segment.push_back(s);
    if (seg.isPlane(s)) f.per_plane[s].push_back(idx);
    keep.push_back(static_cast<int>(i));
  }
  f.descriptors.create(static_cast<int>(keep.size()), desc.cols > 0 ? desc.cols : 32, CV_8U);
  for (std::size_t k = 0; k < keep.size(); ++k) desc.row(keep[k]).copyTo(f.descriptors.row(static_cast<int>(k)));
  f.ms = clock.lap();
  return f;
}

}  // namespace tessera::motion
