#include "slam/track/frame_pyramid.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "slam/core/error.h"
#include "slam/track/depth_smoothing.h"

namespace tessera::track {

namespace {

// Reductions by k x k blocks (the remainder rows and columns are dropped), row by row, so k = 2
// sums in the same order as the 2x2 halving it generalises. Grey: the mean of the block.
void reduceGrey(const cv::Mat& grey, int k, cv::Mat& out) {
  const int w = grey.cols / k, h = grey.rows / k;
  out.create(h, w, CV_32FC1);
  const float inv_area = 1.0f / static_cast<float>(k * k);
  for (int v = 0; v < h; ++v) {
    float* go = out.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      float gsum = 0.0f;
      for (int r = 0; r < k; ++r) {
        const float* g = grey.ptr<float>(k * v + r) + k * u;
        for (int c = 0; c < k; ++c) gsum += g[c];
      }
      go[u] = inv_area * gsum;
    }
  }
}

// Depth: the mean of the block's valid samples that lie within the merge tolerance of the
// nearest one (no averaging across occlusion edges).
void reduceDepth(const cv::Mat& depth, int k, const TrackOptions& o, cv::Mat& out) {
  const int w = depth.cols / k, h = depth.rows / k;
  out.create(h, w, CV_32FC1);
  std::vector<const float*> d(static_cast<size_t>(k));
  for (int v = 0; v < h; ++v) {
    for (int r = 0; r < k; ++r) d[static_cast<size_t>(r)] = depth.ptr<float>(k * v + r);
    float* dout = out.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const int a = k * u;
      float zmin = 0.0f;
      for (int r = 0; r < k; ++r) {
        for (int c = 0; c < k; ++c) {
          const float z = d[static_cast<size_t>(r)][a + c];
          if (z > 0.0f && (zmin == 0.0f || z < zmin)) zmin = z;
        }
      }
      if (zmin == 0.0f) {
        dout[u] = 0.0f;
        continue;
      }
      const float tol = static_cast<float>(o.depth_merge_abs + o.depth_merge_rel * zmin);
      float sum = 0.0f;
      int n = 0;
      for (int r = 0; r < k; ++r) {
        for (int c = 0; c < k; ++c) {
          const float z = d[static_cast<size_t>(r)][a + c];
          if (z > 0.0f && z - zmin <= tol) {
            sum += z;
            ++n;
          }
        }
      }
      dout[u] = sum / static_cast<float>(n);
    }
  }
}

