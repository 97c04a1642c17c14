#include "datasets/synth/textures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <random>

#include "slam/core/error.h"

namespace tessera::synth {

namespace {

using Rng = std::mt19937_64;
constexpr double kTwoPi = 2.0 * M_PI;
constexpr int kMaxSide = 4096;

double uni(Rng& r, double a = 0.0, double b = 1.0) {
  return std::uniform_real_distribution<double>(a, b)(r);
}
int uniInt(Rng& r, int a, int b) { return std::uniform_int_distribution<int>(a, b)(r); }
bool chance(Rng& r, double p) { return uni(r) < p; }
template <class T>
const T& pick(Rng& r, const std::vector<T>& v) {
  return v[static_cast<std::size_t>(uniInt(r, 0, static_cast<int>(v.size()) - 1))];
}

cv::Vec3f toVec3f(const cv::Vec3b& c) { return cv::Vec3f(c[0], c[1], c[2]); }
cv::Scalar toScalar(const cv::Vec3f& c) { return cv::Scalar(c[0], c[1], c[2]); }

/// The spec's colour, or `fallback` varied by up to +-`jitter` (relative, per image).
cv::Vec3f baseColour(const TextureSpec& spec, Rng& rng, const cv::Vec3f& fallback,
                     double jitter = 0.08) {
  if (auto c = parseColour(spec.colour)) return toVec3f(*c);
  const double g = 1.0 + uni(rng, -jitter, jitter);
  cv::Vec3f out;
  for (int k = 0; k < 3; ++k) {
    out[k] =
        static_cast<float>(std::clamp(fallback[k] * g * (1.0 + uni(rng, -0.03, 0.03)), 0.0, 255.0));
  }
  return out;
}

cv::Mat fill(cv::Size size, const cv::Vec3f& c) { return cv::Mat(size, CV_32FC3, toScalar(c)); }

cv::Mat to8u(const cv::Mat& f) {
  cv::Mat out;
  f.convertTo(out, CV_8UC3);
  return out;
}
cv::Mat to32f(const cv::Mat& b) {
  cv::Mat out;
  b.convertTo(out, CV_32FC3);
  return out;
}

/// Smooth value noise in [0, 1]: a random lattice every cell_x by cell_y texels, bicubic.
cv::Mat valueNoise(Rng& rng, cv::Size size, double cell_x, double cell_y) {
  cell_x = std::max(cell_x, 1.0);
  cell_y = std::max(cell_y, 1.0);
  const int gw = static_cast<int>(std::ceil(size.width / cell_x)) + 4;
  const int gh = static_cast<int>(std::ceil(size.height / cell_y)) + 4;
  cv::Mat grid(gh, gw, CV_32F);
  for (int y = 0; y < gh; ++y) {
    for (int x = 0; x < gw; ++x) grid.at<float>(y, x) = static_cast<float>(uni(rng));
  }
  cv::Mat up;
  cv::resize(grid, up, cv::Size(static_cast<int>(gw * cell_x), static_cast<int>(gh * cell_y)), 0, 0,
             cv::INTER_CUBIC);
  const int ox = static_cast<int>(cell_x), oy = static_cast<int>(cell_y);
  return up(cv::Rect(ox, oy, size.width, size.height)).clone();
}

/// Fractal (sum of octaves) noise with zero mean, roughly in [-1, 1].
cv::Mat fractal(Rng& rng, cv::Size size, double cell, int octaves, double persistence = 0.5) {
  cv::Mat sum(size, CV_32F, cv::Scalar(0));
  double amp = 1.0, total = 0.0;
  for (int o = 0; o < octaves && cell >= 1.0; ++o) {
    cv::Mat n = valueNoise(rng, size, cell, cell);
    sum += (n - 0.5) * (2.0 * amp);
    total += amp;
    amp *= persistence;
    cell *= 0.5;
  }
  return total > 0.0 ? cv::Mat(sum / total) : sum;
}

/// Independent uniform noise per texel in [-1, 1].
cv::Mat whiteNoise(Rng& rng, cv::Size size) {
  cv::Mat n(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    float* p = n.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) p[x] = static_cast<float>(uni(rng, -1.0, 1.0));
  }
  return n;
}

/// Seamlessly tileable value noise: a periodic lattice of cells_x by cells_y, bicubic.
cv::Mat periodicNoise(Rng& rng, cv::Size size, int cells_x, int cells_y) {
  cells_x = std::max(cells_x, 1);
  cells_y = std::max(cells_y, 1);
  cv::Mat grid(cells_y, cells_x, CV_32F);
  for (int y = 0; y < cells_y; ++y) {
    for (int x = 0; x < cells_x; ++x) grid.at<float>(y, x) = static_cast<float>(uni(rng));
  }
  cv::Mat tiled;
  cv::repeat(grid, 3, 3, tiled);
  cv::Mat up;
  cv::resize(tiled, up, cv::Size(3 * size.width, 3 * size.height), 0, 0, cv::INTER_CUBIC);
  return up(cv::Rect(size.width, size.height, size.width, size.height)).clone();
}

/// img *= 1 + amount * field, per channel alike.
void modulate(cv::Mat& img, const cv::Mat& field, double amount) {
  for (int y = 0; y < img.rows; ++y) {
    auto* p = img.ptr<cv::Vec3f>(y);
    const float* f = field.ptr<float>(y);
    for (int x = 0; x < img.cols; ++x) p[x] *= static_cast<float>(1.0 + amount * f[x]);
  }
}

/// Blends colour c into img where mask (CV_32F, 0..1) is set.
void paint(cv::Mat& img, const cv::Mat& mask, const cv::Vec3f& c) {
  for (int y = 0; y < img.rows; ++y) {
    auto* p = img.ptr<cv::Vec3f>(y);
    const float* m = mask.ptr<float>(y);
    for (int x = 0; x < img.cols; ++x) p[x] = p[x] * (1.f - m[x]) + c * m[x];
  }
}

int px(double metres, double ppm) {
  return std::max(1, static_cast<int>(std::lround(metres * ppm)));
}

/// Draws text fitted into `box` (at most its width, about its height), anti-aliased.
void drawText(cv::Mat& img8, const std::string& text, const cv::Rect& box, const cv::Scalar& c,
              int font = cv::FONT_HERSHEY_SIMPLEX, double weight = 0.08) {
  if (box.width < 4 || box.height < 4 || text.empty()) return;
  int base = 0;
  const cv::Size unit = cv::getTextSize(text, font, 1.0, 1, &base);
  double scale = std::min(box.height / static_cast<double>(unit.height + base),
                          box.width / static_cast<double>(unit.width));
  if (scale * unit.height < 3.0) return;  // illegible at this density: skip, not a smudge
  const int thick = std::max(1, static_cast<int>(std::lround(scale * unit.height * weight)));
  const cv::Size s = cv::getTextSize(text, font, scale, thick, &base);
  const cv::Point org(box.x + (box.width - s.width) / 2, box.y + (box.height + s.height) / 2);
  cv::putText(img8, text, org, font, scale, c, thick, cv::LINE_AA);
}

void drawBarcode(cv::Mat& img8, const cv::Rect& r, Rng& rng) {
  if (r.width < 12 || r.height < 6) return;
  cv::rectangle(img8, r, cv::Scalar(245, 245, 245), cv::FILLED);
  const int module = std::max(1, r.width / 70);
  int x = r.x + 3 * module;
  bool bar = true;
  while (x < r.x + r.width - 3 * module) {
    const int w = module * uniInt(rng, 1, 3);
    if (bar) {
      cv::rectangle(img8, cv::Rect(x, r.y + r.height / 10, w, r.height * 8 / 10),
                    cv::Scalar(20, 20, 20), cv::FILLED);
    }
    x += w;
    bar = !bar;
  }
}

std::string randomCode(Rng& rng) {
  static const std::string letters = "ABCDEFGHJKLMNPRSTUVWXYZ";
  std::string s;
  s += letters[static_cast<std::size_t>(uniInt(rng, 0, static_cast<int>(letters.size()) - 1))];
  s += '-';
  s += std::to_string(uniInt(rng, 10, 999));
  return s;
}

std::string randomWord(Rng& rng, int len) {
  std::string s;
  for (int i = 0; i < len; ++i) s += static_cast<char>('a' + uniInt(rng, 0, 25));
  return s;
}

const std::vector<std::string>& brands() {
  static const std::vector<std::string> b{"NORDLAND", "ACME PARTS", "KESTREL", "BOLT & CO",
                                          "ORION",    "TESSERA",    "VOLTA",   "MERIDIAN",
                                          "HALDEN",   "PIKE FOODS", "ARGO",    "LUMEN"};
  return b;
}

// ---------------------------------------------------------------- designs (float BGR images)

cv::Mat woodDesign(Rng& rng, cv::Size sz, double ppm, const cv::Vec3f& base) {
  cv::Mat img(sz, CV_32FC3);
  const cv::Mat warp = valueNoise(rng, sz, 0.6 * ppm, 0.04 * ppm);
  const cv::Mat fine = whiteNoise(rng, sz);
  const double plank = std::max(3.0, uni(rng, 0.09, 0.15) * ppm);
  const int planks = static_cast<int>(sz.height / plank) + 1;
  std::vector<double> tone(planks), period(planks), phase(planks);
  for (int p = 0; p < planks; ++p) {
    tone[p] = uni(rng, 0.82, 1.12);
    period[p] = std::max(2.0, uni(rng, 0.006, 0.014) * ppm);
    phase[p] = uni(rng, 0, 1);
  }
  for (int y = 0; y < sz.height; ++y) {
    const int p = std::min(planks - 1, static_cast<int>(y / plank));
    const double yl = y - p * plank;
    auto* o = img.ptr<cv::Vec3f>(y);
    const float* w = warp.ptr<float>(y);
    const float* f = fine.ptr<float>(y);
    for (int x = 0; x < sz.width; ++x) {
      const double g = 0.5 + 0.5 * std::sin(kTwoPi * (yl / period[p] + 3.0 * w[x] + phase[p]));
      const double k = tone[p] * (0.80 + 0.25 * g * g) + 0.03 * f[x];
      o[x] = base * static_cast<float>(k);
    }
  }
  cv::Mat img8 = to8u(img);
  const cv::Scalar dark = toScalar(base * 0.35f);
  for (int p = 1; p < planks; ++p) {
    const int y = static_cast<int>(p * plank);
    cv::line(img8, {0, y}, {sz.width, y}, dark, std::max(1, px(0.003, ppm)));
  }
  for (int p = 0; p < planks; ++p) {  // butt joints: plank ends give corners
    for (double x = uni(rng, 0.1, 1.2) * ppm; x < sz.width; x += uni(rng, 0.7, 1.8) * ppm) {
      cv::line(img8, {static_cast<int>(x), static_cast<int>(p * plank)},
               {static_cast<int>(x), static_cast<int>((p + 1) * plank)}, dark,
               std::max(1, px(0.003, ppm)));
    }
  }
  const int knots = static_cast<int>(sz.area() / (ppm * ppm) * 1.5) + 1;
  for (int k = 0; k < knots; ++k) {
    const cv::Point c(uniInt(rng, 0, sz.width - 1), uniInt(rng, 0, sz.height - 1));
    const int a = px(uni(rng, 0.008, 0.02), ppm);
    for (int r = 0; r < 3; ++r) {
      cv::ellipse(img8, c, {a * (3 - r) * 2, a * (3 - r) / 2 + 1}, 0, 0, 360,
                  toScalar(base * (0.45f + 0.12f * r)), r == 2 ? cv::FILLED : 1, cv::LINE_AA);
    }
  }
  return to32f(img8);
}

cv::Mat concreteDesign(Rng& rng, cv::Size sz, double ppm, const cv::Vec3f& base, bool lanes) {
  cv::Mat img = fill(sz, base);
  modulate(img, fractal(rng, sz, 0.8 * ppm, 6, 0.6), 0.13);
  modulate(img, whiteNoise(rng, sz), 0.05);
  cv::Mat stains = valueNoise(rng, sz, 1.2 * ppm, 1.2 * ppm);
  cv::threshold(stains, stains, 0.72, 0.0, cv::THRESH_TOZERO);
  modulate(img, stains, -0.35);
  cv::Mat img8 = to8u(img);
  const int dots = static_cast<int>(sz.area() / (ppm * ppm) * 60);
  for (int k = 0; k < dots; ++k) {
    const cv::Point c(uniInt(rng, 0, sz.width - 1), uniInt(rng, 0, sz.height - 1));
    const float g =
        static_cast<float>(chance(rng, 0.5) ? uni(rng, 0.65, 0.85) : uni(rng, 1.1, 1.2));
    cv::circle(img8, c, std::max(1, px(uni(rng, 0.002, 0.006), ppm)), toScalar(base * g),
               cv::FILLED, cv::LINE_AA);
  }
  const double joint = uni(rng, 2.5, 4.0) * ppm;
  const cv::Scalar dark = toScalar(base * 0.45f);
  for (double x = uni(rng, 0.2, 1.0) * joint; x < sz.width; x += joint) {
    cv::line(img8, {static_cast<int>(x), 0}, {static_cast<int>(x), sz.height}, dark,
             std::max(1, px(0.006, ppm)));
  }
  for (double y = uni(rng, 0.2, 1.0) * joint; y < sz.height; y += joint) {
    cv::line(img8, {0, static_cast<int>(y)}, {sz.width, static_cast<int>(y)}, dark,
             std::max(1, px(0.006, ppm)));
  }
  if (lanes) {  // painted, worn safety lanes of a warehouse floor
    cv::Mat lane(sz, CV_32F, cv::Scalar(0));
    const int count = uniInt(rng, 1, 3);
    for (int k = 0; k < count; ++k) {
      const bool along_u = chance(rng, 0.5);
      const int w = px(0.08, ppm);
      if (along_u) {
        const int y = uniInt(rng, 0, std::max(0, sz.height - w));
        lane(cv::Rect(0, y, sz.width, std::min(w, sz.height - y))) = 1.0;
      } else {
        const int x = uniInt(rng, 0, std::max(0, sz.width - w));
        lane(cv::Rect(x, 0, std::min(w, sz.width - x), sz.height)) = 1.0;
      }
    }
    cv::Mat wear = valueNoise(rng, sz, 0.05 * ppm, 0.05 * ppm);
    lane = lane.mul(0.55 + 0.45 * wear);
    cv::Mat f = to32f(img8);
    paint(f, lane, chance(rng, 0.7) ? cv::Vec3f(30, 190, 230) : cv::Vec3f(235, 235, 235));
    return f;
  }
  return to32f(img8);
}

/// Outlets, switches, signs and maybe a door near the bottom of a wall of height_m.
void wallFixtures(cv::Mat& img8, Rng& rng, double ppm, double height_m, bool office) {
  const cv::Size sz = img8.size();
  const double width_m = sz.width / ppm;
  const int outlets = static_cast<int>(width_m / 2.5) + 1;
  for (int k = 0; k < outlets; ++k) {
    const int x = px(uni(rng, 0.2, std::max(0.3, width_m - 0.2)), ppm);
    const int y = px(height_m - uni(rng, 0.25, 0.45), ppm);
    const cv::Rect r(x, y, px(0.08, ppm), px(0.08, ppm));
    cv::rectangle(img8, r, cv::Scalar(235, 238, 240), cv::FILLED);
    cv::rectangle(img8, r, cv::Scalar(120, 120, 120), 1);
    cv::circle(img8, {r.x + r.width / 3, r.y + r.height / 2}, std::max(1, r.width / 10),
               cv::Scalar(40, 40, 40), cv::FILLED);
    cv::circle(img8, {r.x + 2 * r.width / 3, r.y + r.height / 2}, std::max(1, r.width / 10),
               cv::Scalar(40, 40, 40), cv::FILLED);
  }
  if (chance(rng, 0.6) && width_m > 2.0) {  // a door
    const double dw = 1.0, dh = std::min(2.1, height_m - 0.3);
    const int x = px(uni(rng, 0.3, width_m - dw - 0.3), ppm);
    const cv::Rect door(x, px(height_m - dh, ppm), px(dw, ppm), px(dh, ppm));
    const cv::Scalar colour = office ? cv::Scalar(60, 95, 140) : cv::Scalar(110, 100, 90);
    cv::rectangle(img8, door, colour, cv::FILLED);
    cv::rectangle(img8, door, cv::Scalar(40, 40, 40), std::max(1, px(0.02, ppm)));
    const cv::Rect window(door.x + door.width / 4, door.y + door.height / 8, door.width / 2,
                          door.height / 4);
    cv::rectangle(img8, window, cv::Scalar(200, 185, 160), cv::FILLED);
    cv::rectangle(img8, window, cv::Scalar(50, 50, 50), std::max(1, px(0.015, ppm)));
    cv::rectangle(img8,
                  cv::Rect(door.x + door.width * 8 / 10, door.y + door.height / 2, px(0.12, ppm),
                           px(0.03, ppm)),
                  cv::Scalar(200, 200, 205), cv::FILLED);
    const cv::Rect sign(door.x + door.width / 4, door.y - px(0.25, ppm), door.width / 2,
                        px(0.18, ppm));
    if (sign.y > 0) {
      cv::rectangle(img8, sign, cv::Scalar(60, 150, 30), cv::FILLED);
      drawText(img8, "EXIT", sign, cv::Scalar(255, 255, 255));
    }
  }
  const int signs = uniInt(rng, 1, 3);
  for (int k = 0; k < signs; ++k) {  // fire extinguisher / first aid / zone signs
    const int s = px(uni(rng, 0.2, 0.35), ppm);
    const cv::Rect r(px(uni(rng, 0.2, std::max(0.3, width_m - 0.5)), ppm),
                     px(uni(rng, 0.6, std::max(0.7, height_m - 1.4)), ppm), s, s);
    const int type = uniInt(rng, 0, 2);
    const cv::Scalar bg = type == 0
                              ? cv::Scalar(30, 30, 200)
                              : (type == 1 ? cv::Scalar(60, 150, 30) : cv::Scalar(30, 200, 240));
    cv::rectangle(img8, r, bg, cv::FILLED);
    cv::rectangle(img8, r, cv::Scalar(255, 255, 255), std::max(1, s / 20));
    if (type == 1) {
      cv::rectangle(img8, cv::Rect(r.x + s * 2 / 5, r.y + s / 5, s / 5, s * 3 / 5),
                    cv::Scalar(255, 255, 255), cv::FILLED);
      cv::rectangle(img8, cv::Rect(r.x + s / 5, r.y + s * 2 / 5, s * 3 / 5, s / 5),
                    cv::Scalar(255, 255, 255), cv::FILLED);
    } else {
      drawText(img8, type == 0 ? "FIRE" : randomCode(rng),
               cv::Rect(r.x + s / 10, r.y + s / 3, s * 8 / 10, s / 3),
               type == 0 ? cv::Scalar(255, 255, 255) : cv::Scalar(20, 20, 20));
    }
  }
}

cv::Mat blocksDesign(Rng& rng, cv::Size sz, double ppm, const cv::Vec3f& base, double height_m) {
  cv::Mat img(sz, CV_32FC3);
  const double bw = 0.4 * ppm, bh = 0.2 * ppm, mortar = std::max(1.0, 0.012 * ppm);
  const cv::Mat pores = fractal(rng, sz, 0.05 * ppm, 3);
  const cv::Mat fine = whiteNoise(rng, sz);
  const int cols = static_cast<int>(sz.width / bw) + 2, rows = static_cast<int>(sz.height / bh) + 2;
  std::vector<float> tint(static_cast<std::size_t>(cols * rows));
  for (float& t : tint) t = static_cast<float>(uni(rng, 0.93, 1.06));
  const double band_m = chance(rng, 0.7) ? uni(rng, 0.9, 1.3) : 0.0;
  const cv::Vec3f band = chance(rng, 0.5) ? cv::Vec3f(120, 110, 95) : cv::Vec3f(150, 120, 70);
  for (int y = 0; y < sz.height; ++y) {
    const int r = static_cast<int>(y / bh);
    const bool mortar_row = std::fmod(y, bh) < mortar;
    const double offset = (r % 2) * bw * 0.5;
    const bool in_band = (height_m - y / ppm) < band_m;
    const cv::Vec3f paint_colour = in_band ? band : base;
    auto* o = img.ptr<cv::Vec3f>(y);
    const float* p = pores.ptr<float>(y);
    const float* f = fine.ptr<float>(y);
    for (int x = 0; x < sz.width; ++x) {
      const double xs = x + offset;
      const int c = static_cast<int>(xs / bw);
      const bool m = mortar_row || std::fmod(xs, bw) < mortar;
      const float t = m ? 0.78f : tint[static_cast<std::size_t>(r * cols + std::min(c, cols - 1))];
      o[x] = paint_colour * (t * static_cast<float>(1.0 + 0.10 * p[x] + 0.04 * f[x]));
    }
  }
  cv::Mat img8 = to8u(img);
  if (band_m > 0.0) {
    const int y = px(height_m - band_m, ppm);
    cv::line(img8, {0, y}, {sz.width, y}, cv::Scalar(40, 40, 40), std::max(1, px(0.02, ppm)));
  }
  wallFixtures(img8, rng, ppm, height_m, false);
  return to32f(img8);
}

cv::Mat plasterDesign(Rng& rng, cv::Size sz, double ppm, const cv::Vec3f& base, double height_m) {
  cv::Mat img = fill(sz, base);
  modulate(img, fractal(rng, sz, 0.6 * ppm, 6, 0.65), 0.07);
  modulate(img, whiteNoise(rng, sz), 0.035);
  cv::Mat img8 = to8u(img);
  const int skirting = px(0.1, ppm);
  cv::rectangle(img8, cv::Rect(0, sz.height - skirting, sz.width, skirting), cv::Scalar(70, 80, 95),
                cv::FILLED);
  const int rail = px(height_m - 0.9, ppm);
  cv::line(img8, {0, rail}, {sz.width, rail}, toScalar(base * 0.7f), std::max(1, px(0.03, ppm)));
  const double width_m = sz.width / ppm;
  // Panel joints and the marks of use (scuffs, pin holes, tape residue): a painted office wall
  // is never a flat colour, and these are what trackers lock onto between the posters.
  const double panel = uni(rng, 1.1, 1.3) * ppm;
  for (double x = uni(rng, 0.2, 1.0) * panel; x < sz.width; x += panel) {
    cv::line(img8, {static_cast<int>(x), 0}, {static_cast<int>(x), sz.height - skirting},
             toScalar(base * 0.82f), std::max(1, px(0.004, ppm)));
  }
  const int marks = static_cast<int>(sz.area() / (ppm * ppm) * 25);
  for (int k = 0; k < marks; ++k) {
    const cv::Point c(uniInt(rng, 0, sz.width - 1), uniInt(rng, 0, sz.height - 1));
    const float g =
        static_cast<float>(chance(rng, 0.7) ? uni(rng, 0.6, 0.85) : uni(rng, 1.08, 1.15));
    const cv::Size axes(px(uni(rng, 0.003, 0.02), ppm), px(uni(rng, 0.002, 0.008), ppm));
    cv::ellipse(img8, c, axes, uni(rng, 0, 180), 0, 360, toScalar(base * g), cv::FILLED,
                cv::LINE_AA);
  }
  const int windows = chance(rng, 0.5) ? uniInt(rng, 1, 2) : 0;
  for (int k = 0; k < windows && width_m > 3.0; ++k) {  // windows with blinds
    const cv::Rect w(px(uni(rng, 0.3, width_m - 1.6), ppm), px(0.6, ppm), px(1.2, ppm),
                     px(std::min(1.2, height_m - 1.9), ppm));
    cv::rectangle(img8, w, cv::Scalar(215, 205, 190), cv::FILLED);
    for (int y = w.y; y < w.y + w.height; y += std::max(2, px(0.05, ppm))) {
      cv::line(img8, {w.x, y}, {w.x + w.width, y}, cv::Scalar(150, 145, 140), 1);
    }
    cv::rectangle(img8, w, cv::Scalar(90, 90, 90), std::max(1, px(0.03, ppm)));
  }
  wallFixtures(img8, rng, ppm, height_m, true);
  return to32f(img8);
}

cv::Mat ceilingDesign(Rng& rng, cv::Size sz, double ppm, const cv::Vec3f& base) {
  cv::Mat img = fill(sz, base);
  modulate(img, fractal(rng, sz, 0.3 * ppm, 4), 0.04);
  cv::Mat speck = whiteNoise(rng, sz);
  cv::threshold(speck, speck, 0.93, 0.0, cv::THRESH_TOZERO);
  modulate(img, speck, -0.4);
  cv::Mat img8 = to8u(img);
  const double tile = 0.6 * ppm;
  const cv::Scalar bar = toScalar(base * 0.8f);
  const int t = std::max(1, px(0.02, ppm));
  for (double x = 0; x < sz.width; x += tile) {
    cv::line(img8, {static_cast<int>(x), 0}, {static_cast<int>(x), sz.height}, bar, t);
  }
  for (double y = 0; y < sz.height; y += tile) {
    cv::line(img8, {0, static_cast<int>(y)}, {sz.width, static_cast<int>(y)}, bar, t);
  }
  const int cols = static_cast<int>(sz.width / tile), rows = static_cast<int>(sz.height / tile);
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!chance(rng, 0.06)) continue;  // a 0.6 x 1.2 m light panel with louvres
      const cv::Rect lr(static_cast<int>(c * tile) + t, static_cast<int>(r * tile) + t,
                        static_cast<int>(tile) - 2 * t, static_cast<int>(2 * tile) - 2 * t);
      cv::rectangle(img8, lr, cv::Scalar(250, 250, 250), cv::FILLED);
      for (int k = 1; k < 4; ++k) {
        const int x = lr.x + lr.width * k / 4;
        cv::line(img8, {x, lr.y}, {x, lr.y + lr.height}, cv::Scalar(190, 190, 190), t);
      }
    }
  }
  return to32f(img8);
}

