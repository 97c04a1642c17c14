#include "eval/rpe.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "slam/core/error.h"

namespace tessera::eval {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::vector<double> accumulated(const core::Trajectory& t, bool rotation, double unit_scale) {
  std::vector<double> acc{0.0};
  acc.reserve(t.size());
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const core::SE3 m = t[k + 1].pose.inverse() * t[k].pose;  // ominus(T_{k+1}, T_k)
    sum += rotation ? core::rotationAngle(m.rotation()) * unit_scale : m.translation().norm();
    acc.push_back(sum);
  }
  return acc;
}

RpePair makePair(const core::SE3& est_rel, const core::SE3& gt_rel, double scale, bool tum_order,
                 std::size_t ei, std::size_t ej, std::size_t gi, std::size_t gj) {
  core::SE3 e = est_rel;
  e.translation() *= scale;
  const core::SE3 E = tum_order ? e * gt_rel.inverse() : gt_rel.inverse() * e;
  return {ei, ej, gi, gj, E.translation().norm(), core::rotationAngle(E.rotation())};
}

void finish(RpeResult& r) {
  if (r.pairs.size() < 2) {
    throw core::ComputeError(
        "fewer than 2 matching pose pairs between ground truth and estimate (found " +
        std::to_string(r.pairs.size()) + "); check the stamps and the delta");
  }
  std::vector<double> t, a;
  t.reserve(r.pairs.size());
  a.reserve(r.pairs.size());
  for (const auto& p : r.pairs) {
    t.push_back(p.trans);
    a.push_back(p.rot * kRadToDeg);
  }
  r.trans = computeStatistics(t);
  r.rot = computeStatistics(a);
}

RpeResult rpeTum(const core::Trajectory& gt, const core::Trajectory& est, const RpeOptions& opt) {
  const std::vector<double> sg = gt.stamps();
  const std::vector<double> se = est.stamps();
  if (sg.size() < 2 || se.size() < 2) {
    throw core::ComputeError("RPE needs at least 2 poses in each trajectory");
  }
  // The script's overlap check: distinct estimate stamps reached through the ground truth.
  std::unordered_set<std::size_t> returned;
  for (double t : se) {
    const double tg = sg[tumFindClosestIndex(sg, t + opt.offset)];
    returned.insert(tumFindClosestIndex(se, tg - opt.offset));
  }
  if (returned.size() < 2) {
    throw core::ComputeError(
        "number of overlap in the timestamps is too small; are these the right files?");
  }
  std::vector<std::pair<std::size_t, std::size_t>> index_pairs;
  const std::size_t n = se.size();
  if (opt.all_pairs) {
    index_pairs.reserve(n * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) index_pairs.emplace_back(i, j);
  } else {
    std::vector<double> index;
    switch (opt.unit) {
      case DeltaUnit::kSeconds: index = se; break;
      case DeltaUnit::kFrames:
        index.resize(n);
        for (std::size_t i = 0; i < n; ++i) index[i] = static_cast<double>(i);
        break;
      case DeltaUnit::kMetres: index = accumulated(est, false, 1.0); break;
      case DeltaUnit::kRadians: index = accumulated(est, true, 1.0); break;
      case DeltaUnit::kDegrees: index = accumulated(est, true, kRadToDeg); break;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = tumFindClosestIndex(index, index[i] + opt.delta);
      if (j != n - 1) index_pairs.emplace_back(i, j);
    }
  }
  std::vector<double> intervals(sg.size() - 1);
  for (std::size_t k = 0; k + 1 < sg.size(); ++k) intervals[k] = sg[k + 1] - sg[k];
  const double max_dt = 2.0 * computeStatistics(intervals).median;

  RpeResult r;
  r.pairs.reserve(index_pairs.size());
  for (const auto& [i, j] : index_pairs) {
    const std::size_t gi = tumFindClosestIndex(sg, se[i] + opt.offset);
    const std::size_t gj = tumFindClosestIndex(sg, se[j] + opt.offset);
    if (std::abs(sg[gi] - (se[i] + opt.offset)) > max_dt ||
        std::abs(sg[gj] - (se[j] + opt.offset)) > max_dt) {
      continue;
    }
    // ominus(est_j, est_i) = Est_j^-1 Est_i; E = ominus(that, GT_j^-1 GT_i) = dEst dGT^-1.
    const core::SE3 est_rel = est[i].pose.inverse() * est[j].pose;
    const core::SE3 gt_rel = gt[gi].pose.inverse() * gt[gj].pose;
    r.pairs.push_back(makePair(est_rel, gt_rel, opt.scale, true, i, j, gi, gj));
  }
  finish(r);
  return r;
}

