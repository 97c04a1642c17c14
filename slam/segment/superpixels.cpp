#include "slam/segment/superpixels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "slam/core/error.h"
#include "slam/segment/row_chunks.h"

namespace tessera::segment {

namespace {

// Sums over the masked full-resolution children of one SLIC-resolution pixel.
struct CellSums {
  float n = 0;
  float z = 0, x = 0, y = 0;  // 3D point, m
  float u = 0, v = 0;         // full-resolution pixel coordinates
  float b = 0, g = 0, r = 0;  // colour
};

// The centres in structure-of-arrays form: the assignment loop reads 7 floats per candidate.
struct Centres {
  std::vector<float> x, y, c0, c1, c2, z, inv_z;
  std::vector<std::uint8_t> active;
  void resize(std::size_t n) {
    for (auto* v : {&x, &y, &c0, &c1, &c2, &z, &inv_z}) v->assign(n, 0.0f);
    active.assign(n, 0);
  }
};

}  // namespace

// Every buffer of one run, kept across frames by a SuperpixelScratch.
struct SuperpixelScratch::Buffers {
  std::vector<CellSums> sums;
  std::vector<int> index, row_start, cell, label, lo_col, lo_row;
  std::vector<float> best, px, py, pz, p0, p1, p2;
  Centres centres;
  std::vector<double> acc;
  std::vector<int> dense_label, low, piece, stack;  // connectivity step
  std::vector<std::array<double, 9>> stats;
};

SuperpixelScratch::SuperpixelScratch() : buffers(std::make_unique<Buffers>()) {}
SuperpixelScratch::~SuperpixelScratch() = default;
SuperpixelScratch::SuperpixelScratch(SuperpixelScratch&&) noexcept = default;
SuperpixelScratch& SuperpixelScratch::operator=(SuperpixelScratch&&) noexcept = default;

namespace {

class MaskedSlic {
 public:
  MaskedSlic(const cv::Mat& bgr, const OrganizedCloud& cloud, const cv::Mat& plane_labels,
             const SegmentOptions& o, SuperpixelScratch::Buffers& buf)
      : o_(o),
        f_(o.superpixel_downsample),
        sums_(buf.sums),
        index_(buf.index),
        row_start_(buf.row_start),
        cell_(buf.cell),
        label_(buf.label),
        lo_col_(buf.lo_col),
        lo_row_(buf.lo_row),
        best_(buf.best),
        px_(buf.px),
        py_(buf.py),
        pz_(buf.pz),
        p0_(buf.p0),
        p1_(buf.p1),
        p2_(buf.p2),
        centres_(buf.centres),
        acc_(buf.acc),
        lab_(buf.dense_label),
        out_(buf.low),
        piece_(buf.piece),
        stack_(buf.stack) {
    const int W = cloud.width(), H = cloud.height();
    w_ = (W + f_ - 1) / f_;
    h_ = (H + f_ - 1) / f_;
    step_ = std::max(2.0f, static_cast<float>(o.superpixelSizeFor(W)) / f_);
    gx_ = std::max(1, static_cast<int>(std::ceil(w_ / step_)));
    gy_ = std::max(1, static_cast<int>(std::ceil(h_ / step_)));
    use_color_ = !bgr.empty();

    // One pass over the full-resolution image: sums over the masked children only, so neither
    // plane pixels nor invalid depth leak into a super-pixel's colour, depth or statistics.
    std::vector<int> low_col(W);
    for (int u = 0; u < W; ++u) low_col[u] = u / f_;
    auto masked = [&](const int* pl, const float* z, int u) { return pl[u] < 0 && z[u] > 0.0f; };
    // Pass 1: which SLIC pixels have a masked child (parallel over SLIC rows, each writes only
    // its own row). Pass 2 numbers them in raster order, so the sums and features are compact
    // (a quarter of the SLIC image is typical, not all of it).
    std::vector<int>& dense = lab_;  // reused by the connectivity step later
    dense.assign(static_cast<std::size_t>(w_) * h_, -1);
    forEachRowChunk(h_, o.parallel, [&](int, int y0, int y1) {
      for (int v = y0 * f_; v < std::min(H, y1 * f_); ++v) {
        const int* pl = plane_labels.ptr<int>(v);
        const float* z = cloud.z.ptr<float>(v);
        int* row = dense.data() + static_cast<std::size_t>(v / f_) * w_;
        for (int u = 0; u < W; ++u) {
          if (masked(pl, z, u)) row[low_col[u]] = 0;
        }
      }
    });
    index_.clear();
    row_start_.assign(h_ + 1, 0);
    for (int y = 0; y < h_; ++y) {
      row_start_[y] = static_cast<int>(index_.size());
      for (int x = 0; x < w_; ++x) {
        const int i = y * w_ + x;
        if (dense[i] < 0) continue;
        dense[i] = static_cast<int>(index_.size());
        index_.push_back(i);
      }
    }
    // Pass 3: sums over the masked children only, so neither plane pixels nor invalid depth leak
    // into a super-pixel's colour, depth or statistics (parallel over SLIC rows, children in
    // fixed order).
    const std::size_t n = index_.size();
    sums_.assign(n, CellSums{});
    forEachRowChunk(h_, o.parallel, [&](int, int y0, int y1) {
      for (int v = y0 * f_; v < std::min(H, y1 * f_); ++v) {
        const cv::Vec3f* p = cloud.xyz.ptr<cv::Vec3f>(v);
        const float* z = cloud.z.ptr<float>(v);
        const int* pl = plane_labels.ptr<int>(v);
        const cv::Vec3b* c = use_color_ ? bgr.ptr<cv::Vec3b>(v) : nullptr;
        const int* row = dense.data() + static_cast<std::size_t>(v / f_) * w_;
        for (int u = 0; u < W; ++u) {
          if (!masked(pl, z, u)) continue;
          CellSums& s = sums_[row[low_col[u]]];
          s.n += 1;
          s.x += p[u][0], s.y += p[u][1], s.z += p[u][2];
          s.u += u, s.v += v;
          if (c) s.b += c[u][0], s.g += c[u][1], s.r += c[u][2];
        }
      }
    });
    // Features of the masked SLIC pixels, in the same raster order.
    for (auto* vec : {&px_, &py_, &pz_, &p0_, &p1_, &p2_}) vec->resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const CellSums& s = sums_[k];
      const float inv = 1.0f / s.n;
      px_[k] = static_cast<float>(index_[k] % w_);
      py_[k] = static_cast<float>(index_[k] / w_);
      pz_[k] = s.z * inv;
      // ITU-R 601 luma and chroma (0..255): a cheap linear opponent space. CIELAB's perceptual
      // uniformity is not worth its conversion cost at 16 px granularity.
      const float b = s.b * inv, g = s.g * inv, r = s.r * inv;
      const float luma = 0.299f * r + 0.587f * g + 0.114f * b;
      p0_[k] = luma;
      p1_[k] = 128.0f + 0.564f * (b - luma);
      p2_[k] = 128.0f + 0.713f * (r - luma);
    }
    row_start_[h_] = static_cast<int>(index_.size());
  }