// The finest level's grey image low-passed by TrackOptions::grey_blur_sigma (a copy; the input
// itself when the blur is off).
cv::Mat blurred(const cv::Mat& grey, const TrackOptions& o) {
  const double sigma =
      o.grey_blur_sigma >= 0.0 ? o.grey_blur_sigma : (o.estimate_gamma ? 0.0 : kAutoGreyBlurSigma);
  if (!(sigma > 0.0)) return grey;
  cv::Mat out;
  cv::GaussianBlur(grey, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  return out;
}

// Grey gradients (when `grey`) and depth gradients of a level.
void gradients(PyramidLevel& L, const TrackOptions& o, bool grey = true) {
  const int w = L.grey.cols, h = L.grey.rows;
  if (grey) {
    L.grey_dx.create(h, w, CV_32FC1);
    L.grey_dy.create(h, w, CV_32FC1);
  }
  L.depth_dx.create(h, w, CV_32FC1);
  L.depth_dy.create(h, w, CV_32FC1);
  // Depth difference of two valid neighbours, or nothing when either is invalid or they are
  // farther apart than the merge tolerance (an occlusion edge has no meaningful derivative).
  auto diff = [&](float a, float b, float& out) {
    if (a <= 0.0f || b <= 0.0f) return false;
    const float tol = static_cast<float>(o.depth_merge_abs + o.depth_merge_rel * std::min(a, b));
    if (std::abs(a - b) > tol) return false;
    out = a - b;
    return true;
  };
  auto centralDepth = [&](float prev, float here, float next) {
    float f = 0, b = 0;
    const bool hf = diff(next, here, f), hb = diff(here, prev, b);
    if (hf && hb) return 0.5f * (f + b);
    if (hf) return f;
    if (hb) return b;
    return 0.0f;
  };
  // A difference over the neighbours that exist (grey_needs_depth: those with depth).
  auto oneSided = [](bool has_a, bool has_b, float here, float a, float b) {
    if (has_a && has_b) return 0.5f * (b - a);
    if (has_b) return b - here;
    if (has_a) return here - a;
    return 0.0f;
  };
  for (int v = 0; v < h; ++v) {
    const float* g = L.grey.ptr<float>(v);
    const float* gu = L.grey.ptr<float>(std::max(v - 1, 0));
    const float* gd = L.grey.ptr<float>(std::min(v + 1, h - 1));
    const float* d = L.depth.ptr<float>(v);
    const float* du = L.depth.ptr<float>(std::max(v - 1, 0));
    const float* dd = L.depth.ptr<float>(std::min(v + 1, h - 1));
    const float sy = (v == 0 || v == h - 1) ? 1.0f : 0.5f;
    float* gx = L.grey_dx.ptr<float>(v);
    float* gy = L.grey_dy.ptr<float>(v);
    float* zx = L.depth_dx.ptr<float>(v);
    float* zy = L.depth_dy.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const int ul = std::max(u - 1, 0), ur = std::min(u + 1, w - 1);
      const float sx = (u == 0 || u == w - 1) ? 1.0f : 0.5f;
      if (grey && !L.grey_needs_depth) {
        gx[u] = sx * (g[ur] - g[ul]);
        gy[u] = sy * (gd[u] - gu[u]);
      } else if (grey) {
        // Only neighbours with a surface have an intensity (one-sided next to a hole).
        gx[u] = oneSided(u > 0 && d[u - 1] > 0.0f, u + 1 < w && d[u + 1] > 0.0f, g[u],
                         u > 0 ? g[u - 1] : 0.0f, u + 1 < w ? g[u + 1] : 0.0f);
        gy[u] = oneSided(v > 0 && du[u] > 0.0f, v + 1 < h && dd[u] > 0.0f, g[u], gu[u], gd[u]);
      }
      if (d[u] <= 0.0f) {
        zx[u] = zy[u] = 0.0f;
        continue;
      }
      zx[u] = centralDepth(u > 0 ? d[u - 1] : 0.0f, d[u], u + 1 < w ? d[u + 1] : 0.0f);
      zy[u] = centralDepth(v > 0 ? du[u] : 0.0f, d[u], v + 1 < h ? dd[u] : 0.0f);
    }
  }
  L.valid = cv::countNonZero(L.depth > 0.0f);
}

}  // namespace

PyramidLevel buildLevel(const cv::Mat& grey, const cv::Mat& depth, const core::Intrinsics& K,
                        const TrackOptions& o) {
  if (grey.type() != CV_32FC1 || depth.type() != CV_32FC1) {
    throw core::ParameterError("buildLevel: grey and depth must be CV_32FC1");
  }
  if (grey.size() != depth.size() || K.width != grey.cols || K.height != grey.rows) {
    throw core::ParameterError("buildLevel: grey " + std::to_string(grey.cols) + "x" +
                               std::to_string(grey.rows) + ", depth " + std::to_string(depth.cols) +
                               "x" + std::to_string(depth.rows) + " and intrinsics " +
                               std::to_string(K.width) + "x" + std::to_string(K.height) +
                               " must agree");
  }
  PyramidLevel L;
  L.grey = grey;
  L.depth = depth;
  L.K = K;
  L.grey_needs_depth = true;  // before gradients(): they then skip holes
  gradients(L, o);
  return L;
}

int finestReduction(int width, int height, int finest_width) {
  int k = std::max(1, width / std::max(1, finest_width));
  while (k > 1 && (width / k < 8 || height / k < 6)) --k;
  return k;
}

double finestNoiseScale(int k, const TrackOptions& o) {
  return std::min(
      1.0, std::pow(static_cast<double>(o.noise_reference_block) / k, o.noise_scale_exponent));
}

