#include "slam/motion/multimotion.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/utility.hpp>

#include "slam/core/error.h"
#include "slam/core/stopwatch.h"

namespace tessera::motion {

namespace {

// The multi-frame pair tests that raise a per-frame f: the history's sums
// (relative_motion_history.h) and the long baseline's direct comparison (plane_baseline.h);
// either may be absent. A pair's statistic is the larger of the two, each divided by its
// calibration scale (statistic_calibration.h); so is the per-frame f (frameF).
struct PairTests {
  const RelativeMotionHistory* history = nullptr;
  const RelativeMotionHistory* baseline = nullptr;
  StatisticScales scales;
  bool any() const {
    return (history && history->planes() > 0) || (baseline && baseline->planes() > 0);
  }
  double statistic(int i, int j) const {
    double f = 0.0;
    if (history) f = history->statistic(i, j) / scales.history;
    if (baseline) f = std::max(f, baseline->statistic(i, j) / scales.baseline);
    return f;
  }
  double frameF(double f) const { return f / scales.frame; }
};

// The f of two groups of measured planes (a union of components, two disconnected bodies):
// groupDiscrepancy, raised to the pair tests' statistic of the groups' anchors where that is
// larger. An anchor is the plane of its group whose own motion fixes translation best (largest
// trace of the translation block of its information; ties: lower index): one pair per test, so
// a union of two large groups is not refused by the largest of many chi-square draws.
double groupF(const std::vector<int>& a, const std::vector<int>& b,
              const std::vector<PlaneObservation>& obs, const std::vector<PlaneMotion>& motions,
              const PlaneMotionOptions& opt, const PairTests& tests) {
  const double f = tests.frameF(groupDiscrepancy(a, b, obs, motions, opt));
  if (!tests.any() || a.empty() || b.empty()) return f;
  auto anchor = [&](const std::vector<int>& planes) {
    int best = planes.front();
    for (int i : planes) {
      if (motions[i].own_information.topLeftCorner<3, 3>().trace() >
          motions[best].own_information.topLeftCorner<3, 3>().trace()) {
        best = i;
      }
    }
    return best;
  };
  return std::max(f, tests.statistic(anchor(a), anchor(b)));
}

// MultimotionOptions::merge_disconnected: greedy, lowest group f first, until no pair of bodies
// with measured planes passes the group test. Bodies are then re-ordered by their smallest
// plane index (the grouping's convention). Deterministic (ties: lower body indices).
void mergeDisconnectedBodies(PlaneGrouping& g, const std::vector<PlaneObservation>& obs,
                             const std::vector<PlaneMotion>& motions, const MultimotionOptions& opt,
                             const PairTests& tests) {
  auto measuredOf = [&](const std::vector<int>& planes) {
    std::vector<int> m;
    for (int i : planes) {
      if (obs[i].measured()) m.push_back(i);
    }
    return m;
  };
  // A body takes part only if its own data fix its motion well (the largest translation
  // standard deviation of its summed plane Hessians below merge_disconnected_max_sigma): a far
  // face with few keypoints fits almost any motion, and testing it against every other body
  // (not only its neighbours) would merge moving boxes into the background by chance.
  auto identifiable = [&](const std::vector<int>& planes) {
    if (planes.empty()) return false;
    core::Mat6 H = core::Mat6::Zero();
    for (int i : planes) H += motions[i].own_information;
    const Eigen::LDLT<core::Mat6> ldlt(H);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
    const core::Mat6 C = ldlt.solve(core::Mat6::Identity());
    const Eigen::SelfAdjointEigenSolver<core::Mat3> es(C.topLeftCorner<3, 3>());
    const double max_var = es.eigenvalues().maxCoeff();
    return std::isfinite(max_var) && max_var > 0 &&
           std::sqrt(max_var) < opt.merge_disconnected_max_sigma;
  };
  std::vector<std::vector<int>>& bodies = g.bodies;
  bool merged_any = false;
  for (;;) {
    const int M = static_cast<int>(bodies.size());
    std::vector<std::vector<int>> measured(M);
    for (int m = 0; m < M; ++m) {
      measured[m] = measuredOf(bodies[m]);
      if (!identifiable(measured[m])) measured[m].clear();
    }
    double best_f = std::numeric_limits<double>::infinity();
    int best_a = -1, best_b = -1;
    for (int a = 0; a < M; ++a) {
      if (measured[a].empty()) continue;
      for (int b = a + 1; b < M; ++b) {
        if (measured[b].empty()) continue;
        const double f = groupF(measured[a], measured[b], obs, motions, opt.plane, tests);
        if (f < best_f) best_f = f, best_a = a, best_b = b;
      }
    }
    if (best_a < 0 || mergeScore(best_f, opt) <= opt.merge_threshold) break;
    std::vector<int>& into = bodies[best_a];
    into.insert(into.end(), bodies[best_b].begin(), bodies[best_b].end());
    std::sort(into.begin(), into.end());
    bodies.erase(bodies.begin() + best_b);
    merged_any = true;
  }
  if (!merged_any) return;
  std::sort(bodies.begin(), bodies.end(), [](const std::vector<int>& x, const std::vector<int>& y) {
    return x.front() < y.front();
  });
  for (std::size_t m = 0; m < bodies.size(); ++m) {
    for (int i : bodies[m]) g.body_of_plane[i] = static_cast<int>(m);
  }
}

using core::Stopwatch;

// Runs body(i) for i in [0, n), over cv::parallel_for_ when asked. Every call writes only its
// own outputs, so the schedule cannot change the result.
template <typename F>
void forEach(int n, bool parallel, const F& body) {
  if (parallel && n > 1) {
    cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) {
      for (int i = r.start; i < r.end; ++i) body(i);
    });
  } else {
    for (int i = 0; i < n; ++i) body(i);
  }
}

