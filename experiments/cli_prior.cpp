// `tessera prior GT --out FILE --drift-trans M_PER_S`: a drifting odometry-like camera prior.
#include <cstdio>
#include <memory>

#include "datasets/drifting_prior.h"
#include "datasets/tum_trajectory.h"
#include "experiments/cli.h"

namespace tessera::experiments {

namespace {
struct PriorArgs {
  std::string gt, out;
  datasets::DriftOptions opt;
};

void runPrior(const PriorArgs& a) {
  const core::Trajectory gt = datasets::readTumTrajectory(a.gt);
  const datasets::DriftingPrior p = datasets::makeDriftingPrior(gt, a.opt);
  char header[256];
  std::snprintf(header, sizeof header,
                "tessera prior: drift-trans %.4f m/s, drift-rot %.5f rad/s, seed %llu",
                a.opt.drift_trans,
                a.opt.drift_rot < 0 ? datasets::kDefaultRotPerTrans * a.opt.drift_trans
                                    : a.opt.drift_rot,
                static_cast<unsigned long long>(a.opt.seed));
  datasets::writeTumTrajectory(a.out, p.prior, header);
  if (p.calibrated) {
    std::printf("prior %s: %zu poses, RPE(1 s) trans %.4f m/s, rot %.5f rad/s (%.3f deg/s)\n",
                a.out.c_str(), p.prior.size(), p.rpe_trans, p.rpe_rot, p.rpe_rot * 180.0 / M_PI);
  } else {
    std::printf("prior %s: %zu poses; trajectory too short for a 1 s RPE, drift not calibrated\n",
                a.out.c_str(), p.prior.size());
  }
}
}  // namespace

void registerPriorCommand(CLI::App& app) {
  auto a = std::make_shared<PriorArgs>();
  CLI::App* c = app.add_subcommand(
      "prior", "Odometry-like camera prior: ground truth plus calibrated drift (TUM format)");
  c->add_option("GT_FILE", a->gt, "ground-truth trajectory (TUM format)")->required();
  c->add_option("--out", a->out, "output trajectory file")->required();
  c->add_option("--drift-trans", a->opt.drift_trans,
                "target RPE(1 s) translational RMSE, m/s (paper: 0.07)")
      ->required()->check(CLI::NonNegativeNumber);
  c->add_option("--drift-rot", a->opt.drift_rot,
                "target RPE(1 s) rotational RMSE, rad/s (default 0.1 rad/m x drift-trans)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--seed", a->opt.seed, "noise seed")->capture_default_str();
  c->callback([a] { runPrior(*a); });
}

}  // namespace tessera::experiments