FramePyramid FramePyramid::build(const cv::Mat& bgr, const cv::Mat& depth,
                                 const core::Intrinsics& K, const TrackOptions& o) {
  o.validate();
  if (bgr.empty() || depth.empty()) {
    throw core::ParameterError("FramePyramid::build: empty colour or depth image");
  }
  if (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC1) {
    throw core::ParameterError(
        "FramePyramid::build: colour image must be CV_8UC3 (BGR) or CV_8UC1");
  }
  if (depth.type() != CV_32FC1) {
    throw core::ParameterError("FramePyramid::build: depth must be CV_32FC1 in metres");
  }
  if (bgr.size() != depth.size()) {
    throw core::ParameterError("FramePyramid::build: colour " + std::to_string(bgr.cols) + "x" +
                               std::to_string(bgr.rows) + " and depth " +
                               std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                               " differ in size");
  }
  if (K.width != bgr.cols || K.height != bgr.rows) {
    throw core::ParameterError("FramePyramid::build: intrinsics are for " +
                               std::to_string(K.width) + "x" + std::to_string(K.height) +
                               ", the images are " + std::to_string(bgr.cols) + "x" +
                               std::to_string(bgr.rows));
  }
  // One reduction by k x k blocks to the finest level, then the pyramid; check the coarsest
  // size first.
  const int k = finestReduction(bgr.cols, bgr.rows, o.finest_width);
  const int w = bgr.cols / k, h = bgr.rows / k;
  int wc = w, hc = h;
  for (int l = 1; l < o.pyramid_levels; ++l) {
    wc /= 2;
    hc /= 2;
  }
  if (wc < 8 || hc < 6) {
    throw core::ParameterError("FramePyramid::build: " + std::to_string(o.pyramid_levels) +
                               " levels from " + std::to_string(w) + "x" + std::to_string(h) +
                               " end below 8x6 pixels");
  }

  cv::Mat grey8, grey;
  if (bgr.channels() == 3) {
    cv::cvtColor(bgr, grey8, cv::COLOR_BGR2GRAY);  // ITU-R 601 weights
  } else {
    grey8 = bgr;
  }
  grey8.convertTo(grey, CV_32F, 1.0 / 255.0);
  cv::Mat z(depth.size(), CV_32FC1);
  const float zmin = static_cast<float>(o.min_depth), zmax = static_cast<float>(o.max_depth);
  for (int v = 0; v < depth.rows; ++v) {
    const float* s = depth.ptr<float>(v);
    float* t = z.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const float d = s[u];
      t[u] = (std::isfinite(d) && d >= zmin && d <= zmax && d > 0.0f) ? d : 0.0f;
    }
  }

  FramePyramid p;
  p.input_size_ = bgr.size();
  p.input_K_ = K;
  core::Intrinsics Kl = K;
  if (k > 1) {
    cv::Mat g2, z2;
    reduceGrey(grey, k, g2);
    reduceDepth(z, k, o, z2);
    grey = g2;
    z = z2;
    Kl = Kl.scaled(1.0 / k);
    Kl.width = grey.cols;
    Kl.height = grey.rows;
  }
  p.input_scale_ = k;
  const float noise_scale = static_cast<float>(finestNoiseScale(k, o));
  grey = blurred(grey, o);
  p.levels_.resize(static_cast<size_t>(o.pyramid_levels));
  for (int l = 0; l < o.pyramid_levels; ++l) {
    PyramidLevel& L = p.levels_[static_cast<size_t>(l)];
    if (l == 0) {
      L.grey = grey;
      L.depth = z;
      L.K = Kl;
    } else {
      const PyramidLevel& up = p.levels_[static_cast<size_t>(l - 1)];
      reduceGrey(up.grey, 2, L.grey);
      reduceDepth(up.depth, 2, o, L.depth);
      L.K = up.K.scaled(0.5);
      L.K.width = L.grey.cols;
      L.K.height = L.grey.rows;
    }
    L.noise_scale = noise_scale;
    gradients(L, o);
  }
  if (o.depth_smooth_radius > 0) {
    // The levels for the alignment: the same grey images (and grey gradients) and pixels, the
    // finest depth denoised and every coarser depth reduced from it. Their depth and depth
    // gradient images are their own: created empty, not written into the shared raw ones.
    p.alignment_.resize(p.levels_.size());
    for (size_t l = 0; l < p.levels_.size(); ++l) {
      PyramidLevel& A = p.alignment_[l];
      A = p.levels_[l];
      A.depth = cv::Mat();
      A.depth_dx = cv::Mat();
      A.depth_dy = cv::Mat();
      if (l == 0) {
        A.depth = smoothDepthPairs(p.levels_[0].depth, o.depth_smooth_radius, o.depth_merge_abs,
                                   o.depth_merge_rel);
      } else {
        reduceDepth(p.alignment_[l - 1].depth, 2, o, A.depth);
      }
      gradients(A, o, false);
    }
  }
  return p;
}

}  // namespace tessera::track