struct Incidence {
  int neighbour;
  int edge;
};

}  // namespace

MultimotionResult segmentMultimotion(const std::vector<PlaneObservation>& obs,
                                     const segment::RegionGraph& graph,
                                     const MultimotionOptions& opt,
                                     const std::optional<core::SE3>& motion_prior,
                                     const RelativeMotionHistory* previous_history,
                                     const RelativeMotionHistory* baseline,
                                     const StatisticScales& scales) {
  opt.validate();
  Stopwatch total, watch;
  const int P = static_cast<int>(obs.size());
  if (graph.nodes != P) {
    throw core::ParameterError(fmt::format(
        "segmentMultimotion: the plane graph has {} nodes for {} observations", graph.nodes, P));
  }
  const int E = static_cast<int>(graph.edges.size());
  std::vector<std::vector<Incidence>> incident(P);
  for (int e = 0; e < E; ++e) {
    const segment::RegionEdge& g = graph.edges[e];
    if (g.a < 0 || g.b < 0 || g.a >= P || g.b >= P || g.a == g.b) {
      throw core::ParameterError(
          fmt::format("segmentMultimotion: edge {} ({}, {}) is invalid", e, g.a, g.b));
    }
    incident[g.a].push_back({g.b, e});
    incident[g.b].push_back({g.a, e});
  }
  if (baseline && baseline->planes() > 0 && baseline->planes() != P) {
    throw core::ParameterError(
        fmt::format("segmentMultimotion: the baseline has {} planes for {} observations",
                    baseline->planes(), P));
  }

  MultimotionResult out;
  out.merge_threshold = opt.merge_threshold;
  out.scales = scales;
  // First T-step: b = 0, every plane alone from T = I.
  out.planes = estimatePlaneMotions(obs, opt.plane, motion_prior, opt.parallel);
  out.t_steps = 1;
  const RelativeMotionHistory* history = nullptr;
  if (opt.history_decay > 0.0) {
    out.history = RelativeMotionHistory::update(
        previous_history, obs, out.planes, opt.history_decay,
        motion_prior ? motion_prior->rotation() : core::Mat3::Identity(), opt.plane, opt.parallel);
    history = &out.history;
  }
  const PairTests tests{history, baseline, scales};
  out.timings.plane_motion_ms = watch.lap();

  out.edges.resize(E);
  for (int e = 0; e < E; ++e) {
    out.edges[e].a = graph.edges[e].a;
    out.edges[e].b = graph.edges[e].b;
    out.edges[e].border = graph.edges[e].border;
  }
  // The pair tests' statistic of every edge: fixed for the frame (own motions), so once, not
  // in every b-step.
  std::vector<double> pair_f(E, 0.0);
  if (tests.any()) {
    for (int e = 0; e < E; ++e) pair_f[e] = tests.statistic(out.edges[e].a, out.edges[e].b);
  }
  // Every edge's raw statistics (NaN where it has none), for the calibration of the next
  // frames: only the edges this frame merges are kept (below).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> raw_frame(E, nan);
  const MotionPrior prior = weakMotionPrior(opt.plane, motion_prior.value_or(core::SE3()));
  std::vector<double> b_used(E, 0.0);  // the b of the last T-step
  for (;;) {
    // b-step.
    double max_change = 0.0;
    for (int e = 0; e < E; ++e) {
      PlaneEdgeScore& s = out.edges[e];
      const double raw =
          motionDiscrepancy(obs[s.a], out.planes[s.a], obs[s.b], out.planes[s.b], opt.plane).f;
      // At the planes' own motions (the first b-step): the likelihood-ratio statistic the
      // calibration needs, where both motions are measured.
      if (out.t_steps == 1 && obs[s.a].measured() && obs[s.b].measured()) raw_frame[e] = raw;
      s.f = tests.frameF(raw);
      if (tests.any()) s.f = std::max(s.f, pair_f[e]);
      s.score = mergeScore(s.f, opt);
    }
    for (int e = 0; e < E; ++e)
      max_change = std::max(max_change, std::abs(out.edges[e].score - b_used[e]));
    if (out.t_steps >= opt.max_iterations || !(max_change > opt.b_tolerance)) break;
    // T-step: only planes with a changed edge have a changed objective.
    forEach(P, opt.parallel, [&](int i) {
      bool changed = false;
      for (const Incidence& n : incident[i]) {
        changed |= std::abs(out.edges[n.edge].score - b_used[n.edge]) > opt.b_tolerance;
      }
      if (!changed) return;
      std::vector<WeightedObservation> terms{{&obs[i], 1.0}};
      for (const Incidence& n : incident[i]) {
        const double w = opt.lambda_1 * out.edges[n.edge].score;
        if (w >= opt.min_coupling) terms.push_back({&obs[n.neighbour], w});
      }
      PlaneMotion& m = out.planes[i];
      const MotionSolve s =
          solveMotion(terms, m.T, obs[i].measured() ? nullptr : &prior, opt.plane);
      m.T = s.T;
      m.cost = planeCost(obs[i], s.T, opt.plane);
      m.solver_iterations += s.iterations;
    });
    for (int e = 0; e < E; ++e) b_used[e] = out.edges[e].score;
    ++out.t_steps;
  }
  out.timings.joint_ms = watch.lap();
  // The calibration's samples are the edges that merge (statistic_calibration.h: pairs across
  // bodies would bias its quantile upwards; a merged pair across bodies sits at the top of the
  // merged values, far from the low quantile that is used).
  for (int e = 0; e < E; ++e) {
    if (!(out.edges[e].score > opt.merge_threshold) || std::isnan(raw_frame[e])) continue;
    const int a = out.edges[e].a, b = out.edges[e].b;
    out.samples.frame.push_back(raw_frame[e]);
    if (history && history->planes() > 0) out.samples.history.push_back(history->statistic(a, b));
    if (baseline && baseline->planes() > 0) {
      out.samples.baseline.push_back(baseline->statistic(a, b));
    }
  }

  std::vector<bool> measured(P);
  for (int i = 0; i < P; ++i) measured[i] = obs[i].measured();
  MergeCheck check;
  if (opt.check_unions) {
    check = [&](const std::vector<int>& a, const std::vector<int>& b) {
      return mergeScore(groupF(a, b, obs, out.planes, opt.plane, tests), opt) > opt.merge_threshold;
    };
  }
  PlaneGrouping grouping =
      groupPlanes(P, out.edges, measured, opt.merge_threshold, opt.weak_plane_margin, check);
  if (opt.merge_disconnected) mergeDisconnectedBodies(grouping, obs, out.planes, opt, tests);
  out.body_of_plane = std::move(grouping.body_of_plane);
  const int M = static_cast<int>(grouping.bodies.size());
  out.bodies.resize(M);
  for (int m = 0; m < M; ++m) out.bodies[m].planes = std::move(grouping.bodies[m]);
  out.timings.grouping_ms = watch.lap();

  forEach(M, opt.parallel, [&](int m) {
    RigidBody& body = out.bodies[m];
    std::vector<const PlaneObservation*> planes;
    int start = body.planes.front();  // the body's first measured plane starts the fallback
    for (int i : body.planes) {
      planes.push_back(&obs[i]);
      if (!obs[start].measured() && obs[i].measured()) start = i;
    }
    body.prior = estimateRigidBodyPrior(planes, out.planes[start].T, prior,
                                        bodySeed(opt.prior.seed, m), opt.prior, opt.plane);
  });
  out.timings.priors_ms = watch.lap();
  out.timings.total_ms = total.lap();
  return out;
}