  // Labels at the SLIC resolution (-1 outside the mask), connected and compact.
  const std::vector<int>& run() {
    const int n = static_cast<int>(index_.size());
    cell_.resize(n);
    for (int i = 0; i < n; ++i) cell_[i] = cellOf(px_[i], py_[i]);
    // First candidate cell column of every pixel and first candidate cell row of every row:
    // the nearer neighbour cell on the side of the pixel's cell it lies in.
    auto lowNeighbour = [&](float coord, int cells) {
      const float f = coord / step_;
      const int c = std::min(cells - 1, static_cast<int>(f));
      return std::max(0, f - c < 0.5f ? c - 1 : c);
    };
    lo_col_.resize(n);
    for (int i = 0; i < n; ++i) lo_col_[i] = lowNeighbour(px_[i], gx_);
    lo_row_.resize(h_);
    for (int y = 0; y < h_; ++y) lo_row_[y] = lowNeighbour(static_cast<float>(y), gy_);
    best_.assign(n, 0.0f);
    label_.assign(n, -1);
    initCentres();
    for (int it = 0; it < o_.superpixel_iterations; ++it) {
      assign();
      update();
    }
    return enforceConnectivity();
  }

  // Sums per masked SLIC pixel, in the order of index() (dense positions in the SLIC image).
  const std::vector<CellSums>& sums() const { return sums_; }
  const std::vector<int>& index() const { return index_; }
  int width() const { return w_; }

