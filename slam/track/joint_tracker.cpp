#include "slam/track/joint_tracker.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "slam/core/error.h"
#include "slam/core/stopwatch.h"
#include "slam/core/weighted_quantile.h"
#include "slam/track/dense_residuals.h"
#include "slam/track/gamma_step.h"
#include "slam/track/log_sum.h"
#include "slam/track/prior_terms.h"
#include "slam/track/ratio_gate.h"

namespace tessera::track {

namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Levels with fewer usable pixels than this are skipped (a 20x15 level of a mostly invalid
// frame): six unknowns need far more than six residuals to be anything but noise.
constexpr int kMinLevelPixels = 60;

// One stripe's share of the per-pixel robust costs of an alternation (JointTracker::track), as
// sums of logarithms of Cauchy factors (cauchyFactor, LogSum: one logarithm per segment, not
// per pixel); EvidenceCosts turns them into costs.
struct EvidenceProducts {
  EvidenceProducts(size_t segments, size_t ratio_planes, size_t own_planes)
      : F(segments),
        E(segments),
        seg_cnt(segments),
        sum_t(ratio_planes),
        sum_b(ratio_planes),
        sum_d(ratio_planes),
        cnt_b(ratio_planes),
        own_t(own_planes),
        own_o(own_planes),
        own_n(own_planes) {}
  void reset() {
    F_other.reset(), E_other.reset();
    F_w = 0.0;
    E_n = 0;
    for (std::vector<LogSum>* v : {&F, &E, &sum_t, &sum_b, &sum_d, &own_t, &own_o}) {
      for (LogSum& x : *v) x.reset();
    }
    for (std::vector<double>* v : {&seg_cnt, &cnt_b, &own_n}) std::fill(v->begin(), v->end(), 0.0);
  }
  EvidenceProducts& operator+=(const EvidenceProducts& o) {
    F_other.add(o.F_other), E_other.add(o.E_other);
    F_w += o.F_w, E_n += o.E_n;
    for (size_t k = 0; k < F.size(); ++k) {
      F[k].add(o.F[k]), E[k].add(o.E[k]);
      seg_cnt[k] += o.seg_cnt[k];
    }
    for (size_t k = 0; k < sum_t.size(); ++k) {
      sum_t[k].add(o.sum_t[k]), sum_b[k].add(o.sum_b[k]), sum_d[k].add(o.sum_d[k]);
      cnt_b[k] += o.cnt_b[k];
    }
    for (size_t k = 0; k < own_t.size(); ++k) {
      own_t[k].add(o.own_t[k]), own_o[k].add(o.own_o[k]);
      own_n[k] += o.own_n[k];
    }
    return *this;
  }
  // R's costs (scale c_raw) per segment, to be weighted by its gamma, and of the pixels without
  // a segment (weight 1); the sum of the weights.
  std::vector<LogSum> F;
  LogSum F_other;
  double F_w = 0;
  // The evidence costs (scale c_e) per segment and of the pixels without one; pixels counted.
  std::vector<LogSum> E;
  LogSum E_other;
  int E_n = 0;
  std::vector<double> seg_cnt;
  // The ratio's two sides per plane, the evidence of their per-pixel difference (how well the
  // plane's pixels tell the two motions apart) and the pixels counted.
  std::vector<LogSum> sum_t, sum_b, sum_d;
  std::vector<double> cnt_b;
  // Each plane's residual cost under xi_c and under its own dense motion, and the pixels
  // counted (the ratio gate's margin, TrackOptions::ratio_margin_quantile).
  std::vector<LogSum> own_t, own_o;
  std::vector<double> own_n;
};

// The alternation's robust costs: EvidenceProducts' sums of logarithms times c^2/2 of their
// scales (the counts and weights stay in EvidenceProducts).
struct EvidenceCosts {
  // kF = c_raw^2 / 2, kE = c_e^2 / 2; gamma weighs R's costs per segment (null: all 1).
  void set(const EvidenceProducts& p, double kF, double kE, const std::vector<double>* gamma) {
    auto costs = [](const std::vector<LogSum>& v, double k, std::vector<double>& out) {
      out.resize(v.size());
      for (size_t i = 0; i < v.size(); ++i) out[i] = k * v[i].value();
    };
    costs(p.E, kE, seg_sum);
    costs(p.sum_t, kE, sum_t);
    costs(p.sum_b, kE, sum_b);
    costs(p.sum_d, kE, sum_d);
    costs(p.own_t, kE, own_t);
    costs(p.own_o, kE, own_o);
    F_sum = kF * p.F_other.value();
    E_sum = kE * p.E_other.value();
    for (size_t i = 0; i < p.F.size(); ++i) {
      F_sum += (gamma ? (*gamma)[i] : 1.0) * kF * p.F[i].value();
      E_sum += seg_sum[i];
    }
  }
  double F_sum = 0, E_sum = 0;  // static-weighted R costs, evidence costs
  std::vector<double> seg_sum;  // evidence per segment
  std::vector<double> sum_t, sum_b, sum_d;
  std::vector<double> own_t, own_o;
};

std::string sizeText(const cv::Size& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

void validateInput(const TrackInput& in, const TrackOptions& o) {
  if (in.prev == nullptr || in.cur == nullptr) {
    throw core::ParameterError(
        "JointTracker::track: null frame pyramid (prev and cur are required)");
  }
  if (in.prev->empty() || in.cur->empty()) {
    throw core::ParameterError("JointTracker::track: empty frame pyramid");
  }
  if (in.prev->levels() != in.cur->levels()) {
    throw core::ParameterError("JointTracker::track: pyramids have " +
                               std::to_string(in.prev->levels()) + " and " +
                               std::to_string(in.cur->levels()) + " levels");
  }
  for (int l = 0; l < in.cur->levels(); ++l) {
    if (in.prev->level(l).depth.size() != in.cur->level(l).depth.size()) {
      throw core::ParameterError("JointTracker::track: level " + std::to_string(l) + " is " +
                                 sizeText(in.prev->level(l).depth.size()) + " in prev but " +
                                 sizeText(in.cur->level(l).depth.size()) + " in cur");
    }
  }
  if (o.estimate_gamma && in.segmentation == nullptr) {
    throw core::ParameterError(
        "JointTracker::track: estimate_gamma needs the current frame's segmentation");
  }
  if (in.segmentation != nullptr) {
    const segment::FrameSegmentation& s = *in.segmentation;
    if (s.segment_labels.type() != CV_32SC1 || s.segment_labels.size() != in.cur->inputSize()) {
      throw core::ParameterError(
          "JointTracker::track: segment labels must be CV_32SC1 of the "
          "pyramid's input size " +
          sizeText(in.cur->inputSize()) + ", got " + sizeText(s.segment_labels.size()));
    }
    const SegmentPriors& p = in.priors;
    const int P = static_cast<int>(s.planes.size());
    if (!p.body_of_plane.empty() && static_cast<int>(p.body_of_plane.size()) != P) {
      throw core::ParameterError("JointTracker::track: priors.body_of_plane has " +
                                 std::to_string(p.body_of_plane.size()) + " entries for " +
                                 std::to_string(P) + " planes");
    }
    for (int b : p.body_of_plane) {
      if (b < -1 || b >= static_cast<int>(p.bodies.size())) {
        throw core::ParameterError("JointTracker::track: priors.body_of_plane refers to body " +
                                   std::to_string(b) + " of " + std::to_string(p.bodies.size()));
      }
    }
    if (!p.plane_edge_b.empty() && p.plane_edge_b.size() != s.plane_graph.edges.size()) {
      throw core::ParameterError("JointTracker::track: priors.plane_edge_b has " +
                                 std::to_string(p.plane_edge_b.size()) + " entries for " +
                                 std::to_string(s.plane_graph.edges.size()) + " plane edges");
    }
    if (!p.history_d2.empty() &&
        (p.history_d2.size() != s.planes.size() || p.history_frames.size() != s.planes.size())) {
      throw core::ParameterError("JointTracker::track: priors.history_d2 / history_frames need " +
                                 std::to_string(s.planes.size()) + " entries (one per plane)");
    }
    if (!p.plane_motions.empty() && p.plane_motions.size() != s.planes.size()) {
      throw core::ParameterError("JointTracker::track: priors.plane_motions has " +
                                 std::to_string(p.plane_motions.size()) + " entries for " +
                                 std::to_string(s.planes.size()) + " planes");
    }
    for (const auto& m : p.plane_motions) {
      if (m && !m->isValid(1e-4)) {
        throw core::ParameterError(
            "JointTracker::track: priors.plane_motions holds a non-rigid or non-finite motion");
      }
    }
    for (const auto& b : p.bodies) {
      if (!b.T.isValid(1e-4)) {
        throw core::ParameterError("JointTracker::track: a body prior is not a valid SE(3)");
      }
    }
  }
  if (!in.initial.isValid(1e-4)) {
    throw core::ParameterError("JointTracker::track: initial motion is not a valid SE(3)");
  }
  if (in.odometry && !in.odometry->isValid(1e-4)) {
    throw core::ParameterError("JointTracker::track: odometry prior is not a valid SE(3)");
  }
}

// A body whose motion stage 4 measured: reliable, with a covariance.
bool measuredBody(const SegmentPriors::Body& b) {
  return b.reliable && b.covariance.allFinite() && b.covariance.cwiseAbs().maxCoeff() > 0.0;
}

struct BodyTerm {
  core::SE3 T;
  core::Mat6 A;
  std::vector<int> planes;
  bool measured = false;             // reliable with a covariance (stage 4 measured its motion)
  std::optional<core::SE3> start_T;  // SegmentPriors::Body::start_T
};

// TrackOptions::initial_from_bodies: the start of the coarse-to-fine solve among the given
// initial motion and the measured body priors (those within the odometry gate when there is an
// odometry prior), by the robust cost of every pixel on one coarse level. A keypoint RANSAC
// motion of the background is usually millimetres from the truth while the warm start (prior or
// constant velocity) can be centimetres off, and the first levels' gamma decisions are made at
// the start: judged from a wrong start, static planes look dynamic and never pull back.
// nullopt = keep TrackInput::initial.
std::optional<core::SE3> selectInitialMotion(const TrackInput& in,
                                             const std::vector<BodyTerm>& bodies,
                                             const std::vector<cv::Mat>& labels, bool G,
                                             const TrackOptions& o) {
  const int levels = in.cur->levels();
  const int l = std::min(levels - 1, o.initial_select_level);
  const LevelPixels px =
      collectPixels(in.prev->level(l), in.cur->level(l), labels[static_cast<size_t>(l)], G, o);
  if (px.size() < kMinLevelPixels) return std::nullopt;
  // The gate decides which bodies may start the solve (those whose keypoint prior is near the
  // odometry); an admitted body offers its start-only motion too. Gating start_T on its own
  // was measured: ours-prior overtake 4.90 -> 5.07 cm, seed 2 7.12 -> 7.31 (docs/motion.md).
  std::vector<core::SE3> cand{in.initial};
  for (const BodyTerm& b : bodies) {
    if (!b.measured) continue;
    if (in.odometry && in.odometry_measured &&
        !(scaledTwistNorm(twistDifference(b.T, *in.odometry), o.prior_translation_scale,
                          o.prior_rotation_scale_deg * kDegToRad) <= o.initial_prior_gate)) {
      continue;
    }
    cand.push_back(b.T);
    if (b.start_T) cand.push_back(*b.start_T);
  }
  if (cand.size() == 1) return std::nullopt;
  Residuals r;
  computeResiduals(px, in.prev->level(l), in.initial, o, r);
  const double c = cauchyScaleOf(r, o);
  // A residual missing under a candidate (warped out of view, across an occlusion) costs what a
  // residual of 3 c costs, so that losing pixels is not rewarded.
  const double missing = cauchy(3.0 * c, c);
  size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < cand.size(); ++i) {
    if (i > 0) computeResiduals(px, in.prev->level(l), cand[i], o, r);
    double cost = 0;
    for (size_t k = 0; k < r.photometric.size(); ++k) {
      const float a = r.photometric[k], g = r.geometric[k];
      cost +=
          cauchyPair(a, g, c) + (std::isnan(a) ? missing : 0.0) + (std::isnan(g) ? missing : 0.0);
    }
    if (cost < best_cost) best_cost = cost, best = i;
  }
  if (best == 0) return std::nullopt;
  return cand[best];
}

}  // namespace

cv::Mat segmentValueImage(const cv::Mat& labels, const std::vector<double>& value) {
  cv::Mat out(labels.size(), CV_32FC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < labels.rows; ++v) {
    const int* l = labels.ptr<int>(v);
    float* o = out.ptr<float>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const int i = l[u];
      o[u] = (i >= 0 && i < static_cast<int>(value.size()))
                 ? static_cast<float>(value[static_cast<size_t>(i)])
                 : nan;
    }
  }
  return out;
}