cv::Mat carpetDesign(Rng& rng, cv::Size sz, double ppm, const cv::Vec3f& base) {
  const double tile = 0.5 * ppm;
  const cv::Mat grain_u = valueNoise(rng, sz, 0.04 * ppm, 0.006 * ppm);
  const cv::Mat grain_v = valueNoise(rng, sz, 0.006 * ppm, 0.04 * ppm);
  const cv::Mat fine = whiteNoise(rng, sz);
  const cv::Mat blotch = fractal(rng, sz, 0.4 * ppm, 3);
  const int cols = static_cast<int>(sz.width / tile) + 1,
            rows = static_cast<int>(sz.height / tile) + 1;
  std::vector<float> tint(static_cast<std::size_t>(cols * rows));
  for (float& t : tint) t = static_cast<float>(uni(rng, 0.9, 1.1));
  cv::Mat img(sz, CV_32FC3);
  for (int y = 0; y < sz.height; ++y) {
    const int r = static_cast<int>(y / tile);
    auto* o = img.ptr<cv::Vec3f>(y);
    for (int x = 0; x < sz.width; ++x) {
      const int c = static_cast<int>(x / tile);
      const bool along = (r + c) % 2 == 0;
      const float g = along ? grain_u.at<float>(y, x) : grain_v.at<float>(y, x);
      const bool seam = std::fmod(y, tile) < 1.0 || std::fmod(x, tile) < 1.0;
      const double k =
          tint[static_cast<std::size_t>(r * cols + c)] *
          (0.8 + 0.3 * g + 0.06 * fine.at<float>(y, x) + 0.08 * blotch.at<float>(y, x));
      o[x] = base * static_cast<float>(seam ? 0.7 * k : k);
    }
  }
  cv::Mat img8 = to8u(img);
  const cv::Vec3f accent(uni(rng, 40, 220), uni(rng, 40, 220), uni(rng, 40, 220));
  const int flecks = static_cast<int>(sz.area() / (ppm * ppm) * 120);
  for (int k = 0; k < flecks; ++k) {
    const cv::Point c(uniInt(rng, 0, sz.width - 1), uniInt(rng, 0, sz.height - 1));
    cv::circle(img8, c, std::max(1, px(0.002, ppm)), toScalar(accent), cv::FILLED);
  }
  return to32f(img8);
}