 private:
  int cellOf(float x, float y) const {
    const int cx = std::min(gx_ - 1, static_cast<int>(x / step_));
    const int cy = std::min(gy_ - 1, static_cast<int>(y / step_));
    return cy * gx_ + cx;
  }

  void setCentre(int c, double n, double x, double y, double c0, double c1, double c2, double z) {
    const double i = 1.0 / n;
    centres_.x[c] = static_cast<float>(x * i);
    centres_.y[c] = static_cast<float>(y * i);
    centres_.c0[c] = static_cast<float>(c0 * i);
    centres_.c1[c] = static_cast<float>(c1 * i);
    centres_.c2[c] = static_cast<float>(c2 * i);
    centres_.z[c] = static_cast<float>(z * i);
    centres_.inv_z[c] = 1.0f / centres_.z[c];
  }

  // Centre c = the mean of the pixels `owner` gives it: its grid cell's pixels at the start,
  // its assigned pixels afterwards. A centre that owns nothing keeps its previous value.
  void recompute(const std::vector<int>& owner) {
    const std::size_t nc = static_cast<std::size_t>(gx_) * gy_;
    std::vector<double>& acc = acc_;
    acc.assign(nc * 7, 0.0);
    for (std::size_t i = 0; i < owner.size(); ++i) {
      double* a = &acc[owner[i] * 7];
      a[0] += 1, a[1] += px_[i], a[2] += py_[i], a[3] += p0_[i], a[4] += p1_[i], a[5] += p2_[i],
          a[6] += pz_[i];
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const double* a = &acc[c * 7];
      if (a[0] == 0) continue;
      setCentre(static_cast<int>(c), a[0], a[1], a[2], a[3], a[4], a[5], a[6]);
      centres_.active[c] = 1;
    }
  }

  void initCentres() {
    centres_.resize(static_cast<std::size_t>(gx_) * gy_);
    recompute(cell_);
  }

  void update() { recompute(label_); }