cv::Mat TrackResult::pixelGamma(const segment::FrameSegmentation& seg) const {
  return segmentValueImage(seg.segment_labels, gamma);
}

JointTracker::JointTracker(const TrackOptions& options) : options_(options) { options_.validate(); }

namespace {

// One coarse-to-fine solve (JointTracker::track without its restarts). `start` is where the
// solve started; `solved` is false when the frame was refused before the solve (no valid depth).
TrackResult trackOnce(const TrackInput& in, const TrackOptions& o, core::SE3& start_out,
                      bool& solved) {
  core::Stopwatch total_clock, clock;
  solved = false;
  validateInput(in, o);
  const FramePyramid& prev = *in.prev;
  const FramePyramid& cur = *in.cur;
  const int levels = cur.levels();
  const segment::FrameSegmentation* seg = in.segmentation;
  const int nseg = seg ? seg->numSegments() : 0;
  const int P = seg ? static_cast<int>(seg->planes.size()) : 0;
  const bool G = o.estimate_gamma && nseg > 0;

  TrackResult res;
  res.T_prev_cur = in.initial;
  res.gamma.assign(static_cast<size_t>(nseg), 1.0);
  res.timings.level_ms.assign(static_cast<size_t>(levels), 0.0);

  auto fail = [&](const std::string& why) {
    res.valid = false;
    res.message = why;
    res.T_prev_cur = in.odometry ? *in.odometry : in.initial;
    res.timings.total_ms = total_clock.lap();
    return res;
  };
  if (cur.level(0).valid == 0) return fail("current frame has no valid depth");
  if (prev.level(0).valid == 0) return fail("previous frame has no valid depth");

  // --- setup: labels per level, pixel shares, body priors, smoothness edges ---------------------
  std::vector<cv::Mat> labels(static_cast<size_t>(levels));
  if (seg) {
    for (int l = 0; l < levels; ++l) {
      labels[static_cast<size_t>(l)] = resampleLabels(seg->segment_labels, cur, l);
    }
  }
  // n_i: the segment's share of the finest level's labelled valid pixels. Every G term is
  // weighted by it, so the gamma step judges pixels, not segment counts, at any resolution.
  std::vector<double> share(static_cast<size_t>(nseg), 0.0);
  if (seg) {
    const cv::Mat& L0 = labels[0];
    const cv::Mat& D0 = cur.level(0).depth;
    double n = 0;
    for (int v = 0; v < L0.rows; ++v) {
      const int* l = L0.ptr<int>(v);
      const float* z = D0.ptr<float>(v);
      for (int u = 0; u < L0.cols; ++u) {
        if (l[u] >= 0 && l[u] < nseg && z[u] > 0.0f) {
          share[static_cast<size_t>(l[u])] += 1.0;
          n += 1.0;
        }
      }
    }
    if (n > 0) {
      for (double& s : share) s /= n;
    }
  }
  std::vector<BodyTerm> bodies;
  std::vector<int> body_of_plane(static_cast<size_t>(P), -1);
  if (G && !in.priors.body_of_plane.empty()) {
    for (const auto& b : in.priors.bodies) {
      bodies.push_back({b.T,
                        bodyInformation(b.covariance, b.reliable, o.body_sigma_floor_translation,
                                        o.body_sigma_floor_rotation_deg * kDegToRad,
                                        o.body_sigma_unknown_translation,
                                        o.body_sigma_unknown_rotation_deg * kDegToRad),
                        {},
                        measuredBody(b),
                        b.start_T});
    }
    for (int i = 0; i < P; ++i) {
      const int b = in.priors.body_of_plane[static_cast<size_t>(i)];
      body_of_plane[static_cast<size_t>(i)] = b;
      if (b >= 0) bodies[static_cast<size_t>(b)].planes.push_back(i);
    }
  }
  GammaProblem gp;
  if (G) {
    gp.mu = o.gamma_softness;
    gp.share.assign(static_cast<size_t>(nseg), 0.0);
    gp.linear.assign(static_cast<size_t>(nseg), 0.0);
    // w_ij = lambda_r b_ij min(n_i, n_j): the pull on the smaller segment is comparable to its
    // own data term whatever the image size.
    const auto& pe = seg->plane_graph.edges;
    for (size_t k = 0; k < pe.size(); ++k) {
      const double b = in.priors.plane_edge_b.empty() ? 1.0 : in.priors.plane_edge_b[k];
      const double w =
          o.lambda_reg * std::clamp(b, 0.0, 1.0) *
          std::min(share[static_cast<size_t>(pe[k].a)], share[static_cast<size_t>(pe[k].b)]);
      if (w > 0) gp.edges.push_back({pe[k].a, pe[k].b, w});
    }
    for (const auto& e : seg->superpixel_graph.edges) {
      const int a = P + e.a, b = P + e.b;
      if (a >= nseg || b >= nseg) continue;
      const double w =
          o.lambda_reg * std::min(share[static_cast<size_t>(a)], share[static_cast<size_t>(b)]);
      if (w > 0) gp.edges.push_back({a, b, w});
    }
  }
  res.timings.setup_ms = clock.lap();

  // --- coarse to fine --------------------------------------------------------------------------
  core::SE3 start = in.initial;
  if (o.initial_from_bodies && !bodies.empty() && levels > 0) {
    if (const std::optional<core::SE3> s = selectInitialMotion(in, bodies, labels, G, o)) {
      start = *s;
      res.started_at_body_prior = true;
    }
  }
  // The likelihood ratio of TrackOptions::ratio_gates_rho: every plane of a measured body
  // against its body's motion prior.
  std::vector<std::optional<core::SE3>> body_T;
  if (G && o.ratio_gates_rho) {
    for (int i = 0; i < P; ++i) {
      const int bi = body_of_plane[static_cast<size_t>(i)];
      if (bi < 0 || !bodies[static_cast<size_t>(bi)].measured) continue;
      if (body_T.empty()) body_T.assign(static_cast<size_t>(nseg), std::nullopt);
      body_T[static_cast<size_t>(i)] = bodies[static_cast<size_t>(bi)].T;
    }
  }
  const bool use_ratio = !body_T.empty();
  // The discrimination check (ratio_min_discrimination) at the finest level only: on the
  // coarser ones every plane's pixels are too few and too blurred to discriminate (0.13-0.3 E^
  // on the rendered room of RatioGateDropsAStaticBodysBiasedPrior...), and judging them all by
  // their bodies from the start lets a biased static body's G_p pull xi_c through the pyramid.
  const bool discrimination_on = use_ratio && o.ratio_min_discrimination > 0.0;
  const size_t PR = use_ratio ? static_cast<size_t>(P) : 0;
  // The margin of the discrimination check (ratio_margin_quantile) from the planes' own dense
  // motions (indexed like the planes, the first segments), at the finest level.
  const std::vector<std::optional<core::SE3>>& own_T = in.priors.plane_motions;
  const bool have_own =
      discrimination_on && o.ratio_margin_quantile > 0.0 &&
      std::any_of(own_T.begin(), own_T.end(),
                  [](const std::optional<core::SE3>& m) { return m.has_value(); });
  const size_t PO = have_own ? static_cast<size_t>(P) : 0;
  // Per stripe, and their sum in stripe order (the alternation's evidence).
  std::vector<EvidenceProducts> stripe_sums(static_cast<size_t>(kStripes),
                                            EvidenceProducts(static_cast<size_t>(nseg), PR, PO));
  EvidenceProducts products(static_cast<size_t>(nseg), PR, PO);
  EvidenceCosts sums;
  const std::vector<double>& seg_sum = sums.seg_sum;
  const std::vector<double>& seg_cnt = products.seg_cnt;
  const std::vector<double>& seg_sum_t = sums.sum_t;
  const std::vector<double>& seg_sum_b = sums.sum_b;
  const std::vector<double>& seg_cnt_b = products.cnt_b;
  const std::vector<double>& seg_sum_d = sums.sum_d;
  core::SE3 T = start;
  std::vector<double>& gamma = res.gamma;
  double alpha_s = 1.0, Fhat = 0.0;
  int finest_pixels = 0;
  Residuals r;
  auto staticShare = [&]() {
    if (!G) return 1.0;
    double s = 0;
    for (int i = 0; i < nseg; ++i) {
      if (gamma[static_cast<size_t>(i)] >= o.static_threshold) s += share[static_cast<size_t>(i)];
    }
    return s;
  };
  bool numeric_failure = false;
  const std::vector<double> no_gamma;
  const std::vector<double>& gamma_px = G ? gamma : no_gamma;
  for (int l = levels - 1; l >= 0 && !numeric_failure; --l) {
    core::Stopwatch level_clock;
    const PyramidLevel& Lp = prev.level(l);
    const PyramidLevel& Lc = cur.level(l);
    const bool discrimination = discrimination_on && l == 0;
    const bool own_margin = PO > 0 && l == 0;
    const LevelPixels px = collectPixels(Lp, Lc, labels[static_cast<size_t>(l)], G, o);
    if (l == 0) finest_pixels = 0;
    if (px.size() < kMinLevelPixels) {
      res.timings.level_ms[static_cast<size_t>(l)] = level_clock.lap();
      continue;
    }
    // The alignment's view of the level (FramePyramid::alignmentLevel: the depth denoised):
    // the xi step and its Cauchy scale use it; F^ and the gamma step's evidence stay on the raw
    // depth, whose noise their thresholds are made for. The same pixels in the same order as px.
    const PyramidLevel& Ap = prev.alignmentLevel(l);
    const PyramidLevel& Ac = cur.alignmentLevel(l);
    const bool separate = &Ap != &Lp || &Ac != &Lc;
    LevelPixels px_alignment;
    if (separate) px_alignment = collectPixels(Ap, Ac, labels[static_cast<size_t>(l)], G, o);
    const LevelPixels& pxa = separate ? px_alignment : px;
    Residuals r_alignment;
    Residuals& ra = separate ? r_alignment : r;
    // Ratio evidence: the residuals under the body priors, once per level (they do not change
    // during the level; only the Cauchy scale does).
    Residuals body_res;
    if (use_ratio) computeSegmentResiduals(px, Lp, body_T, o, body_res);
    Residuals own_res;
    if (own_margin) computeSegmentResiduals(px, Lp, own_T, o, own_res);
    // Residuals of the last Gauss-Newton pass are reused when its update was negligible (the
    // pass already warped every pixel at that estimate).
    bool residuals_current = false;
    double gamma_change = 0;
    int last_irls_iterations = o.max_irls_iterations;
    int level_iterations = 0;
    for (int it = 0; it < o.iterations_per_level; ++it) {
      // Residuals at the current estimate: the Cauchy scales and the per-segment evidence.
      if (!residuals_current) computeResiduals(pxa, Ap, T, o, ra);
      if (separate) computeResiduals(px, Lp, T, o, r);
      residuals_current = false;
      // xi step: c from the static-weighted residuals (the xi step's inliers are the static
      // pixels). Gamma step: residuals against the sensor noise alone (evidence factors), its
      // own scale c_e over all pixels.
      // F^ (the unit of G_p and H) stays on the raw residuals too: the denoised residuals are
      // smaller while their Gauss-Newton information is not, so an F^ from them would weaken
      // the priors against R (ours-prior, overtake: 2.47 -> 3.60 cm).
      double abs_sum = 0, abs_w = 0, raw_sum = 0, raw_w = 0, ev_sum = 0, ev_n = 0;
      for (int k = 0; k < px.size(); ++k) {
        const size_t q = static_cast<size_t>(k);
        const int sgi = px.segment[q];
        const double gk = (G && sgi >= 0) ? gamma[static_cast<size_t>(sgi)] : 1.0;
        const float a = r.photometric[q], b = r.geometric[q];
        const float aa = ra.photometric[q], ba = ra.geometric[q];
        if (!std::isnan(aa)) {
          abs_sum += gk * std::abs(aa);
          abs_w += gk;
        }
        if (!std::isnan(a)) {
          raw_sum += gk * std::abs(a);
          raw_w += gk;
          ev_sum += std::abs(a) * px.evidence_I[q];
          ev_n += 1;
        }
        if (!std::isnan(ba)) {
          abs_sum += gk * std::abs(ba);
          abs_w += gk;
        }
        if (!std::isnan(b)) {
          raw_sum += gk * std::abs(b);
          raw_w += gk;
          ev_sum += std::abs(b) * px.evidence_D[q];
          ev_n += 1;
        }
      }
      const double c =
          std::max(kMinCauchyScale, o.cauchy_c_factor * (abs_w > 0 ? abs_sum / abs_w : 0));
      const double c_raw =
          std::max(kMinCauchyScale, o.cauchy_c_factor * (raw_w > 0 ? raw_sum / raw_w : 0));
      const double c_e =
          std::max(kMinCauchyScale, o.cauchy_c_factor * (ev_n > 0 ? ev_sum / ev_n : 0));
      // Robust costs per pixel, summed per stripe (fixed stripes: the same bits for any thread
      // count) and reduced in stripe order; as products of Cauchy factors (EvidenceProducts).
      const double inv_raw = 1.0 / c_raw, inv_e = 1.0 / c_e;
      forEachStripe(px.size(), [&](int s, int begin, int end) {
        EvidenceProducts& st = stripe_sums[static_cast<size_t>(s)];
        st.reset();
        for (int k = begin; k < end; ++k) {
          const size_t q = static_cast<size_t>(k);
          const float a = r.photometric[q], b = r.geometric[q];
          if (std::isnan(a) && std::isnan(b)) continue;
          const int sgi = px.segment[q];
          const bool in_segment = sgi >= 0 && sgi < nseg;
          const size_t si = static_cast<size_t>(sgi);
          st.F_w += (G && sgi >= 0) ? gamma[si] : 1.0;
          const float aI = a * px.evidence_I[q], bD = b * px.evidence_D[q];  // NaN stays NaN
          const double fE = cauchyFactor(aI, bD, inv_e);
          ++st.E_n;
          (in_segment ? st.F[si] : st.F_other).add(cauchyFactor(a, b, inv_raw));
          (in_segment ? st.E[si] : st.E_other).add(fE);
          if (in_segment) st.seg_cnt[si] += 1.0;
          // The pixel's evidence under xi_c and under another motion of its plane (residuals
          // ao, bo there), on the residual types that exist under both, so that a residual
          // existing under one warp only (out of view, occlusion) does not decide. False when
          // no type does.
          const float nan = std::numeric_limits<float>::quiet_NaN();
          bool useI = false, useD = false;
          auto underBoth = [&](float ao, float bo, LogSum& cost_t, LogSum& cost_o) {
            useI = !std::isnan(a) && !std::isnan(ao);
            useD = !std::isnan(b) && !std::isnan(bo);
            if (!useI && !useD) return false;
            // (Most pixels use both types under both motions: fE is then the xi_c side.)
            const bool same = useI == !std::isnan(a) && useD == !std::isnan(b);
            cost_t.add(same ? fE : cauchyFactor(useI ? aI : nan, useD ? bD : nan, inv_e));
            cost_o.add(cauchyFactor(useI ? ao * px.evidence_I[q] : nan,
                                    useD ? bo * px.evidence_D[q] : nan, inv_e));
            return true;
          };
          if (use_ratio && sgi >= 0 && sgi < P) {
            const float ab = body_res.photometric[q], bb = body_res.geometric[q];
            if (underBoth(ab, bb, st.sum_t[si], st.sum_b[si])) {
              if (discrimination) {
                st.sum_d[si].add(cauchyFactor(useI ? (a - ab) * px.evidence_I[q] : nan,
                                              useD ? (b - bb) * px.evidence_D[q] : nan, inv_e));
              }
              st.cnt_b[si] += 1.0;
            }
          }
          if (own_margin && sgi >= 0 && sgi < P) {
            if (underBoth(own_res.photometric[q], own_res.geometric[q], st.own_t[si],
                          st.own_o[si])) {
              st.own_n[si] += 1.0;
            }
          }
        }
      });
      products.reset();
      for (const EvidenceProducts& st : stripe_sums) products += st;
      sums.set(products, 0.5 * c_raw * c_raw, 0.5 * c_e * c_e, G ? &gamma : nullptr);
      const double F_sum = sums.F_sum, F_w = products.F_w, E_sum = sums.E_sum;
      const int E_n = products.E_n;
      // F^: the mean robust residual per static-weighted pixel, the unit of the G_p and H terms
      // in the xi step (so they scale with R). E^: the frame's mean robust evidence per pixel
      // (all pixels, unweighted, as StaticFusion's threshold), the unit of the gamma step.
      const double floorF = cauchy(kMinCauchyScale, kMinCauchyScale);
      Fhat = std::max(F_w > 0 ? F_sum / F_w : 0.0, floorF);
      // The threshold's unit never drops below the cost of residuals at the noise level (in
      // evidence units a residual of one sigma is 1 geometric, alpha_I photometric): in a static,
      // well-tracked frame every segment sits near the mean and would otherwise be a coin toss.
      const double Enoise = cauchy(o.noise_floor_sigmas * o.photometric_weight, c_e) +
                            cauchy(o.noise_floor_sigmas, c_e);
      double Eref = E_n > 0 ? E_sum / E_n : 0.0;
      if (o.reference_median) {
        // Pixel-weighted median of the segments' mean evidence: unlike the mean it is not
        // raised by the moving segments themselves while they cover less than half the pixels.
        std::vector<std::pair<double, double>> m;  // (mean evidence, pixels)
        for (int i = 0; i < nseg; ++i) {
          const size_t k = static_cast<size_t>(i);
          if (seg_cnt[k] > 0) m.push_back({seg_sum[k] / seg_cnt[k], seg_cnt[k]});
        }
        Eref = core::weightedQuantile(std::move(m), 0.5).value_or(Eref);
      }
      const double Ehat = std::max({Eref, Enoise, floorF});

      // The plane's log-likelihood ratio per pixel in E^ units: > 0 when its body's motion
      // explains it better than xi_c does (NaN: no body prior, or no residual on this level).
      auto planeRatio = [&](int i) {
        const size_t k = static_cast<size_t>(i);
        return seg_cnt_b[k] > 0 ? (seg_sum_t[k] - seg_sum_b[k]) / seg_cnt_b[k] / Ehat
                                : std::numeric_limits<double>::quiet_NaN();
      };
      // How far apart the two motions put the plane's pixels, in the same units (summed only
      // where the discrimination check runs).
      auto planeDiscrimination = [&](int i) {
        const size_t k = static_cast<size_t>(i);
        return seg_cnt_b[k] > 0 ? seg_sum_d[k] / seg_cnt_b[k] / Ehat
                                : std::numeric_limits<double>::quiet_NaN();
      };
      // The discrimination check's margin: how much better than xi_c the frame's static planes
      // are explained by their own dense motions, a pixel-weighted quantile over the planes
      // labelled static so far (ratio_gate.h says why). 0 without own motions, and off the
      // finest level, where the discrimination check does not run.
      double ratio_margin = 0.0;
      if (own_margin) {
        std::vector<std::pair<double, double>> own;  // (own-motion ratio, pixels)
        for (int i = 0; i < P; ++i) {
          const size_t k = static_cast<size_t>(i);
          const double n = products.own_n[k];
          if (n <= 0 || gamma[k] < o.static_threshold) continue;
          own.push_back({(sums.own_t[k] - sums.own_o[k]) / n / Ehat, n});
        }
        ratio_margin = ownMotionMargin(std::move(own), o.ratio_margin_quantile);
      }
      if (G) {
        // Linear coefficient per segment, in units of E^ per pixel share.
        std::vector<double> rho_p(static_cast<size_t>(P), 0.0);
        std::vector<double> rho_disagree(static_cast<size_t>(P), 0.0);  // log(1 + d^2 / chi2)
        std::vector<double> residual_w(static_cast<size_t>(P), 1.0);
        std::vector<double> body_ratio(discrimination ? static_cast<size_t>(P) : 0,
                                       std::numeric_limits<double>::quiet_NaN());
        for (const BodyTerm& b : bodies) {
          const core::Vec6 e = twistDifference(T, b.T);
          // Minus the agreement reward: a body that moves like the camera (within sqrt(chi2)
          // sigma) is evidence FOR static, not merely no evidence against it. The reliable
          // reward only for bodies whose motion stage 4 measured.
          const double d2 = e.dot(b.A * e);
          double rp = std::log1p(d2 / o.prior_chi2) - o.prior_agreement_reward;
          if (b.measured && o.reliable_agreement_reward > 0) {
            rp -= o.reliable_agreement_reward * std::exp(-d2 / o.prior_chi2);
          }
          // The body's own verdict on its motion prior, for planes whose pixels cannot judge
          // it (ratio_min_discrimination): the ratio pooled over all of its planes' pixels.
          double pooled = 0.0, pooled_n = 0.0;
          if (discrimination) {
            for (int i : b.planes) {
              pooled += seg_sum_t[static_cast<size_t>(i)] - seg_sum_b[static_cast<size_t>(i)];
              pooled_n += seg_cnt_b[static_cast<size_t>(i)];
            }
          }
          for (int i : b.planes) {
            if (discrimination) {
              body_ratio[static_cast<size_t>(i)] = pooled_n > 0
                                                       ? pooled / pooled_n / Ehat
                                                       : std::numeric_limits<double>::quiet_NaN();
            }
            rho_p[static_cast<size_t>(i)] = rp;
            rho_disagree[static_cast<size_t>(i)] = std::log1p(d2 / o.prior_chi2);
            if (b.measured) residual_w[static_cast<size_t>(i)] = o.reliable_plane_residual_weight;
          }
        }
        // Multi-frame evidence of the plane's track (a displacement over the window, or none).
        if (o.history_weight > 0 && !in.priors.history_d2.empty()) {
          for (int i = 0; i < P; ++i) {
            const size_t k = static_cast<size_t>(i);
            const int f = in.priors.history_frames[k];
            if (f < o.history_min_frames) continue;
            const double d2 = in.priors.history_d2[k];
            const double ramp = std::min(1.0, static_cast<double>(f) / o.history_window);
            rho_p[k] += o.history_weight * ramp *
                        (std::log1p(d2 / o.history_chi2) -
                         o.history_reward * std::exp(-d2 / o.history_chi2));
          }
        }
        const double kb_sp = o.superpixel_kb > 0 ? o.superpixel_kb : o.kb;
        for (int i = 0; i < nseg; ++i) {
          const size_t k = static_cast<size_t>(i);
          if (seg_cnt[k] > 0) {
            gp.share[k] = share[k];
            double lin = seg_sum[k] / seg_cnt[k] / Ehat - o.lambda_np * (i < P ? o.kb : kb_sp);
            if (i < P && residual_w[k] != 1.0) lin *= residual_w[k];
            double rho_drop = 0.0;
            const double ratio = use_ratio && i < P ? planeRatio(i) : std::nan("");
            // G_p claims the plane moves with its body, not with the camera; when the body's
            // motion does not explain the plane's own pixels better than xi_c does, that claim
            // is the keypoints' bias (real data: corners, unregistered depth) and is dropped.
            // (Only the disagreement log(1 + d^2 / chi2): agreement rewards and the plane's
            // history stay.)
            // Where the plane's pixels cannot tell the two motions apart, its body's pooled
            // ratio judges instead (ratio_gate.h; the sums exist for planes only).
            if (i < P) {
              const double t = discrimination ? o.ratio_min_discrimination : 0.0;
              if (!ratioGateKeepsClaim(ratio, t > 0 ? planeDiscrimination(i) : 0.0,
                                       t > 0 ? body_ratio[k] : 0.0, t, ratio_margin)) {
                rho_drop = rho_disagree[k];
              }
            }
            gp.linear[k] = lin + (i < P ? o.lambda_p * (rho_p[k] - rho_drop) : 0.0);
            if (o.temporal_decay > 0 && k < in.priors.carried_evidence.size() &&
                std::isfinite(in.priors.carried_evidence[k])) {
              gp.linear[k] += o.temporal_decay * in.priors.carried_evidence[k];
            }
          } else {
            gp.share[k] = 0.0;  // no evidence on this level: follows its neighbours
            gp.linear[k] = 0.0;
          }
        }
        if (l == 0) {
          res.evidence.assign(static_cast<size_t>(nseg), std::numeric_limits<double>::quiet_NaN());
          for (int i = 0; i < nseg; ++i) {
            const size_t k = static_cast<size_t>(i);
            if (gp.share[k] > 0) {
              res.evidence[k] = std::clamp(gp.linear[k], -o.temporal_clamp,
                                           o.temporal_static_only ? 0.0 : o.temporal_clamp);
            }
          }
        }
        const std::vector<double> before = gamma;
        gamma = solveGammaGaussSeidel(gp, gamma, o.gamma_max_sweeps, o.gamma_tolerance);
        alpha_s = staticShare();
        gamma_change = 0;
        for (size_t i = 0; i < gamma.size(); ++i) {
          gamma_change = std::max(gamma_change, std::abs(gamma[i] - before[i]));
        }
      }

      // Nothing left to alternate: the segmentation settled and the last xi step converged at
      // once, so a further xi step would start (and end) where this one is.
      if (it > 0 && gamma_change < o.gamma_settle && last_irls_iterations <= 1) break;

      // IRLS Gauss-Newton on xi_c with gamma fixed.
      last_irls_iterations = 0;
      // The level's Gauss-Newton budget is shared by its alternations: the first alternations
      // get an equal share, the last one what is left.
      const int level_budget = l == 0 ? o.finest_max_irls_iterations : o.max_irls_iterations;
      const int share_it = std::max(1, level_budget / o.iterations_per_level);
      const int budget = it + 1 == o.iterations_per_level
                             ? std::max(1, level_budget - level_iterations)
                             : share_it;
      for (int k = 0; k < budget; ++k) {
        NormalEquations ne = normalEquations(pxa, Ap, T, c, gamma_px, o, &ra);
        if (l == 0) finest_pixels = ne.residual_pixels;
        core::Mat6 H = ne.H;
        core::Vec6 g = ne.g;
        for (const BodyTerm& b : bodies) {
          double kb = 0;
          for (int i : b.planes) {
            kb += o.lambda_p * Fhat * share[static_cast<size_t>(i)] * gamma[static_cast<size_t>(i)];
          }
          addMahalanobisCauchy(T, b.T, b.A, o.prior_chi2, kb, H, g);
        }
        if (in.odometry) {
          addScaledHuber(T, *in.odometry, o.prior_translation_scale,
                         o.prior_rotation_scale_deg * kDegToRad, o.prior_huber,
                         o.lambda_prior * (1.0 - alpha_s) * Fhat, H, g);
        }
        if (ne.residual_pixels < 6) break;
        // A relative 1e-9 diagonal keeps an exactly rank-deficient system (a single plane seen
        // frontally) solvable without changing well-posed solutions measurably.
        for (int i = 0; i < 6; ++i) H(i, i) += 1e-9 * H.trace() / 6.0 + 1e-15;
        const core::Vec6 delta = -Eigen::LDLT<core::Mat6>(H).solve(g);
        if (!delta.allFinite()) {
          numeric_failure = true;
          break;
        }
        T = core::SE3::exp(delta) * T;
        ++res.gauss_newton_iterations;
        ++last_irls_iterations;
        ++level_iterations;
        if (delta.head<3>().norm() < o.convergence_translation &&
            delta.tail<3>().norm() < o.convergence_rotation) {
          residuals_current = true;
          break;
        }
      }
    }
    res.timings.level_ms[static_cast<size_t>(l)] = level_clock.lap();
  }

  alpha_s = staticShare();
  res.static_share = alpha_s;
  res.prior_weight = in.odometry ? o.lambda_prior * (1.0 - alpha_s) : 0.0;
  const PyramidLevel& L0 = cur.level(0);
  const int need = std::max(200, static_cast<int>(o.min_valid_share * L0.depth.total()));
  if (numeric_failure) {
    fail("the Gauss-Newton system became singular or non-finite");
  } else if (finest_pixels < need) {
    fail("only " + std::to_string(finest_pixels) + " valid residual pixels at the finest level (" +
         std::to_string(need) + " needed)");
  } else {
    res.T_prev_cur = T;
  }
  start_out = start;
  solved = true;
  res.timings.solve_ms = clock.lap();
  res.timings.total_ms = total_clock.lap();
  return res;
}

}  // namespace

