#include "slam/map/surfel_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "slam/core/atomic_file.h"
#include "slam/core/error.h"
#include "slam/track/dense_residuals.h"

namespace tessera::map {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// Points nearer than this to the camera are not rendered (behind or on the lens).
constexpr float kMinRenderDepth = 0.05f;

// Camera-frame point and normal of pixel (u, v), or false where the pixel or one of its four
// neighbours at distance kNormalStep has no depth within `tol(z)` of its own (depth edges and
// holes have no normal). Two pixels apart: with one, the axial noise of a structured-light
// sensor at 2-3 m (5-10 mm against a 1 cm QVGA footprint) tilts normals by tens of degrees.
constexpr int kNormalStep = 2;
template <typename Tol>
bool pixelPointNormal(const track::PyramidLevel& L, int u, int v, const Tol& tol,
                      Eigen::Vector3f& p, Eigen::Vector3f& n) {
  const int w = L.depth.cols, h = L.depth.rows, k = kNormalStep;
  if (u < k || v < k || u + k >= w || v + k >= h) return false;
  const float z = L.depth.at<float>(v, u);
  if (!(z > 0.0f)) return false;
  const float zl = L.depth.at<float>(v, u - k), zr = L.depth.at<float>(v, u + k);
  const float zu = L.depth.at<float>(v - k, u), zd = L.depth.at<float>(v + k, u);
  const float t = k * tol(z);
  for (float q : {zl, zr, zu, zd}) {
    if (!(q > 0.0f) || std::abs(q - z) > t) return false;
  }
  const core::Intrinsics& K = L.K;
  auto back = [&](int uu, int vv, float zz) {
    return Eigen::Vector3f(static_cast<float>((uu - K.cx) / K.fx) * zz,
                           static_cast<float>((vv - K.cy) / K.fy) * zz, zz);
  };
  p = back(u, v, z);
  const Eigen::Vector3f du = back(u + k, v, zr) - back(u - k, v, zl);
  const Eigen::Vector3f dv = back(u, v + k, zd) - back(u, v - k, zu);
  n = du.cross(dv);
  const float len = n.norm();
  if (!(len > 0.0f)) return false;
  n /= len;
  if (n.dot(p) > 0.0f) n = -n;  // toward the camera
  return true;
}

}  // namespace

SurfelMap::SurfelMap(const MapOptions& options, const core::DepthNoiseModel& noise)
    : options_(options), noise_(noise) {
  options_.validate();
}

int SurfelMap::stableCount() const {
  return static_cast<int>(
      std::count_if(surfels_.begin(), surfels_.end(), [&](const Surfel& s) { return stable(s); }));
}

