// `tessera eval ate|rpe|seg|objects`: the metrics of eval/ on files, printed like the TUM
// scripts' --verbose output and optionally saved as JSON (schemas in docs/json-schemas.md).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "datasets/tum_trajectory.h"
#include "eval/ate.h"
#include "eval/rpe.h"
#include "experiments/cli.h"
#include "experiments/json_output.h"
#include "slam/core/atomic_file.h"

namespace tessera::experiments {

namespace {

struct AteArgs {
  std::string gt, est, mode = "tum", align = "se3", save_assoc, save_aligned, json;
  double max_difference = -1.0, offset = 0.0, scale = 1.0;
  bool skip_invalid = false;
};

struct RpeArgs {
  std::string gt, est, mode = "tum", unit = "s", json;
  double delta = 1.0, offset = 0.0, scale = 1.0, max_difference = 0.01;
  bool all_pairs = false, skip_invalid = false;
};

void printStats(const std::string& prefix, const eval::ErrorStatistics& s, const char* unit) {
  std::printf("%s.rmse %f %s\n", prefix.c_str(), s.rmse, unit);
  std::printf("%s.mean %f %s\n", prefix.c_str(), s.mean, unit);
  std::printf("%s.median %f %s\n", prefix.c_str(), s.median, unit);
  std::printf("%s.std %f %s\n", prefix.c_str(), s.std, unit);
  std::printf("%s.min %f %s\n", prefix.c_str(), s.min, unit);
  std::printf("%s.max %f %s\n", prefix.c_str(), s.max, unit);
}

void runAte(const AteArgs& a) {
  datasets::TrajectoryReadOptions ro;
  ro.skip_invalid_rows = a.skip_invalid;
  const core::Trajectory gt = datasets::readTumTrajectory(a.gt, ro);
  const core::Trajectory est = datasets::readTumTrajectory(a.est, ro);
  eval::AteOptions opt;
  opt.mode = eval::parseMode(a.mode);
  opt.align = eval::parseAlignMode(a.align);
  opt.max_difference = a.max_difference;
  opt.offset = a.offset;
  opt.scale = a.scale;
  const eval::AteResult r = eval::computeAte(gt, est, opt);

  std::printf("compared_pose_pairs %zu pairs\n", r.stats.count);
  printStats("absolute_translational_error", r.stats, "m");
  if (opt.align == eval::AlignMode::kSim3) std::printf("alignment_scale %f\n", r.alignment.scale);

  if (!a.save_assoc.empty()) {
    // The TUM script's --save_associations layout: stamp_gt x y z stamp_est x' y' z' (aligned).
    std::string out;
    char buf[256];
    for (const auto& [i, j] : r.pairs) {
      const core::Vec3 g = gt[i].pose.translation();
      const core::Vec3 e = r.alignment.apply(opt.scale * est[j].pose.translation());
      std::snprintf(buf, sizeof buf, " %.9f %.9f %.9f ", g.x(), g.y(), g.z());
      out += datasets::formatStamp(gt[i].stamp) + buf + datasets::formatStamp(est[j].stamp);
      std::snprintf(buf, sizeof buf, " %.9f %.9f %.9f\n", e.x(), e.y(), e.z());
      out += buf;
    }
    core::writeFileAtomically(a.save_assoc, out);
  }
  if (!a.save_aligned.empty()) {
    datasets::writeTumTrajectory(a.save_aligned, eval::alignedTrajectory(est, r, opt.scale),
                                 "estimate aligned onto " + a.gt);
  }
  if (!a.json.empty()) {
    nlohmann::ordered_json j = statsToJson(r.stats);
    j["mode"] = a.mode;
    j["align"] = a.align;
    j["scale"] = r.alignment.scale;
    writeJson(a.json, j);
  }
}

void runRpe(const RpeArgs& a) {
  datasets::TrajectoryReadOptions ro;
  ro.skip_invalid_rows = a.skip_invalid;
  const core::Trajectory gt = datasets::readTumTrajectory(a.gt, ro);
  const core::Trajectory est = datasets::readTumTrajectory(a.est, ro);
  eval::RpeOptions opt;
  opt.mode = eval::parseMode(a.mode);
  opt.delta = a.delta;
  opt.unit = eval::parseDeltaUnit(a.unit);
  opt.all_pairs = a.all_pairs;
  opt.offset = a.offset;
  opt.scale = a.scale;
  opt.max_difference = a.max_difference;
  const eval::RpeResult r = eval::computeRpe(gt, est, opt);

  std::printf("compared_pose_pairs %zu pairs\n", r.trans.count);
  printStats("translational_error", r.trans, "m");
  printStats("rotational_error", r.rot, "deg");
  if (!a.json.empty()) {
    nlohmann::ordered_json j;
    j["pairs"] = r.trans.count;
    j["trans"] = statsToJson(r.trans, false);
    j["rot"] = statsToJson(r.rot, false);
    j["mode"] = a.mode;
    j["delta"] = a.delta;
    j["delta_unit"] = a.unit;
    writeJson(a.json, j);
  }
}

}  // namespace

void registerEvalCommands(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "Trajectory and segmentation metrics");
  eval->require_subcommand(1);