cv::Mat posterDesign(Rng& rng, cv::Size sz, const cv::Vec3f& base, const std::string& text) {
  cv::Mat img(sz, CV_32FC3);
  const cv::Vec3f c2(uni(rng, 30, 230), uni(rng, 30, 230), uni(rng, 30, 230));
  for (int y = 0; y < sz.height; ++y) {
    const float s = static_cast<float>(y) / static_cast<float>(std::max(1, sz.height - 1));
    img.row(y).setTo(toScalar(base * (1.f - s) + c2 * s));
  }
  cv::Mat img8 = to8u(img);
  const int w = sz.width, h = sz.height;
  const int shapes = uniInt(rng, 5, 11);
  for (int k = 0; k < shapes; ++k) {
    const cv::Scalar c(uni(rng, 0, 255), uni(rng, 0, 255), uni(rng, 0, 255));
    const cv::Point p(uniInt(rng, 0, w - 1), uniInt(rng, h / 5, h - 1));
    const int s = std::max(2, static_cast<int>(uni(rng, 0.06, 0.25) * std::min(w, h)));
    switch (uniInt(rng, 0, 2)) {
      case 0:
        cv::circle(img8, p, s, c, cv::FILLED, cv::LINE_AA);
        break;
      case 1:
        cv::rectangle(img8, cv::Rect(p.x - s, p.y - s / 2, 2 * s, s), c, cv::FILLED);
        break;
      default: {
        const std::vector<cv::Point> tri{{p.x, p.y - s}, {p.x - s, p.y + s}, {p.x + s, p.y + s}};
        cv::fillConvexPoly(img8, tri, c, cv::LINE_AA);
      }
    }
  }
  if (chance(rng, 0.4)) {  // a bar chart
    const int bars = uniInt(rng, 4, 8);
    const cv::Rect area(w / 10, h / 2, w * 8 / 10, h / 3);
    for (int b = 0; b < bars; ++b) {
      const int bh = static_cast<int>(uni(rng, 0.2, 1.0) * area.height);
      cv::rectangle(img8,
                    cv::Rect(area.x + b * area.width / bars, area.y + area.height - bh,
                             std::max(1, area.width / bars - 2), bh),
                    cv::Scalar(uni(rng, 0, 255), uni(rng, 0, 255), uni(rng, 0, 255)), cv::FILLED);
    }
  }
  static const std::vector<std::string> titles{
      "SAFETY FIRST", "QUALITY",    "TEAM WORK", "ZONE B",   "LOADING BAY", "INNOVATE",
      "WAREHOUSE 3",  "KEEP CLEAR", "LEAN",      "Q3 GOALS", "WELCOME",     "AISLE 7"};
  const std::string title = text.empty() ? pick(rng, titles) : text;
  cv::rectangle(img8, cv::Rect(0, 0, w, h / 5), cv::Scalar(30, 30, 30), cv::FILLED);
  drawText(img8, title, cv::Rect(w / 20, h / 40, w * 18 / 20, h / 7), cv::Scalar(255, 255, 255),
           cv::FONT_HERSHEY_DUPLEX, 0.1);
  const int lines = uniInt(rng, 3, 6);
  for (int k = 0; k < lines; ++k) {
    std::string line;
    for (int wd = 0; wd < 4; ++wd) line += randomWord(rng, uniInt(rng, 2, 7)) + " ";
    drawText(img8, line,
             cv::Rect(w / 12, h * 4 / 5 + k * h / (6 * lines), w * 10 / 12, h / (7 * lines)),
             cv::Scalar(20, 20, 20));
  }
  cv::rectangle(img8, cv::Rect(0, 0, w, h), cv::Scalar(245, 245, 245), std::max(1, w / 40));
  return to32f(img8);
}