FusionStats SurfelMap::fuse(const track::PyramidLevel& level, const core::SE3& T_world_cam,
                            const cv::Mat& static_weight, int frame) {
  if (static_weight.type() != CV_32FC1 || static_weight.size() != level.depth.size()) {
    throw core::ParameterError("SurfelMap::fuse: static weight must be CV_32FC1 of the level's " +
                               std::to_string(level.depth.cols) + "x" +
                               std::to_string(level.depth.rows));
  }
  const MapOptions& o = options_;
  const core::Intrinsics& K = level.K;
  const int w = level.depth.cols, h = level.depth.rows;
  const Eigen::Matrix3f R = T_world_cam.rotation().cast<float>();
  const Eigen::Vector3f t = T_world_cam.translation().cast<float>();
  const Eigen::Matrix3f Rt = R.transpose();
  const float cos_assoc = static_cast<float>(std::cos(o.association_angle_deg * kDegToRad));
  auto assocTol = [&](float z) {
    return static_cast<float>(
        std::max(o.association_min, o.association_sigmas * noise_.axialSigma(z)));
  };
  auto freeTol = [&](float z) {
    return static_cast<float>(
        std::max(o.free_space_min, o.free_space_sigmas * noise_.axialSigma(z)));
  };
  auto weightAt = [&](int u, int v) {
    const float g = static_weight.at<float>(v, u);
    return std::isfinite(g) && g >= o.min_static_weight ? g : 0.0f;
  };

  // 1. Every surfel into the frame: per pixel the surfel nearest in depth to the measurement
  //    among those that are the same surface (the association), whether any surfel is there at
  //    all within the gate (then no new surfel), and free-space violations.
  const int npx = w * h;
  std::vector<int> best(static_cast<size_t>(npx), -1);
  std::vector<float> best_dz(static_cast<size_t>(npx), std::numeric_limits<float>::infinity());
  std::vector<uint8_t> covered(static_cast<size_t>(npx), 0);
  FusionStats st;
  std::vector<uint8_t> remove(surfels_.size(), 0);
  // The projections in fixed stripes (the same bits for any thread count), the per-pixel
  // choices in surfel order.
  const int ns = static_cast<int>(surfels_.size());
  std::vector<int> proj(static_cast<size_t>(ns), -1);
  std::vector<float> proj_dz(static_cast<size_t>(ns), 0.0f);
  std::vector<uint8_t> faces(static_cast<size_t>(ns), 0);
  track::forEachStripe(ns, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const Surfel& s = surfels_[static_cast<size_t>(i)];
      const Eigen::Vector3f pc = Rt * (s.position - t);
      if (!(pc.z() > kMinRenderDepth)) continue;
      const double uf = K.fx * pc.x() / pc.z() + K.cx, vf = K.fy * pc.y() / pc.z() + K.cy;
      const int u = static_cast<int>(std::lround(uf)), v = static_cast<int>(std::lround(vf));
      if (u < 0 || v < 0 || u >= w || v >= h) continue;
      const float zm = level.depth.at<float>(v, u);
      if (!(zm > 0.0f)) continue;
      proj[static_cast<size_t>(i)] = v * w + u;
      proj_dz[static_cast<size_t>(i)] = pc.z() - zm;
      // The candidate must face the camera; the pixel's own normal is checked in step 2.
      faces[static_cast<size_t>(i)] = (Rt * s.normal).dot(pc) < 0.0f ? 1 : 0;
    }
  });
  for (size_t i = 0; i < surfels_.size(); ++i) {
    if (proj[i] < 0) continue;
    const size_t q = static_cast<size_t>(proj[i]);
    const int u = proj[i] % w, v = proj[i] / w;
    const float zm = level.depth.at<float>(v, u);
    const float dz = proj_dz[i];
    if (std::abs(dz) <= assocTol(zm)) {
      covered[q] = 1;
      if (faces[i] && std::abs(dz) < best_dz[q]) {
        best_dz[q] = std::abs(dz);
        best[q] = static_cast<int>(i);
      }
    } else if (dz < -freeTol(zm)) {
      const float wgt = weightAt(u, v);
      if (wgt > 0.0f) {
        Surfel& s = surfels_[i];
        s.confidence -= static_cast<float>(o.free_space_penalty) * wgt;
        if (s.confidence <= 0.0f) remove[i] = 1;
      }
    }
  }

  // 2. Fuse or create, in fixed stripes of rows. A surfel is the candidate of the one pixel its
  //    centre projects to, so no two pixels update the same surfel; new surfels are appended in
  //    stripe order, i.e. row-major as a serial pass would.
  const double half_diag = 0.5 * std::sqrt(static_cast<double>(w) * w + static_cast<double>(h) * h);
  const double inv2s2 = 1.0 / (2.0 * o.radial_sigma * o.radial_sigma);
  const float f = static_cast<float>(0.5 * (K.fx + K.fy));
  std::vector<std::vector<Surfel>> created(static_cast<size_t>(track::kStripes));
  std::vector<int> fused(static_cast<size_t>(track::kStripes), 0);
  track::forEachStripe(
      h,
      [&](int stripe, int v0, int v1) {
        std::vector<Surfel>& made = created[static_cast<size_t>(stripe)];
        made.clear();
        for (int v = v0; v < v1; ++v) {
          for (int u = 0; u < w; ++u) {
            const float g = weightAt(u, v);
            if (g <= 0.0f) continue;
            const float z = level.depth.at<float>(v, u);
            if (!(z > 0.0f) || z > o.max_depth) continue;
            Eigen::Vector3f pc, nc;
            if (!pixelPointNormal(level, u, v, assocTol, pc, nc)) continue;
            const double du = u - K.cx, dv = v - K.cy;
            const double r2 = (du * du + dv * dv) / (half_diag * half_diag);
            const float wobs = g * static_cast<float>(std::exp(-r2 * inv2s2));
            if (!(wobs > 0.0f)) continue;
            const float cos_view = std::abs(nc.dot(pc.normalized()));
            const float radius =
                static_cast<float>(std::sqrt(2.0)) * z / f / std::max(cos_view, 0.25f);
            const Eigen::Vector3f pw = R * pc + t, nw = R * nc;
            const float grey = level.grey.at<float>(v, u);
            const size_t q = static_cast<size_t>(v * w + u);
            const int b = best[q];
            if (b >= 0 && !remove[static_cast<size_t>(b)] &&
                surfels_[static_cast<size_t>(b)].normal.dot(nw) >= cos_assoc) {
              Surfel& s = surfels_[static_cast<size_t>(b)];
              const float c = s.confidence, sum = c + wobs;
              s.position = (c * s.position + wobs * pw) / sum;
              const Eigen::Vector3f nn = c * s.normal + wobs * nw;
              if (nn.norm() > 0.0f) s.normal = nn.normalized();
              s.grey = (c * s.grey + wobs * grey) / sum;
              s.radius = std::min(s.radius, radius);
              s.confidence = sum;
              ++fused[static_cast<size_t>(stripe)];
            } else if (!covered[q]) {
              Surfel s;
              s.position = pw;
              s.normal = nw;
              s.grey = grey;
              s.radius = radius;
              s.confidence = wobs;
              s.first_seen = frame;
              made.push_back(s);
            }
          }
        }
      },
      w);
  for (int k = 0; k < track::kStripes; ++k) {
    st.fused += fused[static_cast<size_t>(k)];
    st.created += static_cast<int>(created[static_cast<size_t>(k)].size());
    surfels_.insert(surfels_.end(), created[static_cast<size_t>(k)].begin(),
                    created[static_cast<size_t>(k)].end());
  }

  // 3. Remove free-space violators and unstable surfels past their window (stable order).
  size_t out = 0;
  for (size_t i = 0; i < surfels_.size(); ++i) {
    const Surfel& s = surfels_[i];
    const bool freed = i < remove.size() && remove[i];
    const bool expired = !stable(s) && frame - s.first_seen > o.unstable_frames;
    if (freed) ++st.freed;
    if (!freed && expired) ++st.expired;
    if (freed || expired) continue;
    surfels_[out++] = s;
  }
  surfels_.resize(out);
  return st;
}