  auto ate = std::make_shared<AteArgs>();
  CLI::App* c = eval->add_subcommand("ate", "Absolute trajectory error (TUM evaluate_ate.py / evo_ape)");
  c->add_option("GT", ate->gt, "ground-truth trajectory (TUM format)")->required();
  c->add_option("EST", ate->est, "estimated trajectory (TUM format)")->required();
  c->add_option("--max-difference", ate->max_difference,
                "max |dt| to associate stamps, s (default 0.02 tum, 0.01 evo)");
  c->add_option("--offset", ate->offset, "time offset added to the estimate's stamps, s")->capture_default_str();
  c->add_option("--scale", ate->scale, "scale applied to the estimate's positions")->capture_default_str();
  c->add_option("--mode", ate->mode, "association rules: tum (one-to-one, greedy) or evo")
      ->check(CLI::IsMember({"tum", "evo"}))->capture_default_str();
  c->add_option("--align", ate->align, "alignment: se3 (Horn), sim3 (Umeyama with scale), none")
      ->check(CLI::IsMember({"se3", "sim3", "none"}))->capture_default_str();
  c->add_option("--save-associations", ate->save_assoc, "write the associated, aligned positions");
  c->add_option("--save-aligned", ate->save_aligned, "write the aligned estimate (TUM format)");
  c->add_option("--json", ate->json, "write the statistics as JSON");
  c->add_flag("--skip-invalid", ate->skip_invalid,
              "drop rows with NaN or zero quaternion (with a warning) instead of failing");
  c->callback([ate] { runAte(*ate); });

  auto rpe = std::make_shared<RpeArgs>();
  c = eval->add_subcommand("rpe", "Relative pose error (TUM evaluate_rpe.py --fixed_delta / evo_rpe)");
  c->add_option("GT", rpe->gt, "ground-truth trajectory (TUM format)")->required();
  c->add_option("EST", rpe->est, "estimated trajectory (TUM format)")->required();
  c->add_option("--delta", rpe->delta, "pose distance of the pairs, in --delta-unit")->capture_default_str();
  c->add_option("--delta-unit", rpe->unit, "s (seconds), f (frames), m (path), rad, deg")
      ->check(CLI::IsMember({"s", "f", "m", "rad", "deg"}))->capture_default_str();
  c->add_option("--mode", rpe->mode, "tum (evaluate_rpe.py) or evo (synchronised, dGT^-1 dEst)")
      ->check(CLI::IsMember({"tum", "evo"}))->capture_default_str();
  c->add_option("--offset", rpe->offset, "time offset added to the estimate's stamps, s")->capture_default_str();
  c->add_option("--scale", rpe->scale, "scale applied to the estimate's relative translations")->capture_default_str();
  c->add_option("--max-difference", rpe->max_difference, "evo mode: max |dt| to synchronise, s")
      ->capture_default_str();
  c->add_flag("--all-pairs", rpe->all_pairs,
              "tum: every ordered pair (no random subsampling); evo: all overlapping pairs");
  c->add_option("--json", rpe->json, "write the statistics as JSON");
  c->add_flag("--skip-invalid", rpe->skip_invalid,
              "drop rows with NaN or zero quaternion with a warning, as evaluate_rpe.py does");
  c->callback([rpe] { runRpe(*rpe); });

  registerEvalSegCommand(*eval);
  registerEvalObjectsCommand(*eval);
}

}  // namespace tessera::experiments