cv::Mat metalBase(Rng& rng, cv::Size sz, double ppm, const cv::Vec3f& base) {
  cv::Mat img = fill(sz, base);
  modulate(img, valueNoise(rng, sz, 0.3 * ppm, 0.003 * ppm) - 0.5, 0.12);  // brushed
  modulate(img, fractal(rng, sz, 0.3 * ppm, 3), 0.05);
  modulate(img, whiteNoise(rng, sz), 0.025);
  return img;
}

/// A metal cabinet face: doors, embossed panels, handles, a label plate and vents.
cv::Mat cabinetFace(Rng& rng, cv::Size sz, double ppm, const cv::Vec3f& base, bool top) {
  cv::Mat img8 = to8u(metalBase(rng, sz, ppm, base));
  const int w = sz.width, h = sz.height;
  if (top) {
    for (int k = 0; k < 6; ++k) {  // scratches
      cv::line(img8, {uniInt(rng, 0, w - 1), uniInt(rng, 0, h - 1)},
               {uniInt(rng, 0, w - 1), uniInt(rng, 0, h - 1)}, toScalar(base * 1.15f), 1,
               cv::LINE_AA);
    }
    return to32f(img8);
  }
  const int doors = w > px(0.7, ppm) ? 2 : 1;
  const int m = std::max(2, px(0.03, ppm));
  for (int d = 0; d < doors; ++d) {
    const cv::Rect door(d * w / doors + m, m, w / doors - 2 * m, h - 2 * m);
    cv::rectangle(img8, door, toScalar(base * 0.55f), std::max(1, px(0.006, ppm)));
    const cv::Rect inset(door.x + m, door.y + m, door.width - 2 * m, door.height / 2 - 2 * m);
    if (inset.width > 2 && inset.height > 2) {
      cv::rectangle(img8, inset, toScalar(base * 1.2f), 1);
      cv::rectangle(img8, inset + cv::Point(1, 1), toScalar(base * 0.6f), 1);
    }
    const int hx = d == 0 && doors == 2 ? door.x + door.width - 3 * m : door.x + 2 * m;
    cv::rectangle(img8,
                  cv::Rect(hx, door.y + door.height * 9 / 20, std::max(2, px(0.02, ppm)),
                           std::max(3, px(0.15, ppm))),
                  cv::Scalar(40, 40, 45), cv::FILLED);
    for (int v = 0; v < 5; ++v) {  // vents near the bottom
      const int y = door.y + door.height * 8 / 10 + v * px(0.025, ppm);
      if (y >= h - m) break;
      cv::line(img8, {door.x + door.width / 4, y}, {door.x + door.width * 3 / 4, y},
               cv::Scalar(35, 35, 35), std::max(1, px(0.008, ppm)));
    }
  }
  const cv::Rect plate(w / 2 - px(0.06, ppm), px(0.08, ppm), px(0.12, ppm), px(0.06, ppm));
  cv::rectangle(img8, plate, cv::Scalar(240, 240, 240), cv::FILLED);
  drawText(img8, randomCode(rng), plate, cv::Scalar(20, 20, 20));
  return to32f(img8);
}