Prediction SurfelMap::render(const core::SE3& T_world_cam, const core::Intrinsics& K,
                             double min_confidence) const {
  const float cmin =
      static_cast<float>(min_confidence < 0 ? options_.stable_confidence : min_confidence);
  const int w = K.width, h = K.height;
  Prediction pr;
  pr.grey = cv::Mat(h, w, CV_32FC1, cv::Scalar(0.0f));
  pr.depth = cv::Mat(h, w, CV_32FC1, cv::Scalar(0.0f));
  const Eigen::Matrix3f Rt = T_world_cam.rotation().transpose().cast<float>();
  const Eigen::Vector3f t = T_world_cam.translation().cast<float>();
  const float fx = static_cast<float>(K.fx), fy = static_cast<float>(K.fy);
  const float cx = static_cast<float>(K.cx), cy = static_cast<float>(K.cy);
  const int max_r = options_.max_splat_pixels;
  // Each visible stable surfel as a splat: its centre's pixel position, camera-frame point and
  // normal, and its pixel radius.
  struct Splat {
    float uf, vf;
    int uc, vc;  ///< the centre's pixel
    Eigen::Vector3f pc, nc;
    float facing, radius;
    int r;
    float reach2;  ///< squared pixel distance beyond which the disc cannot reach
    const Surfel* s;
  };
  // Built in fixed stripes of surfels; stripe by stripe they are in the serial order.
  std::vector<std::vector<Splat>> parts(static_cast<size_t>(track::kStripes));
  track::forEachStripe(static_cast<int>(surfels_.size()), [&](int stripe, int begin, int end) {
    std::vector<Splat>& part = parts[static_cast<size_t>(stripe)];
    part.clear();
    for (int i = begin; i < end; ++i) {
      const Surfel& s = surfels_[static_cast<size_t>(i)];
      if (!(s.confidence >= cmin)) continue;
      const Eigen::Vector3f pc = Rt * (s.position - t);
      if (!(pc.z() > kMinRenderDepth)) continue;
      const Eigen::Vector3f nc = Rt * s.normal;
      const float facing = nc.dot(pc);
      if (!(facing < 0.0f)) continue;  // seen from behind
      const float uf = fx * pc.x() / pc.z() + cx, vf = fy * pc.y() / pc.z() + cy;
      const int r = std::min(max_r, static_cast<int>(s.radius * 0.5f * (fx + fy) / pc.z()));
      if (uf + r < -0.5f || vf + r < -0.5f || uf - r > w - 0.5f || vf - r > h - 0.5f) continue;
      const float reach = s.radius * 0.5f * (fx + fy) / pc.z() + 0.5f;
      part.push_back({uf, vf, static_cast<int>(std::lround(uf)), static_cast<int>(std::lround(vf)),
                      pc, nc, facing, s.radius, r, reach * reach, &s});
    }
  });
  // The splats in serial order: stripe by stripe (no copy into one list: at 50 k+ splats the
  // copy into fresh memory cost as much as a rasterisation pass).
  std::vector<const Splat*> splats;
  size_t total = 0;
  for (const std::vector<Splat>& part : parts) total += part.size();
  splats.reserve(total);
  for (const std::vector<Splat>& part : parts)
    for (const Splat& sp : part) splats.push_back(&sp);
  // Depth where pixel (u, v)'s ray meets the splat's disc, n . (z ray) = n . p, or 0 where the
  // ray misses the disc (the centre pixel always gets the centre's depth): splats must not
  // spread a surface beyond its own footprint, or silhouettes grow into the background and
  // bias the geometric residuals of every edge.
  auto depthAt = [&](const Splat& sp, int u, int v, bool centre) {
    if (centre) return sp.pc.z();
    const Eigen::Vector3f ray((u - cx) / fx, (v - cy) / fy, 1.0f);
    const float denom = sp.nc.dot(ray);
    if (!(std::abs(denom) > 1e-3f)) return 0.0f;
    const float zi = sp.facing / denom;
    if (!(zi > kMinRenderDepth) || (zi * ray - sp.pc).norm() > sp.radius) return 0.0f;
    return zi;
  };
  // The splat's pixels in rows [v0, v1).
  auto forPixels = [&](const Splat& sp, int v0, int v1, auto&& body) {
    const int uc = sp.uc, vc = sp.vc;
    for (int v = std::max(v0, vc - sp.r); v <= std::min(v1 - 1, vc + sp.r); ++v) {
      for (int u = std::max(0, uc - sp.r); u <= std::min(w - 1, uc + sp.r); ++u) {
        // The disc's image is within its radius over the depth of its centre (plus half a
        // pixel): a cheap test before the ray's.
        const float du = u - sp.uf, dv = v - sp.vf;
        if (du * du + dv * dv > sp.reach2 && !(u == uc && v == vc)) continue;
        const float z = depthAt(sp, u, v, u == uc && v == vc);
        if (z > 0.0f) body(u, v, z);
      }
    }
  };
  // Pass 1: the nearest surface per pixel. Pass 2: every splat on that surface (within the
  // association gate of it) blended with a Gaussian of its centre's pixel distance, so the
  // prediction's intensity is that of the surfels over the pixel, not of whichever one of the
  // overlapping splats is a millimetre nearer (which would shift slanted textures). Both in
  // fixed bands of rows, each visiting the splats whose rows reach it in splat order: a pixel
  // sees its splats in the serial order whatever the thread count. (Testing every splat in
  // every band instead cost 2 x kStripes passes over all of them.)
  std::vector<int> band_of_row(static_cast<size_t>(std::max(h, 0)));
  for (int b = 0; b < track::kStripes; ++b) {
    const int v0 = static_cast<int>(static_cast<long long>(h) * b / track::kStripes);
    const int v1 = static_cast<int>(static_cast<long long>(h) * (b + 1) / track::kStripes);
    for (int v = v0; v < v1; ++v) band_of_row[static_cast<size_t>(v)] = b;
  }
  std::vector<std::vector<int>> in_band(static_cast<size_t>(track::kStripes));
  for (size_t i = 0; i < splats.size(); ++i) {
    const Splat& sp = *splats[i];
    const int top = std::max(0, sp.vc - sp.r), bottom = std::min(h - 1, sp.vc + sp.r);
    if (top > bottom) continue;
    for (int b = band_of_row[static_cast<size_t>(top)];
         b <= band_of_row[static_cast<size_t>(bottom)]; ++b)
      in_band[static_cast<size_t>(b)].push_back(static_cast<int>(i));
  }
  cv::Mat zmin(h, w, CV_32FC1, cv::Scalar(0.0f));
  cv::Mat wsum(h, w, CV_32FC1, cv::Scalar(0.0f));
  cv::Mat gate(h, w, CV_32FC1, cv::Scalar(0.0f));
  const MapOptions& o = options_;
  // A splat pixel as pass 1 found it, so that pass 2 does not intersect the ray again.
  struct Hit {
    int splat;
    int u, v;
    float z;
  };
  track::forEachStripe(
      h,
      [&](int band, int v0, int v1) {
        if (v0 >= v1) return;
        const std::vector<int>& mine = in_band[static_cast<size_t>(band)];
        // Reused by the worker thread from call to call (fresh pages every frame cost more than
        // the pass itself); cleared, so the contents never depend on an earlier call.
        thread_local std::vector<Hit> hits;
        hits.clear();
        for (int i : mine) {
          forPixels(*splats[static_cast<size_t>(i)], v0, v1, [&](int u, int v, float z) {
            float& m = zmin.at<float>(v, u);
            if (m == 0.0f || z < m) m = z;
            hits.push_back({i, u, v, z});
          });
        }
        // The gate of every pixel's nearest surface, once per pixel.
        for (int v = v0; v < v1; ++v) {
          const float* m = zmin.ptr<float>(v);
          float* g = gate.ptr<float>(v);
          for (int u = 0; u < w; ++u) {
            if (m[u] > 0.0f)
              g[u] = static_cast<float>(
                  std::max(o.association_min, o.association_sigmas * noise_.axialSigma(m[u])));
          }
        }
        for (const Hit& hit : hits) {
          const Splat& sp = *splats[static_cast<size_t>(hit.splat)];
          const int u = hit.u, v = hit.v;
          const float z = hit.z;
          if (z - zmin.at<float>(v, u) > gate.at<float>(v, u)) continue;
          const float du = u - sp.uf, dv = v - sp.vf;
          const float wt = std::exp(-(du * du + dv * dv) / (2.0f * 0.5f * 0.5f));
          wsum.at<float>(v, u) += wt;
          pr.depth.at<float>(v, u) += wt * z;
          pr.grey.at<float>(v, u) += wt * sp.s->grey;
        }
        for (int v = v0; v < v1; ++v) {
          const float* ws = wsum.ptr<float>(v);
          float* zr = pr.depth.ptr<float>(v);
          float* gr = pr.grey.ptr<float>(v);
          for (int u = 0; u < w; ++u) {
            if (ws[u] > 1e-6f) {
              zr[u] /= ws[u];
              gr[u] /= ws[u];
            } else {
              zr[u] = gr[u] = 0.0f;
            }
          }
        }
      },
      w);
  pr.valid = cv::countNonZero(pr.depth > 0.0f);
  return pr;
}

void SurfelMap::writePly(const std::string& path) const {
  const int n = stableCount();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment tessera surfel map\n";
  out += "element vertex " + std::to_string(n) + "\n";
  out +=
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property float radius\nproperty float confidence\nend_header\n";
  auto putFloat = [&](float v) {
    char b[4];
    std::memcpy(b, &v, 4);  // x86 / ARM: little endian (checked below)
    out.append(b, 4);
  };
  const uint16_t probe = 1;
  uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  if (first != 1) throw core::InputError(path, "PLY writer needs a little-endian host");
  for (const Surfel& s : surfels_) {
    if (!stable(s)) continue;
    for (int k = 0; k < 3; ++k) putFloat(s.position[k]);
    for (int k = 0; k < 3; ++k) putFloat(s.normal[k]);
    const auto g = static_cast<uint8_t>(std::clamp(std::lround(s.grey * 255.0f), 0L, 255L));
    out.append(3, static_cast<char>(g));
    putFloat(s.radius);
    putFloat(s.confidence);
  }
  core::writeFileAtomically(path, out);
}

}  // namespace tessera::map