TrackResult JointTracker::track(const TrackInput& in) {
  core::Stopwatch clock;
  const TrackOptions& o = options_;
  core::SE3 start;
  bool solved = false;
  TrackResult res = trackOnce(in, o, start, solved);
  // TrackOptions::restart_static_share: a solve that kept (almost) no static pixels found no
  // rigid background. Mostly the collapse was carried over from the previous frame, whose
  // evidence (clamped at temporal_clamp, times temporal_decay) sits on every plane track, so
  // the frame is solved again without it: first from the same start, then from the measured
  // bodies' motions nearest to the reference (the odometry, else the warm start).
  const bool G = o.estimate_gamma && in.segmentation && in.segmentation->numSegments() > 0;
  if (!solved || !G || !(o.restart_static_share > 0) ||
      (res.valid && res.static_share >= o.restart_static_share)) {
    return res;
  }
  const bool gated = in.odometry && in.odometry_measured;
  const core::SE3& ref = gated ? *in.odometry : in.initial;
  auto scaled = [&](const core::SE3& a, const core::SE3& b) {
    return scaledTwistNorm(twistDifference(a, b), o.prior_translation_scale,
                           o.prior_rotation_scale_deg * kDegToRad);
  };
  struct Start {
    double distance;  // to the reference, in the H term's scales
    core::SE3 T;
    bool body;
  };
  std::vector<Start> body_starts;
  if (!in.priors.body_of_plane.empty()) {  // the bodies the solve used
    for (const SegmentPriors::Body& b : in.priors.bodies) {
      if (!measuredBody(b)) continue;
      for (const std::optional<core::SE3>& c : {std::optional<core::SE3>(b.T), b.start_T}) {
        if (!c || !(scaled(*c, start) > 1e-3)) continue;  // the first solve's start
        const double d = scaled(*c, ref);
        if (gated && !(d <= o.restart_gate)) continue;
        body_starts.push_back({d, *c, true});
      }
    }
  }
  std::stable_sort(body_starts.begin(), body_starts.end(),
                   [](const Start& a, const Start& b) { return a.distance < b.distance; });
  std::vector<Start> starts{{0.0, start, res.started_at_body_prior}};
  starts.insert(starts.end(), body_starts.begin(), body_starts.end());
  // A restart starts where it is told to, carries nothing and does not restart itself.
  TrackOptions ro = o;
  ro.initial_from_bodies = false;
  ro.restart_static_share = 0.0;
  const int tries = std::min(static_cast<int>(starts.size()), o.restart_max_solves);
  for (int k = 0; k < tries; ++k) {
    const Start& st = starts[static_cast<size_t>(k)];
    TrackInput again_in = in;
    again_in.initial = st.T;
    again_in.priors.carried_evidence.clear();
    core::SE3 unused;
    TrackResult again = trackOnce(again_in, ro, unused, solved);
    ++res.restarts;
    if (again.valid && again.static_share >= o.restart_min_static_share) {
      again.restarts = res.restarts;
      again.restarted = true;
      again.started_at_body_prior = st.body;
      res = std::move(again);
      break;
    }
  }
  res.timings.total_ms = clock.lap();  // every solve of the frame
  return res;
}

}  // namespace tessera::track