/// A cardboard face: kraft base with fibres, tape, a shipping label with barcode, printed brand,
/// handling marks, hand holes.
cv::Mat cardboardFace(Rng& rng, cv::Size sz, double ppm, const cv::Vec3f& base, int face,
                      const std::string& text, const std::string& brand, const cv::Scalar& ink) {
  cv::Mat img = fill(sz, base);
  modulate(img, fractal(rng, sz, 0.15 * ppm, 4), 0.07);
  modulate(img, valueNoise(rng, sz, 0.15 * ppm, 0.002 * ppm) - 0.5, 0.08);  // fibres
  modulate(img, whiteNoise(rng, sz), 0.03);
  cv::Mat img8 = to8u(img);
  const int w = sz.width, h = sz.height;
  const cv::Scalar tape = toScalar(base * 1.18f);
  const int tw = std::max(2, px(0.05, ppm));
  const bool top = face >= 4;
  if (top) {  // taped flap seam along x
    cv::rectangle(img8, cv::Rect(0, h / 2 - tw / 2, w, tw), tape, cv::FILLED);
    cv::line(img8, {0, h / 2}, {w, h / 2}, toScalar(base * 0.5f), 1);
    if (face == 4 && chance(rng, 0.5)) {
      drawText(img8, text.empty() ? randomCode(rng) : text,
               cv::Rect(w / 8, h / 10, w * 6 / 8, h / 4), ink, cv::FONT_HERSHEY_DUPLEX, 0.12);
    }
    return to32f(img8);
  }
  if (face <= 1) {  // the tape folds down over the ends of the seam
    cv::rectangle(img8, cv::Rect(w / 2 - tw / 2, 0, tw, std::min(h, px(0.07, ppm))), tape,
                  cv::FILLED);
    if (chance(rng, 0.6) && w > px(0.25, ppm)) {  // hand hole
      const cv::Point c(w / 2, h / 4 + px(0.03, ppm));
      cv::ellipse(img8, c, {px(0.05, ppm), px(0.015, ppm)}, 0, 0, 360, cv::Scalar(25, 30, 35),
                  cv::FILLED, cv::LINE_AA);
    }
  } else {
    drawText(img8, brand, cv::Rect(w / 10, h / 6, w * 8 / 10, h / 5), ink, cv::FONT_HERSHEY_DUPLEX,
             0.14);
  }
  if (chance(rng, 0.75)) {  // shipping label
    const int lw = std::min(w * 6 / 10, px(0.16, ppm)), lh = std::min(h / 2, px(0.11, ppm));
    const cv::Rect label(uniInt(rng, w / 10, std::max(w / 10, w - lw - w / 10)),
                         uniInt(rng, h / 2, std::max(h / 2, h - lh - h / 12)), lw, lh);
    cv::rectangle(img8, label, cv::Scalar(242, 244, 244), cv::FILLED);
    for (int k = 0; k < 3; ++k) {
      const std::string line =
          k == 0 ? "SHIP TO"
                 : (k == 1 ? randomCode(rng) : std::to_string(uniInt(rng, 10000, 99999)));
      drawText(img8, line,
               cv::Rect(label.x + lw / 12, label.y + k * lh / 6 + lh / 20, lw * 7 / 12, lh / 7),
               cv::Scalar(25, 25, 25));
    }
    drawBarcode(img8, cv::Rect(label.x + lw / 12, label.y + lh / 2, lw * 10 / 12, lh * 4 / 10),
                rng);
  }
  if (chance(rng, 0.5)) {  // "this side up" arrows
    const int s = std::max(3, px(0.05, ppm));
    const int x0 = w - 3 * s, y0 = h / 2;
    for (int k = 0; k < 2; ++k) {
      const int x = x0 + k * s * 5 / 4;
      cv::line(img8, {x, y0 + s}, {x, y0}, ink, std::max(1, s / 5));
      const std::vector<cv::Point> head{
          {x - s / 3, y0 + s / 5}, {x + s / 3, y0 + s / 5}, {x, y0 - s / 4}};
      cv::fillConvexPoly(img8, head, ink, cv::LINE_AA);
    }
  }
  if (chance(rng, 0.4)) {
    drawText(img8, chance(rng, 0.5) ? "FRAGILE" : "KEEP DRY",
             cv::Rect(w / 10, h * 3 / 8, w * 4 / 10, h / 9), cv::Scalar(40, 40, 190));
  }
  return to32f(img8);
}

