#include "slam/motion/plane_association.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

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

// The previous frame's plane label of every `stride`-th pixel (rows and columns) of the current
// image, the only ones the masks are compared on: the label image itself without a prior, else
// the previous plane pixels forward-warped by the prior (nearest pixel, nearer point wins;
// other pixels are left at -1).
cv::Mat previousLabelsInCurrentImage(const segment::FrameSegmentation& prev,
                                     const core::Intrinsics& K,
                                     const std::optional<core::SE3>& T_cur_prev,
                                     const cv::Mat& prev_depth, int stride) {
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
  // x_cur = R (z ray(u, v)) + t = z (R_0 rx(u) + R_1 ry(v) + R_2) + t: per row one vector, per
  // pixel a multiply-add (this warp of every plane pixel was 4 ms of a VGA frame at 12 ns per
  // pixel through backProject / project / lround).
  const Eigen::Matrix3d R = T_cur_prev->rotation();
  const core::Vec3 t = T_cur_prev->translation();
  std::vector<double> rx(static_cast<std::size_t>(L.cols));
  for (int u = 0; u < L.cols; ++u) rx[static_cast<std::size_t>(u)] = (u - K.cx) / K.fx;
  const core::Vec3 c0 = R.col(0);
  const double max_u = L.cols - 0.5, max_v = L.rows - 0.5;
  for (int v = 0; v < L.rows; ++v) {
    const int* l = L.ptr<int>(v);
    const float* z = prev_depth.ptr<float>(v);
    const core::Vec3 row = R.col(1) * ((v - K.cy) / K.fy) + R.col(2);
    for (int u = 0; u < L.cols; ++u) {
      if (l[u] < 0 || l[u] >= P || !(z[u] > 0.f)) continue;
      const core::Vec3 x =
          static_cast<double>(z[u]) * (c0 * rx[static_cast<std::size_t>(u)] + row) + t;
      if (x.z() <= 0.0) continue;
      const double inv = 1.0 / x.z();
      const double pu = K.fx * x.x() * inv + K.cx, pv = K.fy * x.y() * inv + K.cy;
      // Nearest pixel; outside [-0.5, size - 0.5) the point leaves the image.
      if (!(pu >= -0.5 && pu < max_u && pv >= -0.5 && pv < max_v)) continue;
      const int uu = static_cast<int>(pu + 0.5), vv = static_cast<int>(pv + 0.5);
      if (uu % stride != 0 || vv % stride != 0) continue;  // a pixel no mask reads
      float& zb = zbuf.ptr<float>(vv)[uu];
      if (x.z() < zb) {
        zb = static_cast<float>(x.z());
        out.ptr<int>(vv)[uu] = l[u];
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

  const cv::Mat prev_labels =
      previousLabelsInCurrentImage(prev, K, T_cur_prev, prev_depth, opt.stride);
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
    const segment::Plane pp =
        T_cur_prev ? transformPlane(prev.planes[p], *T_cur_prev) : prev.planes[p];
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
    const int p =
        association && c < association->prev_of_cur.size() ? association->prev_of_cur[c] : -1;
    if (p >= 0 && p < static_cast<int>(ids_.size())) ids[c] = ids_[p];
  }
  for (int& id : ids) {
    if (id < 0) id = next_++;
  }
  ids_ = std::move(ids);
  return ids_;
}

}  // namespace tessera::motion