MultimotionResult segmentMultimotion(
    const segment::FrameSegmentation& prev, const segment::FrameSegmentation& cur,
    const FrameFeatures& prev_features, const FrameFeatures& cur_features,
    const std::vector<KeypointMatch>& matches, const PlaneAssociation& association,
    const MultimotionOptions& opt, const std::optional<core::SE3>& motion_prior,
    const ObservationHook& add_evidence, const RelativeMotionHistory* history,
    const RelativeMotionHistory* baseline, const StatisticScales& scales) {
  Stopwatch watch;
  const core::Mat3 R = motion_prior ? motion_prior->rotation() : core::Mat3::Identity();
  std::vector<PlaneObservation> obs = buildPlaneObservations(prev, cur, prev_features, cur_features,
                                                             matches, association, opt.plane, R);
  if (add_evidence) add_evidence(obs);
  const double build_ms = watch.lap();
  MultimotionResult r =
      segmentMultimotion(obs, cur.plane_graph, opt, motion_prior, history, baseline, scales);
  r.timings.observations_ms = build_ms;
  r.timings.total_ms += build_ms;
  return r;
}

std::string MultimotionResult::summary() const {
  int counts[3] = {0, 0, 0};
  for (const PlaneMotion& p : planes) ++counts[static_cast<int>(p.status)];
  int merged = 0;
  for (const PlaneEdgeScore& e : edges) merged += e.score > merge_threshold;
  std::string s = fmt::format(
      "multimotion: {} planes ({} measured, {} plane+prior, {} unknown), {} edges ({} with b > "
      "0.9), {} bodies, {} T-steps\n",
      planes.size(), counts[0], counts[1], counts[2], edges.size(), merged, bodies.size(), t_steps);
  for (std::size_t m = 0; m < bodies.size(); ++m) {
    const RigidBody& b = bodies[m];
    std::string list;
    for (std::size_t k = 0; k < b.planes.size(); ++k) {
      list += (k ? "," : "") + std::to_string(b.planes[k]);
    }
    const core::Vec3 t = b.prior.T.translation();
    const double deg = core::rotationAngle(b.prior.T.rotation()) * 180.0 / M_PI;
    const core::Mat6& C = b.prior.covariance;
    const double sigma_t = std::sqrt(C(0, 0) + C(1, 1) + C(2, 2));
    const double sigma_r = std::sqrt(C(3, 3) + C(4, 4) + C(5, 5)) * 180.0 / M_PI;
    s += fmt::format(
        "  body {}: planes [{}], t = [{:.4f} {:.4f} {:.4f}] m, rot {:.3f} deg, inliers {}/{} "
        "({:.0f} %), sigma {:.2f} mm / {:.3f} deg{}\n",
        m, list, t.x(), t.y(), t.z(), deg, b.prior.inliers, b.prior.keypoints,
        100.0 * b.prior.inlier_ratio, 1000.0 * sigma_t, sigma_r,
        b.prior.reliable ? "" : ", UNRELIABLE");
  }
  s += fmt::format(
      "  timings: {:.2f} ms (observations {:.2f}, planes {:.2f}, joint {:.2f}, grouping {:.2f}, "
      "priors {:.2f})",
      timings.total_ms, timings.observations_ms, timings.plane_motion_ms, timings.joint_ms,
      timings.grouping_ms, timings.priors_ms);
  return s;
}

}  // namespace tessera::motion
