#include "eval/plane_metrics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <unordered_map>

#include "slam/core/error.h"

namespace tessera::eval {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

int faceAt(const cv::Mat& faces, int v, int u) {
  return faces.type() == CV_16UC1 ? faces.at<std::uint16_t>(v, u) : faces.at<int>(v, u);
}

bool validAt(const cv::Mat& depth, int v, int u, float* z) {
  if (depth.empty()) {
    *z = 1.0f;
    return true;
  }
  *z = depth.at<float>(v, u);
  return std::isfinite(*z) && *z > 0.0f;
}

std::uint64_t pairKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

int findRoot(std::unordered_map<int, int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

double angleDeg(const core::Vec3& a, const core::Vec3& b) {
  const double c = std::abs(a.normalized().dot(b.normalized()));
  return std::acos(std::min(1.0, c)) * kRadToDeg;
}

}  // namespace

PlaneFrameEvaluation evaluatePlaneFrame(const cv::Mat& planes, int num_planes, const cv::Mat& faces,
                                        const cv::Mat& instances, const cv::Mat& depth,
                                        const PlaneMetricOptions& options,
                                        const std::vector<core::Vec3>& plane_normals,
                                        const std::map<int, core::Vec3>& face_normals,
                                        const std::map<int, int>& coplanar) {
  if (planes.type() != CV_32SC1)
    throw core::ParameterError("plane metrics: planes must be CV_32SC1");
  if (faces.type() != CV_16UC1 && faces.type() != CV_32SC1) {
    throw core::ParameterError("plane metrics: faces must be CV_16UC1 or CV_32SC1");
  }
  if (faces.size() != planes.size() || (!instances.empty() && instances.size() != planes.size()) ||
      (!depth.empty() && depth.size() != planes.size())) {
    throw core::ParameterError("plane metrics: planes, faces, instances and depth differ in size");
  }
  if (!instances.empty() && instances.type() != CV_16UC1) {
    throw core::ParameterError("plane metrics: instances must be CV_16UC1");
  }
  if (!depth.empty() && depth.type() != CV_32FC1) {
    throw core::ParameterError("plane metrics: depth must be CV_32FC1");
  }
  if (!plane_normals.empty() && static_cast<int>(plane_normals.size()) != num_planes) {
    throw core::ParameterError("plane metrics: one normal per plane expected");
  }

  // Pass 1: which faces touch (4-neighbour pairs with continuous depth).
  std::unordered_map<std::uint64_t, int> touching;
  for (int v = 0; v < faces.rows; ++v) {
    for (int u = 0; u < faces.cols; ++u) {
      float z = 0;
      const int a = faceAt(faces, v, u);
      if (a == 0 || !validAt(depth, v, u, &z)) continue;
      const int du[2] = {1, 0}, dv[2] = {0, 1};
      for (int k = 0; k < 2; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu >= faces.cols || vv >= faces.rows) continue;
        float z2 = 0;
        const int b = faceAt(faces, vv, uu);
        if (b == 0 || b == a || !validAt(depth, vv, uu, &z2)) continue;
        if (!depth.empty() &&
            std::abs(z - z2) > options.edge_max_gap_abs + options.edge_max_gap_rel * z) {
          continue;
        }
        ++touching[pairKey(a, b)];
      }
    }
  }
  // Touching faces of one coplanar group become one face (the smallest id).
  std::unordered_map<int, int> parent;
  auto groupOf = [&](int f) {
    const auto it = coplanar.find(f);
    return it == coplanar.end() ? -1 - f : it->second;
  };
  for (const auto& [key, count] : touching) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    if (!parent.count(a)) parent[a] = a;
    if (!parent.count(b)) parent[b] = b;
    if (count < options.edge_min_pairs || groupOf(a) != groupOf(b)) continue;
    const int ra = findRoot(parent, a), rb = findRoot(parent, b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  auto merged = [&](int f) { return parent.count(f) ? findRoot(parent, f) : f; };
  // Edges between merged faces: touching and not parallel.
  std::set<std::pair<int, int>> edges;
  {
    std::map<std::pair<int, int>, int> merged_touching;
    for (const auto& [key, count] : touching) {
      const int a = merged(static_cast<int>(key >> 32));
      const int b = merged(static_cast<int>(key & 0xffffffffu));
      if (a != b) merged_touching[{std::min(a, b), std::max(a, b)}] += count;
    }
    for (const auto& [ab, count] : merged_touching) {
      if (count < options.edge_min_pairs) continue;
      const auto na = face_normals.find(ab.first), nb = face_normals.find(ab.second);
      if (na != face_normals.end() && nb != face_normals.end() &&
          angleDeg(na->second, nb->second) <= options.edge_min_angle_deg) {
        continue;
      }
      edges.insert(ab);
    }
  }

  // Pass 2: areas and overlaps on valid pixels.
  std::map<int, int> face_pixels;
  std::vector<int> plane_pixels(num_planes, 0);
  std::vector<std::map<int, int>> overlap(num_planes), inst(num_planes);
  for (int v = 0; v < faces.rows; ++v) {
    const int* pl = planes.ptr<int>(v);
    for (int u = 0; u < faces.cols; ++u) {
      float z = 0;
      if (!validAt(depth, v, u, &z)) continue;
      const int f = merged(faceAt(faces, v, u));
      if (f != 0) ++face_pixels[f];
      const int p = pl[u];
      if (p < 0) continue;
      if (p >= num_planes) throw core::ParameterError("plane metrics: plane index out of range");
      ++plane_pixels[p];
      ++overlap[p][f];
      if (!instances.empty()) ++inst[p][instances.at<std::uint16_t>(v, u)];
    }
  }

  PlaneFrameEvaluation r;
  r.planes = num_planes;
  r.face_of_plane.assign(num_planes, -1);
  r.iou_of_plane.assign(num_planes, 0.0);
  r.majority_face.assign(num_planes, -1);
  r.majority_instance.assign(num_planes, -1);
  std::set<int> matched_faces;
  for (int p = 0; p < num_planes; ++p) {
    int best = -1, most = -1, most_count = 0;
    double best_iou = 0;
    for (const auto& [f, n] : overlap[p]) {
      if (n > most_count) most = f, most_count = n;
      if (f == 0) continue;
      const double iou = static_cast<double>(n) / (plane_pixels[p] + face_pixels[f] - n);
      if (iou > best_iou) best_iou = iou, best = f;
    }
    r.iou_of_plane[p] = best_iou;
    if (most > 0 && most_count >= options.pure_share * plane_pixels[p]) ++r.pure_planes;
    if (best_iou >= options.min_iou) {
      r.face_of_plane[p] = best;
      ++r.correct_planes;
      matched_faces.insert(best);
      const auto fn = face_normals.find(best);
      if (!plane_normals.empty() && fn != face_normals.end()) {
        r.normal_errors_deg.push_back(angleDeg(plane_normals[p], fn->second));
      }
    }
    const double need = options.min_majority_share * plane_pixels[p];
    if (most > 0 && most_count >= need) r.majority_face[p] = most;
    int mi = -1, mi_count = 0;
    for (const auto& [i, n] : inst[p]) {
      if (n > mi_count) mi = i, mi_count = n;
    }
    if (mi >= 0 && mi_count >= need) r.majority_instance[p] = mi;
    // Straddling: two substantial faces of the plane that meet at an edge.
    std::vector<int> big;
    for (const auto& [f, n] : overlap[p]) {
      if (f != 0 && n >= options.straddle_min_pixels &&
          n >= options.straddle_min_share * plane_pixels[p]) {
        big.push_back(f);
      }
    }
    bool straddles = false;
    for (std::size_t i = 0; i < big.size() && !straddles; ++i) {
      for (std::size_t j = i + 1; j < big.size() && !straddles; ++j) {
        straddles = edges.count({std::min(big[i], big[j]), std::max(big[i], big[j])}) > 0;
      }
    }
    if (straddles) r.straddling.push_back(p);
  }
  for (const auto& [f, n] : face_pixels) {
    if (n < options.min_face_pixels) continue;
    ++r.large_faces;
    if (matched_faces.count(f)) {
      ++r.found_large_faces;
    } else {
      r.missed_faces.push_back(f);
    }
  }
  return r;
}

AssociationCounts& AssociationCounts::operator+=(const AssociationCounts& o) {
  matches += o.matches;
  correct += o.correct;
  unmapped += o.unmapped;
  matchable += o.matchable;
  return *this;
}

double AssociationCounts::precision() const {
  return matches ? static_cast<double>(correct) / matches
                 : std::numeric_limits<double>::quiet_NaN();
}

double AssociationCounts::recall() const {
  return matchable ? static_cast<double>(correct) / matchable
                   : std::numeric_limits<double>::quiet_NaN();
}

AssociationCounts evaluateAssociation(const std::vector<int>& prev_of_cur,
                                      const std::vector<int>& face_prev,
                                      const std::vector<int>& face_cur) {
  if (prev_of_cur.size() != face_cur.size()) {
    throw core::ParameterError("association metrics: one entry per current plane expected");
  }
  AssociationCounts c;
  for (std::size_t i = 0; i < prev_of_cur.size(); ++i) {
    const int p = prev_of_cur[i];
    if (p < 0) continue;
    if (p >= static_cast<int>(face_prev.size())) {
      throw core::ParameterError("association metrics: previous plane index out of range");
    }
    if (face_cur[i] < 0 || face_prev[p] < 0) {
      ++c.unmapped;
      continue;
    }
    ++c.matches;
    if (face_cur[i] == face_prev[p]) ++c.correct;
  }
  std::map<int, int> n_prev, n_cur;
  for (int f : face_prev) {
    if (f >= 0) ++n_prev[f];
  }
  for (int f : face_cur) {
    if (f >= 0) ++n_cur[f];
  }
  for (const auto& [f, n] : n_cur) {
    const auto it = n_prev.find(f);
    if (it != n_prev.end()) c.matchable += std::min(n, it->second);
  }
  return c;
}

RigidBodyCounts& RigidBodyCounts::operator+=(const RigidBodyCounts& o) {
  bodies += o.bodies;
  pure_bodies += o.pure_bodies;
  labelled_planes += o.labelled_planes;
  planes_in_majority += o.planes_in_majority;
  moving_groups += o.moving_groups;
  complete_groups += o.complete_groups;
  completeness_sum += o.completeness_sum;
  static_planes += o.static_planes;
  static_in_largest += o.static_in_largest;
  return *this;
}

double RigidBodyCounts::purity() const {
  return labelled_planes ? static_cast<double>(planes_in_majority) / labelled_planes
                         : std::numeric_limits<double>::quiet_NaN();
}
double RigidBodyCounts::completeness() const {
  return moving_groups ? completeness_sum / moving_groups
                       : std::numeric_limits<double>::quiet_NaN();
}
double RigidBodyCounts::staticShare() const {
  return static_planes ? static_cast<double>(static_in_largest) / static_planes
                       : std::numeric_limits<double>::quiet_NaN();
}

RigidBodyCounts evaluateRigidBodies(const std::vector<int>& body_of_plane,
                                    const std::vector<int>& label_of_plane,
                                    const std::vector<bool>& eligible) {
  if (body_of_plane.size() != label_of_plane.size() ||
      (!eligible.empty() && eligible.size() != body_of_plane.size())) {
    throw core::ParameterError("rigid-body metrics: one entry per plane expected");
  }
  RigidBodyCounts c;
  std::map<int, std::map<int, int>> labels_of_body;   // body -> label -> planes
  std::map<int, std::map<int, int>> bodies_of_label;  // label -> body -> eligible planes
  for (std::size_t i = 0; i < body_of_plane.size(); ++i) {
    const int b = body_of_plane[i], l = label_of_plane[i];
    if (b < 0 || l < 0) continue;
    ++labels_of_body[b][l];
    if (eligible.empty() || eligible[i]) ++bodies_of_label[l][b];
  }
  for (const auto& [b, labels] : labels_of_body) {
    int total = 0, most = 0;
    for (const auto& [l, n] : labels) total += n, most = std::max(most, n);
    ++c.bodies;
    if (labels.size() == 1) ++c.pure_bodies;
    c.labelled_planes += total;
    c.planes_in_majority += most;
  }
  for (const auto& [l, bodies] : bodies_of_label) {
    int total = 0, most = 0;
    for (const auto& [b, n] : bodies) total += n, most = std::max(most, n);
    if (l == 0) {
      c.static_planes += total;
      c.static_in_largest += most;
      continue;
    }
    if (total < 2) continue;  // one plane is trivially in one body
    ++c.moving_groups;
    if (most == total) ++c.complete_groups;
    c.completeness_sum += static_cast<double>(most) / total;
  }
  return c;
}

int bodyLabel(const std::vector<int>& planes_of_body, const std::vector<int>& label_of_plane,
              const std::vector<int>& pixels_of_plane) {
  std::map<int, long> px;
  for (int p : planes_of_body) {
    if (p < 0 || p >= static_cast<int>(label_of_plane.size())) {
      throw core::ParameterError("rigid-body metrics: plane index out of range");
    }
    if (label_of_plane[p] >= 0) px[label_of_plane[p]] += pixels_of_plane.at(p);
  }
  int best = -1;
  long most = -1;
  for (const auto& [l, n] : px) {
    if (n > most) best = l, most = n;
  }
  return best;
}

core::SE3 egocentricMotion(const core::SE3& camera_prev, const core::SE3& camera_cur,
                           const core::SE3& object_prev, const core::SE3& object_cur) {
  // Object-frame point X: previous camera point C_{t-1}^-1 O_{t-1} X, current C_t^-1 O_t X.
  return (camera_prev.inverse() * object_prev) * (camera_cur.inverse() * object_cur).inverse();
}

MotionError motionError(const core::SE3& estimate, const core::SE3& truth) {
  const core::SE3 e = truth.inverse() * estimate;
  // atan2 of sin and cos of the angle: acos alone loses precision near 0.
  const core::Mat3& R = e.rotation();
  const double s = 0.5 * core::Vec3(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1)).norm();
  const double c = 0.5 * (R.trace() - 1.0);
  return {e.translation().norm(), std::atan2(s, c) * kRadToDeg};
}

double motionChi2(const core::SE3& estimate, const core::Mat6& covariance, const core::SE3& truth) {
  const core::Vec6 xi = (truth * estimate.inverse()).log();
  const Eigen::LLT<core::Mat6> llt(covariance);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return xi.dot(llt.solve(xi));
}

std::map<int, int> mergeCoplanarFaces(const std::map<int, FacePlane>& faces, double max_angle_deg,
                                      double max_offset) {
  std::map<int, int> rep;
  std::vector<int> reps;
  const double cos_max = std::cos(max_angle_deg / kRadToDeg);
  for (const auto& [id, f] : faces) {  // ascending ids: the representative is the smallest
    int found = id;
    for (int r : reps) {
      const FacePlane& g = faces.at(r);
      if (g.instance == f.instance && f.n.normalized().dot(g.n.normalized()) >= cos_max &&
          std::abs(f.d - g.d) <= max_offset) {
        found = r;
        break;
      }
    }
    if (found == id) reps.push_back(id);
    rep[id] = found;
  }
  return rep;
}

}  // namespace tessera::eval
