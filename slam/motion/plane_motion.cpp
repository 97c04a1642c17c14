#include "slam/motion/plane_motion.h"

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <cmath>
#include <opencv2/core/utility.hpp>

namespace tessera::motion {

MotionPrior weakMotionPrior(const PlaneMotionOptions& opt, const core::SE3& mean) {
  MotionPrior p;
  p.T = mean;
  p.sigma_translation = opt.prior_sigma_translation;
  p.sigma_rotation = opt.prior_sigma_rotation_deg * M_PI / 180.0;
  return p;
}

MotionSolve solveMotion(const std::vector<WeightedObservation>& terms, const core::SE3& initial,
                        const MotionPrior* prior, const PlaneMotionOptions& opt) {
  MotionSolve out;
  out.T = initial;
  const core::Mat3 R0 = initial.rotation();
  double w[3] = {0.0, 0.0, 0.0};
  double t[3] = {initial.translation().x(), initial.translation().y(), initial.translation().z()};

  ceres::Problem::Options po;
  po.enable_fast_removal = false;
  ceres::Problem problem(po);
  for (const WeightedObservation& term : terms) {
    if (term.weight <= 0.0) continue;
    const PlaneObservation& o = *term.observation;
    if (!o.pairs.empty()) {
      problem.AddResidualBlock(new KeypointsCost(o.pairs.data(), static_cast<int>(o.pairs.size()),
                                                 term.weight, opt.huber_delta, R0),
                               nullptr, w, t);
    }
    if (o.plane_term && opt.lambda_h > 0.0) {
      problem.AddResidualBlock(
          new PlaneTermCost(*o.plane_term, term.weight * planeTermLambda(*o.plane_term, opt), R0),
          nullptr, w, t);
    }
    if (o.dense)
      problem.AddResidualBlock(new DenseMotionCost(*o.dense, term.weight, R0), nullptr, w, t);
  }
  if (prior) {
    problem.AddResidualBlock(
        new MotionPriorCost(prior->T, prior->sigma_translation, prior->sigma_rotation, R0), nullptr,
        w, t);
  }
  if (problem.NumResidualBlocks() == 0) {
    out.converged = true;
    return out;
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = opt.function_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  out.T = core::SE3(core::expSO3(Eigen::Map<const core::Vec3>(w)) * R0,
                    Eigen::Map<const core::Vec3>(t));
  out.iterations = static_cast<int>(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.cost = motionCost(terms, out.T, opt);
  return out;
}

std::vector<PlaneMotion> estimatePlaneMotions(const std::vector<PlaneObservation>& obs,
                                              const PlaneMotionOptions& opt,
                                              const std::optional<core::SE3>& motion_prior,
                                              bool parallel) {
  const int P = static_cast<int>(obs.size());
  std::vector<PlaneMotion> out(P);
  const MotionPrior prior = weakMotionPrior(opt, motion_prior.value_or(core::SE3()));
  auto solveOne = [&](int i) {
    const PlaneObservation& o = obs[i];
    PlaneMotion& m = out[i];
    m.status = o.status;
    m.matches = static_cast<int>(o.pairs.size());
    m.dense = o.dense;
    const MotionSolve s =
        solveMotion({{&o, 1.0}}, core::SE3(), o.measured() ? nullptr : &prior, opt);
    m.T = s.T;
    m.cost = s.cost;
    m.own_T = s.T;
    m.own_cost = s.cost;
    m.own_information = motionHessian({{&o, 1.0}}, s.T, opt);
    m.solver_iterations = s.iterations;
  };
  if (parallel && P > 1) {
    cv::parallel_for_(cv::Range(0, P), [&](const cv::Range& r) {
      for (int i = r.start; i < r.end; ++i) solveOne(i);
    });
  } else {
    for (int i = 0; i < P; ++i) solveOne(i);
  }
  return out;
}

}  // namespace tessera::motion