cv::Mat fabricDesign(Rng& rng, cv::Size sz, const cv::Vec3f& base) {
  cv::Mat img = fill(sz, base);
  modulate(img, periodicNoise(rng, sz, 8, 8) - 0.5, 0.25);
  modulate(img, periodicNoise(rng, sz, sz.width / 2, sz.height / 2) - 0.5, 0.15);  // weave
  // Dark cloth (trousers, shoes) stays plain; shirts get stripes or checks now and then.
  const int pattern = base[0] + base[1] + base[2] < 240.f ? 0 : uniInt(rng, 0, 4) % 3;
  const cv::Vec3f accent(uni(rng, 20, 235), uni(rng, 20, 235), uni(rng, 20, 235));
  // A whole number of periods per tile keeps the pattern seamless.
  const double period = static_cast<double>(sz.height) / uniInt(rng, 4, 10);
  for (int y = 0; y < sz.height; ++y) {
    auto* o = img.ptr<cv::Vec3f>(y);
    for (int x = 0; x < sz.width; ++x) {
      const bool band_y = std::fmod(y, period) < period / 3;
      const bool band_x = std::fmod(x, period) < period / 3;
      if ((pattern == 1 && band_y) || (pattern == 2 && (band_x != band_y))) {
        o[x] = o[x] * 0.4f + accent * 0.6f;
      }
    }
  }
  return img;
}