  // Each pixel looks at the centres of the 2x2 cells nearest to it (its own and the neighbours
  // on the side of the cell it lies in): SLIC's 2S x 2S search window seen from the pixel side,
  // since a centre more than S away along an axis is outside its window. Rows are independent,
  // so the loop parallelises without changing the result, and a run of pixels of a row that
  // share their four candidates is scanned once per candidate (a loop that vectorises). A
  // pixel's own cell always has a centre (seeded from its pixels, never removed), so every
  // masked pixel gets a label; ties go to the first candidate in (row, column) order.
  void assign() {
    const float inv_s2 = 1.0f / (step_ * step_);
    const float inv_c2 =
        use_color_
            ? static_cast<float>(1.0 / (o_.superpixel_color_scale * o_.superpixel_color_scale))
            : 0.0f;
    const float inv_d2 =
        static_cast<float>(1.0 / (o_.superpixel_depth_scale * o_.superpixel_depth_scale));
    const Centres& C = centres_;
    forEachRowChunk(h_, o_.parallel, [&](int, int y0, int y1) {
      for (int y = y0; y < y1; ++y) {
        const int ny_lo = lo_row_[y], ny_hi = std::min(gy_ - 1, ny_lo + 1);
        const int end = row_start_[y + 1];
        for (int i = row_start_[y]; i < end;) {
          const int nx_lo = lo_col_[i];
          int j = i + 1;
          while (j < end && lo_col_[j] == nx_lo) ++j;
          const int nx_hi = std::min(gx_ - 1, nx_lo + 1);
          float* best = best_.data();
          int* label = label_.data();
          const float *px = px_.data(), *py = py_.data(), *pz = pz_.data();
          const float *p0 = p0_.data(), *p1 = p1_.data(), *p2 = p2_.data();
          std::fill(best + i, best + j, std::numeric_limits<float>::infinity());
          for (int ny = ny_lo; ny <= ny_hi; ++ny) {
            for (int nx = nx_lo; nx <= nx_hi; ++nx) {
              const int c = ny * gx_ + nx;
              if (!C.active[c]) continue;
              const float cx = C.x[c], cy = C.y[c], c0 = C.c0[c], c1 = C.c1[c], c2 = C.c2[c];
              const float cz = C.z[c], iz = C.inv_z[c];
              for (int k = i; k < j; ++k) {
                const float dx = px[k] - cx, dy = py[k] - cy;
                const float d0 = p0[k] - c0, d1 = p1[k] - c1, d2 = p2[k] - c2;
                const float dz = (pz[k] - cz) * iz;  // relative: noise grows with depth
                const float d = (dx * dx + dy * dy) * inv_s2 +
                                (d0 * d0 + d1 * d1 + d2 * d2) * inv_c2 + dz * dz * inv_d2;
                const bool better = d < best[k];
                best[k] = better ? d : best[k];
                label[k] = better ? c : label[k];
              }
            }
          }
          i = j;
        }
      }
    });
  }

  // SLIC's connectivity step: split every label into 4-connected pieces; a piece smaller than
  // the minimum joins the finished piece it touches first (in flood order), so the result
  // depends only on the labels. Final labels are compact, in raster order of first appearance.
  const std::vector<int>& enforceConnectivity() {
    const int min_size = static_cast<int>(std::lround(o_.superpixel_min_fraction * step_ * step_));
    // Dense maps at the SLIC resolution: SLIC label and final label per pixel.
    std::vector<int>& lab = lab_;
    lab.assign(static_cast<std::size_t>(w_) * h_, -1);
    for (std::size_t i = 0; i < index_.size(); ++i) lab[index_[i]] = label_[i];
    std::vector<int>& out = out_;
    out.assign(lab.size(), -1);
    std::vector<int>& piece = piece_;
    std::vector<int>& stack = stack_;
    int next = 0;
    for (int seed : index_) {
      if (out[seed] >= 0) continue;
      int adjacent = -1;
      const int l = lab[seed];
      piece.clear();
      stack.assign(1, seed);
      out[seed] = next;
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        piece.push_back(i);
        const int x = i % w_, y = i / w_;
        const int nbr[4] = {x > 0 ? i - 1 : -1, y > 0 ? i - w_ : -1, x + 1 < w_ ? i + 1 : -1,
                            y + 1 < h_ ? i + w_ : -1};
        for (int j : nbr) {
          if (j < 0 || lab[j] < 0) continue;
          if (lab[j] == l && out[j] < 0) {
            out[j] = next;
            stack.push_back(j);
          } else if (adjacent < 0 && out[j] >= 0 && out[j] != next) {
            adjacent = out[j];
          }
        }
      }
      if (static_cast<int>(piece.size()) < min_size && adjacent >= 0) {
        for (int i : piece) out[i] = adjacent;
      } else {
        ++next;
      }
    }
    return out;
  }

  const SegmentOptions& o_;
  int f_;
  int w_ = 0, h_ = 0;
  float step_ = 8;
  int gx_ = 1, gy_ = 1;
  bool use_color_ = false;
  std::vector<CellSums>& sums_;
  // Masked SLIC pixels (raster order): dense index, per-row offsets, grid cell, current label,
  // first candidate cell column, per SLIC row its first candidate cell row.
  std::vector<int>&index_, &row_start_, &cell_, &label_, &lo_col_, &lo_row_;
  std::vector<float>& best_;  // assignment scratch: best distance per pixel
  std::vector<float>&px_, &py_, &pz_, &p0_, &p1_, &p2_;  // features
  Centres& centres_;
  std::vector<double>& acc_;
  std::vector<int>&lab_, &out_, &piece_, &stack_;
};

}  // namespace

