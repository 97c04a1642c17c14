#include "slam/motion/plane_association.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "slam/core/error.h"
#include "slam/core/stopwatch.h"

namespace tessera::motion {

segment::Plane transformPlane(const segment::Plane& p, const core::SE3& T_ba) {
  segment::Plane q = p;
  q.normal = T_ba.rotation() * p.normal;
  q.d = p.d - q.normal.dot(T_ba.translation());
  q.centroid = T_ba * p.centroid;
  q.covariance = T_ba.rotation() * p.covariance * T_ba.rotation().transpose();
  return q;
}

namespace {

// The previous frame's plane label of every (strided) pixel of the current image: the label
// image itself without a prior, else the previous plane pixels forward-warped by the prior
// (nearest pixel, nearer point wins).
cv::Mat previousLabelsInCurrentImage(const segment::FrameSegmentation& prev, const core::Intrinsics& K,
                                     const std::optional<core::SE3>& T_cur_prev,
                                     const cv::Mat& prev_depth) {
  const int P = static_cast<int>(prev.planes.size());
  const cv::Mat& L = prev.segment_labels;
  cv::Mat out(L.size(), CV_32S, cv::Scalar(-1));
  if (!T_cur_prev) {
    for (int v = 0; v < L.rows; ++v) {
      const int* l = L.ptr<int>(v);
      int* o = out.ptr<int>(v);
      for (int u = 0; u < L.cols; ++u) o[u] = (l[u] >= 0 && l[u] < P) ? l[u] : -1;
    }
    return out;
  }
  if (prev_depth.type() != CV_32F || prev_depth.size() != L.size()) {
    throw core::ParameterError("associatePlanes: a motion prior needs the previous depth image");
  }
  cv::Mat zbuf(L.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  const core::SE3& T = *T_cur_prev;
  for (int v = 0; v < L.rows; ++v) {
    const int* l = L.ptr<int>(v);
    const float* z = prev_depth.ptr<float>(v);
    for (int u = 0; u < L.cols; ++u) {
      if (l[u] < 0 || l[u] >= P || !(z[u] > 0.f)) continue;
      const core::Vec3 x = T * K.backProject(u, v, z[u]);
      if (x.z() <= 0.0) continue;
      const Eigen::Vector2d uv = K.project(x);
      const int uu = static_cast<int>(std::lround(uv.x())), vv = static_cast<int>(std::lround(uv.y()));
      if (uu < 0 || vv < 0 || uu >= L.cols || vv >= L.rows) continue;
      float& zb = zbuf.at<float>(vv, uu);
      if (x.z() < zb) {
        zb = static_cast<float>(x.z());
        out.at<int>(vv, uu) = l[u];
      }
    }
  }
  return out;
}

}  // namespace

PlaneAssociation associatePlanes(const segment::FrameSegmentation& prev,
                                 const segment::FrameSegmentation& cur, const core::Intrinsics& K,
                                 const AssociationOptions& opt,
                                 const std::optional<core::SE3>& T_cur_prev,
                                 const cv::Mat& prev_depth) {
  core::Stopwatch clock;
  if (prev.segment_labels.size() != cur.segment_labels.size()) {
    throw core::ParameterError("associatePlanes: the two frames have different sizes");
  }
  if (opt.stride < 1) throw core::ParameterError("AssociationOptions::stride must be >= 1");
  const int P = static_cast<int>(prev.planes.size());
  const int C = static_cast<int>(cur.planes.size());
  PlaneAssociation a;
  a.prev_of_cur.assign(C, -1);
  a.jaccard.assign(C, 0.0);
  if (P == 0 || C == 0) return a;

  const cv::Mat prev_labels = previousLabelsInCurrentImage(prev, K, T_cur_prev, prev_depth);
  std::vector<long> overlap(static_cast<std::size_t>(C) * P, 0), area_cur(C, 0), area_prev(P, 0);
  for (int v = 0; v < prev_labels.rows; v += opt.stride) {
    const int* lp = prev_labels.ptr<int>(v);
    const int* lc = cur.segment_labels.ptr<int>(v);
    for (int u = 0; u < prev_labels.cols; u += opt.stride) {
      const int c = lc[u] < C ? lc[u] : -1;
      const int p = lp[u];
      if (c >= 0) ++area_cur[c];
      if (p >= 0) ++area_prev[p];
      if (c >= 0 && p >= 0) ++overlap[static_cast<std::size_t>(c) * P + p];
    }
  }

  const double cos_max = std::cos(opt.max_normal_angle_deg * M_PI / 180.0);
  std::vector<std::tuple<double, int, int>> candidates;  // (-jaccard, cur, prev)
  for (int p = 0; p < P; ++p) {
    const segment::Plane pp = T_cur_prev ? transformPlane(prev.planes[p], *T_cur_prev) : prev.planes[p];
    for (int c = 0; c < C; ++c) {
      const segment::Plane& pc = cur.planes[c];
      if (pc.normal.dot(pp.normal) < cos_max) continue;
      const double dist = std::max(std::abs(pp.signedDistance(pc.centroid)),
                                   std::abs(pc.signedDistance(pp.centroid)));
      if (dist >= opt.max_plane_distance) continue;
      const long i = overlap[static_cast<std::size_t>(c) * P + p];
      const long u = area_cur[c] + area_prev[p] - i;
      const double j = u > 0 ? static_cast<double>(i) / u : 0.0;
      if (j >= opt.min_jaccard) candidates.emplace_back(-j, c, p);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> used_prev(P, 0);
  for (const auto& [neg_j, c, p] : candidates) {
    if (a.prev_of_cur[c] >= 0 || used_prev[p]) continue;
    a.prev_of_cur[c] = p;
    a.jaccard[c] = -neg_j;
    used_prev[p] = 1;
  }
  a.ms = clock.lap();
  return a;
}

const std::vector<int>& PlaneIdTracker::update(const PlaneAssociation* association,
                                               std::size_t num_planes) {
  std::vector<int> ids(num_planes, -1);
  for (std::size_t c = 0; c < num_planes; ++c) {
    const int p = association && c < association->prev_of_cur.size() ? association->prev_of_cur[c] : -1;
    if (p >= 0 && p < static_cast<int>(ids_.size())) ids[c] = ids_[p];
  }
  for (int& id : ids) {
    if (id < 0) id = next_++;
  }
  ids_ = std::move(ids);
  return ids_;
}

}  // namespace tessera::motion