double defaultWallHeight(const cv::Size& sz, double ppm) { return sz.height / ppm; }

cv::Vec3f kindDefault(const std::string& kind, Rng& rng) {
  if (kind == "wood") return chance(rng, 0.5) ? cv::Vec3f(70, 125, 175) : cv::Vec3f(55, 95, 140);
  if (kind == "carpet")
    return pick(rng,
                std::vector<cv::Vec3f>{{110, 85, 70}, {80, 90, 95}, {70, 70, 120}, {95, 110, 80}});
  if (kind == "concrete") return cv::Vec3f(150, 152, 155);
  if (kind == "blocks")
    return pick(rng, std::vector<cv::Vec3f>{{205, 210, 212}, {190, 205, 215}, {210, 200, 190}});
  if (kind == "plaster")
    return pick(rng, std::vector<cv::Vec3f>{{215, 225, 230}, {200, 215, 225}, {225, 220, 205}});
  if (kind == "ceiling") return cv::Vec3f(225, 228, 228);
  if (kind == "cardboard") return cv::Vec3f(95, 145, 190);
  if (kind == "poster") return cv::Vec3f(uni(rng, 60, 240), uni(rng, 60, 240), uni(rng, 60, 240));
  if (kind == "metal")
    return pick(rng, std::vector<cv::Vec3f>{
                         {170, 170, 165}, {150, 120, 90}, {110, 130, 120}, {190, 190, 190}});
  if (kind == "fabric") return cv::Vec3f(uni(rng, 30, 200), uni(rng, 30, 200), uni(rng, 30, 200));
  if (kind == "skin")
    return pick(rng, std::vector<cv::Vec3f>{
                         {150, 180, 225}, {120, 150, 200}, {80, 110, 160}, {60, 80, 120}});
  return cv::Vec3f(150, 150, 150);
}

cv::Size texelSize(double width_m, double height_m, double ppm) {
  const double scale = std::min({1.0, kMaxSide / (width_m * ppm), kMaxSide / (height_m * ppm)});
  return cv::Size(std::max(8, static_cast<int>(std::lround(width_m * ppm * scale))),
                  std::max(8, static_cast<int>(std::lround(height_m * ppm * scale))));
}

double densityOf(const TextureSpec& spec, double scale) {
  const double d = spec.density > 0.0 ? spec.density : defaultDensity(spec.kind);
  return d * std::max(scale, 0.25);
}