SuperpixelSegmentation computeSuperpixels(const cv::Mat& bgr, const OrganizedCloud& cloud,
                                          const cv::Mat& plane_labels, const SegmentOptions& o) {
  SuperpixelSegmentation out;
  SuperpixelScratch scratch;
  computeSuperpixels(bgr, cloud, plane_labels, o, out, scratch);
  return out;
}

void computeSuperpixels(const cv::Mat& bgr, const OrganizedCloud& cloud,
                        const cv::Mat& plane_labels, const SegmentOptions& o,
                        SuperpixelSegmentation& out, SuperpixelScratch& scratch) {
  o.validate();
  const int W = cloud.width(), H = cloud.height();
  if (plane_labels.type() != CV_32SC1 || plane_labels.size() != cloud.xyz.size()) {
    throw core::ParameterError("segment: plane labels must be CV_32SC1 of the depth's size");
  }
  if (!bgr.empty() && (bgr.type() != CV_8UC3 || bgr.size() != cloud.xyz.size())) {
    throw core::ParameterError("segment: colour image must be CV_8UC3 of the depth's size (" +
                               std::to_string(W) + "x" + std::to_string(H) + "), got " +
                               std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
  }
  out.labels.create(H, W, CV_32SC1);
  SuperpixelScratch::Buffers& buffers = *scratch.buffers;
  MaskedSlic slic(bgr, cloud, plane_labels, o, buffers);
  const std::vector<int>& low = slic.run();
  const int f = o.superpixel_downsample, lw = slic.width();
  int count = 0;
  for (int l : low) count = std::max(count, l + 1);

  // Full-resolution labels: a masked pixel takes its SLIC pixel's label.
  forEachRowChunk(H, o.parallel, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      const float* z = cloud.z.ptr<float>(v);
      const int* pl = plane_labels.ptr<int>(v);
      const int* lrow = low.data() + static_cast<std::size_t>(v / f) * lw;
      int* out_row = out.labels.ptr<int>(v);
      for (int x = 0, u0 = 0; x < lw; ++x, u0 += f) {
        const int l = lrow[x];
        const int u1 = std::min(W, u0 + f);
        if (l < 0) {  // the common case: the whole SLIC pixel is on a plane or invalid
          std::fill(out_row + u0, out_row + u1, -1);
          continue;
        }
        for (int u = u0; u < u1; ++u) out_row[u] = pl[u] < 0 && z[u] > 0.0f ? l : -1;
      }
    }
  });
  // Statistics from the SLIC pixels' sums (which cover exactly the masked pixels).
  std::vector<std::array<double, 9>>& acc = buffers.stats;
  acc.assign(count, std::array<double, 9>{});
  const std::vector<CellSums>& sums = slic.sums();
  const std::vector<int>& index = slic.index();
  for (std::size_t k = 0; k < index.size(); ++k) {
    const CellSums& s = sums[k];
    std::array<double, 9>& a = acc[low[index[k]]];
    a[0] += s.n, a[1] += s.x, a[2] += s.y, a[3] += s.z, a[4] += s.u, a[5] += s.v, a[6] += s.b,
        a[7] += s.g, a[8] += s.r;
  }
  out.superpixels.resize(count);
  for (int i = 0; i < count; ++i) {
    const std::array<double, 9>& a = acc[i];
    Superpixel& sp = out.superpixels[i];
    const double inv = 1.0 / a[0];
    sp.pixels = static_cast<int>(a[0]);
    sp.mean_depth = a[3] * inv;
    sp.centroid = core::Vec3(a[1], a[2], a[3]) * inv;
    sp.image_centroid = Eigen::Vector2d(a[4], a[5]) * inv;
    sp.mean_bgr = cv::Vec3d(a[6], a[7], a[8]) * inv;
  }
}

}  // namespace tessera::segment