RpeResult rpeEvo(const core::Trajectory& gt, const core::Trajectory& est, const RpeOptions& opt) {
  if (opt.unit != DeltaUnit::kFrames && opt.unit != DeltaUnit::kMetres) {
    throw core::ParameterError("evo mode RPE supports --delta-unit f or m");
  }
  const IndexPairs sync = associateEvo(gt.stamps(), est.stamps(), opt.offset, opt.max_difference);
  const std::size_t n = sync.size();
  std::vector<std::pair<std::size_t, std::size_t>> ids;  // indices into `sync`
  if (opt.unit == DeltaUnit::kFrames) {
    const std::size_t d = static_cast<std::size_t>(std::llround(opt.delta));
    if (d < 1 || std::abs(opt.delta - static_cast<double>(d)) > 1e-9) {
      throw core::ParameterError("evo mode RPE needs an integer frame delta >= 1");
    }
    if (opt.all_pairs) {
      for (std::size_t i = 0; i + d < n; ++i) ids.emplace_back(i, i + d);
    } else {
      for (std::size_t i = 0; i + d < n; i += d) ids.emplace_back(i, i + d);
    }
  } else {
    // evo's filter_pairs_by_path, on the estimate's synchronised positions.
    std::vector<double> dist(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      dist[k] = dist[k - 1] + (est[sync[k].second].pose.translation() -
                               est[sync[k - 1].second].pose.translation()).norm();
    }
    if (opt.all_pairs) {
      for (std::size_t i = 0; i + 1 < n; ++i) {
        std::size_t best = i + 1;
        for (std::size_t j = i + 1; j < n; ++j) {
          if (std::abs(dist[j] - dist[i] - opt.delta) < std::abs(dist[best] - dist[i] - opt.delta))
            best = j;
        }
        // evo's default relative tolerance (rel_delta_tol = 0.1).
        if (std::abs(dist[best] - dist[i] - opt.delta) <= 0.1 * opt.delta) ids.emplace_back(i, best);
      }
    } else {
      std::vector<std::size_t> marks;
      double path = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (k > 0) path += dist[k] - dist[k - 1];
        if (path >= opt.delta) {
          marks.push_back(k);
          path = 0.0;
        }
      }
      for (std::size_t k = 0; k + 1 < marks.size(); ++k) ids.emplace_back(marks[k], marks[k + 1]);
    }
  }
  RpeResult r;
  for (const auto& [a, b] : ids) {
    const auto [gi, ei] = sync[a];
    const auto [gj, ej] = sync[b];
    const core::SE3 est_rel = est[ei].pose.inverse() * est[ej].pose;
    const core::SE3 gt_rel = gt[gi].pose.inverse() * gt[gj].pose;
    r.pairs.push_back(makePair(est_rel, gt_rel, opt.scale, false, ei, ej, gi, gj));
  }
  finish(r);
  return r;
}

}  // namespace

DeltaUnit parseDeltaUnit(const std::string& s) {
  if (s == "s") return DeltaUnit::kSeconds;
  if (s == "f") return DeltaUnit::kFrames;
  if (s == "m") return DeltaUnit::kMetres;
  if (s == "rad") return DeltaUnit::kRadians;
  if (s == "deg") return DeltaUnit::kDegrees;
  throw core::ParameterError("unknown delta unit '" + s + "' (valid: s, f, m, rad, deg)");
}

std::size_t tumFindClosestIndex(const std::vector<double>& v, double t) {
  std::size_t beginning = 0, end = v.size(), best = 0;
  double difference = std::abs(v[0] - t);
  while (beginning < end) {
    const std::size_t middle = (end + beginning) / 2;
    if (std::abs(v[middle] - t) < difference) {
      difference = std::abs(v[middle] - t);
      best = middle;
    }
    if (t == v[middle]) return middle;
    if (v[middle] > t) {
      end = middle;
    } else {
      beginning = middle + 1;
    }
  }
  return best;
}

RpeResult computeRpe(const core::Trajectory& gt, const core::Trajectory& est,
                     const RpeOptions& opt) {
  if (gt.empty() || est.empty()) throw core::ComputeError("RPE of an empty trajectory");
  return opt.mode == Mode::kTum ? rpeTum(gt, est, opt) : rpeEvo(gt, est, opt);
}

}  // namespace tessera::eval