/// Any kind on a flat surface of sz texels at ppm texels per metre.
cv::Mat surfaceDesign(const TextureSpec& spec, Rng& rng, cv::Size sz, double ppm) {
  const cv::Vec3f base = baseColour(spec, rng, kindDefault(spec.kind, rng));
  const std::string& k = spec.kind;
  const double height_m = defaultWallHeight(sz, ppm);
  if (k == "wood") return woodDesign(rng, sz, ppm, base);
  if (k == "carpet") return carpetDesign(rng, sz, ppm, base);
  if (k == "concrete") return concreteDesign(rng, sz, ppm, base, true);
  if (k == "blocks") return blocksDesign(rng, sz, ppm, base, height_m);
  if (k == "plaster") return plasterDesign(rng, sz, ppm, base, height_m);
  if (k == "ceiling") return ceilingDesign(rng, sz, ppm, base);
  if (k == "poster") return posterDesign(rng, sz, base, spec.text);
  if (k == "metal") return cabinetFace(rng, sz, ppm, base, false);
  if (k == "cardboard") {
    return cardboardFace(rng, sz, ppm, base, 2, spec.text, pick(rng, brands()),
                         cv::Scalar(30, 30, 30));
  }
  if (k == "fabric") return fabricDesign(rng, sz, base);
  if (k == "skin") {
    cv::Mat img = fill(sz, base);
    modulate(img, fractal(rng, sz, 0.1 * ppm, 3), 0.06);
    return img;
  }
  return fill(sz, base);  // plain
}

}  // namespace

const std::vector<std::string>& textureKinds() {
  static const std::vector<std::string> kinds{"wood",    "carpet",  "concrete",  "blocks",
                                              "plaster", "ceiling", "cardboard", "poster",
                                              "metal",   "fabric",  "skin",      "plain"};
  return kinds;
}

std::optional<cv::Vec3b> parseColour(const std::string& hex) {
  if (hex.size() != 7 || hex[0] != '#') return std::nullopt;
  int v[3];
  for (int k = 0; k < 3; ++k) {
    const std::string byte = hex.substr(1 + 2 * static_cast<std::size_t>(k), 2);
    if (!std::isxdigit(static_cast<unsigned char>(byte[0])) ||
        !std::isxdigit(static_cast<unsigned char>(byte[1]))) {
      return std::nullopt;
    }
    v[k] = std::stoi(byte, nullptr, 16);
  }
  return cv::Vec3b(static_cast<uchar>(v[2]), static_cast<uchar>(v[1]), static_cast<uchar>(v[0]));
}

double defaultDensity(const std::string& kind) {
  if (kind == "poster") return 500.0;
  if (kind == "cardboard") return 500.0;
  if (kind == "metal" || kind == "wood") return 320.0;
  if (kind == "fabric" || kind == "skin") return 300.0;
  if (kind == "ceiling") return 120.0;
  if (kind == "plain") return 16.0;
  return 200.0;  // walls and floors
}

cv::Mat makeSurfaceTexture(const TextureSpec& spec, std::uint64_t seed, double width_m,
                           double height_m, double density_scale) {
  if (!(width_m > 0.0) || !(height_m > 0.0)) {
    throw core::ParameterError("makeSurfaceTexture: sizes must be > 0");
  }
  Rng rng(seed);
  const double ppm = densityOf(spec, density_scale);
  const cv::Size sz = texelSize(width_m, height_m, ppm);
  return to8u(surfaceDesign(spec, rng, sz, sz.width / width_m));
}

cv::Mat makeBoxAtlas(const TextureSpec& spec, std::uint64_t seed, const core::Vec3& size,
                     double density_scale) {
  Rng rng(seed);
  const double ppm = densityOf(spec, density_scale);
  const int cell = std::clamp(static_cast<int>(std::lround(size.maxCoeff() * ppm)), 8, 1024);
  cv::Mat atlas(2 * cell, 3 * cell, CV_8UC3);
  // Face sizes (u, v) in makeBox order: +x, -x: (y, z); +y, -y: (x, z); +z, -z: (x, y).
  const double fw[6] = {size.y(), size.y(), size.x(), size.x(), size.x(), size.x()};
  const double fh[6] = {size.z(), size.z(), size.z(), size.z(), size.y(), size.y()};
  const cv::Vec3f base = baseColour(spec, rng, kindDefault(spec.kind, rng));
  const std::string brand = spec.text.empty() ? pick(rng, brands()) : spec.text;
  const cv::Scalar ink = chance(rng, 0.6)
                             ? cv::Scalar(30, 30, 30)
                             : cv::Scalar(uni(rng, 20, 160), uni(rng, 20, 120), uni(rng, 20, 160));
  for (int k = 0; k < 6; ++k) {
    const double face_ppm = cell / std::max(fw[k], fh[k]);
    const cv::Size sz(std::max(8, static_cast<int>(std::lround(fw[k] * face_ppm))),
                      std::max(8, static_cast<int>(std::lround(fh[k] * face_ppm))));
    Rng face_rng(rng());
    cv::Mat face;
    if (spec.kind == "cardboard") {
      face = cardboardFace(face_rng, sz, face_ppm, base, k, spec.text, brand, ink);
    } else if (spec.kind == "metal") {
      face = cabinetFace(face_rng, sz, face_ppm, base, k >= 4);
    } else {
      TextureSpec s = spec;
      s.colour.clear();
      face = surfaceDesign(s, face_rng, sz, face_ppm);
      if (spec.kind != "poster" && spec.kind != "plain") {  // keep one colour across faces
        const cv::Scalar mean = cv::mean(face);
        for (int c = 0; c < 3; ++c) {
          cv::Mat ch;
          cv::extractChannel(face, ch, c);
          ch *= base[c] / std::max(1.0, mean[c]);
          cv::insertChannel(ch, face, c);
        }
      }
    }
    cv::Mat face8 = to8u(face);
    cv::Mat roi = atlas(cv::Rect((k % 3) * cell, (k / 3) * cell, cell, cell));
    cv::resize(face8, roi, cv::Size(cell, cell), 0, 0, cv::INTER_AREA);
  }
  return atlas;
}

cv::Mat makeTileTexture(const TextureSpec& spec, std::uint64_t seed, double tile_m,
                        double density_scale) {
  Rng rng(seed);
  const double ppm = densityOf(spec, density_scale);
  const int n = std::clamp(static_cast<int>(std::lround(tile_m * ppm)), 16, 1024);
  const cv::Size sz(n, n);
  const cv::Vec3f base = baseColour(spec, rng, kindDefault(spec.kind, rng), 0.15);
  if (spec.kind == "fabric") return to8u(fabricDesign(rng, sz, base));
  cv::Mat img = fill(sz, base);
  if (spec.kind != "plain") {
    modulate(img, periodicNoise(rng, sz, 6, 6) - 0.5, 0.12);
    modulate(img, periodicNoise(rng, sz, n / 3, n / 3) - 0.5, 0.05);
  }
  return to8u(img);
}

}  // namespace tessera::synth
