#include "eval/ate.h"

#include "slam/core/error.h"

namespace tessera::eval {

Mode parseMode(const std::string& s) {
  if (s == "tum") return Mode::kTum;
  if (s == "evo") return Mode::kEvo;
  throw core::ParameterError("unknown mode '" + s + "' (valid: tum, evo)");
}

AlignMode parseAlignMode(const std::string& s) {
  if (s == "se3") return AlignMode::kSE3;
  if (s == "sim3") return AlignMode::kSim3;
  if (s == "none") return AlignMode::kNone;
  throw core::ParameterError("unknown alignment '" + s + "' (valid: se3, sim3, none)");
}

AteResult computeAte(const core::Trajectory& gt, const core::Trajectory& est,
                     const AteOptions& opt) {
  AteResult r;
  const double max_diff =
      opt.max_difference >= 0.0 ? opt.max_difference : (opt.mode == Mode::kTum ? 0.02 : 0.01);
  r.pairs = opt.mode == Mode::kTum ? associateTum(gt.stamps(), est.stamps(), opt.offset, max_diff)
                                   : associateEvo(gt.stamps(), est.stamps(), opt.offset, max_diff);
  if (r.pairs.empty()) {
    throw core::ComputeError(
        "no pose pairs associate between ground truth and estimate (max difference " +
        std::to_string(max_diff) + " s); are these the right files?");
  }
  std::vector<core::Vec3> model, data;
  model.reserve(r.pairs.size());
  data.reserve(r.pairs.size());
  for (const auto& [i, j] : r.pairs) {
    data.push_back(gt[i].pose.translation());
    model.push_back(opt.scale * est[j].pose.translation());
  }
  if (opt.align != AlignMode::kNone) {
    if (model.size() < 3) {
      throw core::ComputeError("alignment needs at least 3 associated pose pairs, found " +
                               std::to_string(model.size()));
    }
    r.alignment = alignPoints(model, data, opt.align == AlignMode::kSim3);
  }
  r.errors.resize(model.size());
  for (std::size_t k = 0; k < model.size(); ++k) {
    r.errors[k] = (r.alignment.apply(model[k]) - data[k]).norm();
  }
  r.stats = computeStatistics(r.errors);
  return r;
}

core::Trajectory alignedTrajectory(const core::Trajectory& est, const AteResult& r, double scale) {
  core::Trajectory out;
  for (const auto& p : est) {
    const core::Vec3 t = r.alignment.apply(scale * p.pose.translation());
    out.push_back(p.stamp, core::SE3(r.alignment.R * p.pose.rotation(), t));
  }
  return out;
}

}  // namespace tessera::eval
