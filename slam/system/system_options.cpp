#include "slam/system/system_options.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <vector>

#include "slam/core/atomic_file.h"
#include "slam/core/error.h"
#include "slam/core/yaml_options.h"

namespace tessera::system {

namespace {

// One table per options struct: field name -> (YAML setter, JSON getter). The same table serves
// fromYaml and toJson, so a field is never readable but unrecorded or the other way round.
template <typename O>
struct Field {
  std::string name;
  std::function<void(O&, const YAML::Node&)> set;
  std::function<nlohmann::ordered_json(const O&)> get;
};

template <typename O, typename T>
Field<O> field(const std::string& name, T O::*member) {
  return {name, [member](O& o, const YAML::Node& n) { o.*member = n.as<T>(); },
          [member](const O& o) { return nlohmann::ordered_json(o.*member); }};
}

const std::vector<Field<motion::FeatureOptions>>& featureFields() {
  using F = motion::FeatureOptions;
  static const std::vector<Field<F>> f = {
      field("max_features", &F::max_features),
      field("scale_factor", &F::scale_factor),
      field("levels", &F::levels),
      field("fast_threshold", &F::fast_threshold),
      field("fast_threshold_min", &F::fast_threshold_min),
      field("grid_cols", &F::grid_cols),
      field("grid_rows", &F::grid_rows),
      field("plane_depth_gate", &F::plane_depth_gate),
      field("plane_depth_sigma", &F::plane_depth_sigma),
      {"noise_axial_a", [](F& o, const YAML::Node& n) { o.noise.axial_a = n.as<double>(); },
       [](const F& o) { return nlohmann::ordered_json(o.noise.axial_a); }},
      {"noise_axial_b", [](F& o, const YAML::Node& n) { o.noise.axial_b = n.as<double>(); },
       [](const F& o) { return nlohmann::ordered_json(o.noise.axial_b); }},
      {"noise_axial_z0", [](F& o, const YAML::Node& n) { o.noise.axial_z0 = n.as<double>(); },
       [](const F& o) { return nlohmann::ordered_json(o.noise.axial_z0); }},
      {"noise_sigma_px", [](F& o, const YAML::Node& n) { o.noise.sigma_px = n.as<double>(); },
       [](const F& o) { return nlohmann::ordered_json(o.noise.sigma_px); }},
  };
  return f;
}

const std::vector<Field<motion::MatchOptions>>& matchFields() {
  using F = motion::MatchOptions;
  static const std::vector<Field<F>> f = {field("max_hamming", &F::max_hamming),
                                          field("ratio", &F::ratio),
                                          field("cross_check", &F::cross_check)};
  return f;
}

const std::vector<Field<motion::AssociationOptions>>& associationFields() {
  using F = motion::AssociationOptions;
  static const std::vector<Field<F>> f = {field("max_normal_angle_deg", &F::max_normal_angle_deg),
                                          field("max_plane_distance", &F::max_plane_distance),
                                          field("min_jaccard", &F::min_jaccard),
                                          field("stride", &F::stride)};
  return f;
}

const std::vector<Field<motion::PlaneMotionOptions>>& planeMotionFields() {
  using F = motion::PlaneMotionOptions;
  static const std::vector<Field<F>> f = {
      field("huber_delta", &F::huber_delta),
      field("lambda_h", &F::lambda_h),
      field("stable_extent_lambda_h", &F::stable_extent_lambda_h),
      field("dense_weight", &F::dense_weight),
      field("dense_sigma_floor_translation", &F::dense_sigma_floor_translation),
      field("dense_sigma_floor_rotation_deg", &F::dense_sigma_floor_rotation_deg),
      field("dense_measured_sigma", &F::dense_measured_sigma),
      field("dense_coarsest_iterations", &F::dense_coarsest_iterations),
      field("dense_iterations", &F::dense_iterations),
      field("dense_previous_start", &F::dense_previous_start),
      field("stable_extent_ratio", &F::stable_extent_ratio),
      field("min_matches", &F::min_matches),
      field("min_spread", &F::min_spread),
      field("require_associated_plane", &F::require_associated_plane),
      field("min_plane_term_jaccard", &F::min_plane_term_jaccard),
      field("prior_sigma_translation", &F::prior_sigma_translation),
      field("prior_sigma_rotation_deg", &F::prior_sigma_rotation_deg),
      field("max_iterations", &F::max_iterations),
      field("function_tolerance", &F::function_tolerance)};
  return f;
}

const std::vector<Field<motion::RigidBodyPriorOptions>>& bodyPriorFields() {
  using F = motion::RigidBodyPriorOptions;
  static const std::vector<Field<F>> f = {field("inlier_chi2", &F::inlier_chi2),
                                          field("confidence", &F::confidence),
                                          field("min_iterations", &F::min_iterations),
                                          field("max_iterations", &F::max_iterations),
                                          field("min_sample_spread", &F::min_sample_spread),
                                          field("min_inliers", &F::min_inliers),
                                          field("refine_rounds", &F::refine_rounds),
                                          field("dense_refinement", &F::dense_refinement),
                                          field("seed", &F::seed)};
  return f;
}

const std::vector<Field<motion::MultimotionOptions>>& multimotionFields() {
  using F = motion::MultimotionOptions;
  static const std::vector<Field<F>> f = {
      field("lambda_1", &F::lambda_1),
      field("lambda_2", &F::lambda_2),
      field("tau", &F::tau),
      field("merge_threshold", &F::merge_threshold),
      field("check_unions", &F::check_unions),
      field("merge_disconnected", &F::merge_disconnected),
      field("merge_disconnected_max_sigma", &F::merge_disconnected_max_sigma),
      field("weak_plane_margin", &F::weak_plane_margin),
      field("history_decay", &F::history_decay),
      field("baseline_frames", &F::baseline_frames),
      field("calibration_frames", &F::calibration_frames),
      field("calibration_quantile", &F::calibration_quantile),
      field("calibration_min_samples", &F::calibration_min_samples),
      field("max_iterations", &F::max_iterations),
      field("b_tolerance", &F::b_tolerance),
      field("min_coupling", &F::min_coupling),
      field("parallel", &F::parallel)};
  return f;
}

const std::vector<Field<OpenCvOdometryOptions>>& opencvFields() {
  using F = OpenCvOdometryOptions;
  static const std::vector<Field<F>> f = {field("min_depth", &F::min_depth),
                                          field("max_depth", &F::max_depth),
                                          field("max_depth_diff", &F::max_depth_diff),
                                          field("max_points_part", &F::max_points_part),
                                          field("max_translation", &F::max_translation),
                                          field("max_rotation_deg", &F::max_rotation_deg)};
  return f;
}

const std::vector<Field<map::MapOptions>>& mapFields() {
  using F = map::MapOptions;
  static const std::vector<Field<F>> f = {
      field("enabled", &F::enabled),
      field("max_depth", &F::max_depth),
      field("radial_sigma", &F::radial_sigma),
      field("min_static_weight", &F::min_static_weight),
      field("fuse_all_pixels", &F::fuse_all_pixels),
      field("align_all_pixels", &F::align_all_pixels),
      field("stable_confidence", &F::stable_confidence),
      field("unstable_frames", &F::unstable_frames),
      field("association_min", &F::association_min),
      field("association_sigmas", &F::association_sigmas),
      field("association_angle_deg", &F::association_angle_deg),
      field("free_space_min", &F::free_space_min),
      field("free_space_sigmas", &F::free_space_sigmas),
      field("free_space_penalty", &F::free_space_penalty),
      field("refine_iterations", &F::refine_iterations),
      field("refine_photometric_scale", &F::refine_photometric_scale),
      field("refine_frame_weight", &F::refine_frame_weight),
      field("keyframe_max_frames", &F::keyframe_max_frames),
      field("keyframe_denoised", &F::keyframe_denoised),
      field("min_model_coverage", &F::min_model_coverage),
      field("max_correction_translation", &F::max_correction_translation),
      field("max_correction_rotation_deg", &F::max_correction_rotation_deg),
      field("static_veto", &F::static_veto),
      field("veto_min_coverage", &F::veto_min_coverage),
      field("veto_min_inliers", &F::veto_min_inliers),
      field("veto_sigmas", &F::veto_sigmas),
      field("veto_confidence", &F::veto_confidence),
      field("dynamic_kb", &F::dynamic_kb),
      field("keyframe_veto_ratio", &F::keyframe_veto_ratio),
      field("dynamic_min_sigmas", &F::dynamic_min_sigmas),
      field("max_splat_pixels", &F::max_splat_pixels)};
  return f;
}

template <typename O>
nlohmann::ordered_json toJsonBy(const O& o, const std::vector<Field<O>>& fields) {
  nlohmann::ordered_json j;
  for (const Field<O>& f : fields) j[f.name] = f.get(o);
  return j;
}

// Applies the keys of `node` (a map) to `o`; `section` names the map in messages ("features",
// "multimotion.plane"); keys in `skip` are handled by the caller.
template <typename O>
void applyBy(O& o, const YAML::Node& node, const std::vector<Field<O>>& fields,
             const std::string& path, const std::string& section,
             const std::vector<std::string>& skip = {}) {
  if (!node.IsMap()) throw core::InputError(path, "'" + section + "' must be a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
    bool found = false;
    for (const Field<O>& f : fields) {
      if (f.name != key) continue;
      found = true;
      try {
        f.set(o, kv.second);
      } catch (const YAML::Exception& e) {
        throw core::InputError(path, "bad value for '" + section + "." + key + "': " + e.what());
      }
    }
    if (!found) {
      std::string valid;
      for (const Field<O>& f : fields) valid += (valid.empty() ? "" : ", ") + f.name;
      for (const std::string& s : skip) valid += ", " + s;
      throw core::InputError(path,
                             "unknown key '" + section + "." + key + "' (valid: " + valid + ")");
    }
  }
}

// A stage that reads its own YAML file (SegmentOptions, TrackOptions): the section is written
// to a temporary file so the stage's own reader, with its checks, does the parsing; its error
// message is re-worded to name the user's file and the section.
template <typename O>
O loadSectionWithOwnReader(const YAML::Node& node, const std::string& path,
                           const std::string& section) {
  if (!node.IsMap()) throw core::InputError(path, "'" + section + "' must be a map");
  char tmpl[] = "/tmp/tessera-config-XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0) throw core::InputError(path, "cannot create a temporary file for '" + section + "'");
  close(fd);
  const std::string tmp = tmpl;
  {
    YAML::Emitter e;
    e << node;
    std::ofstream out(tmp);
    out << e.c_str() << "\n";
  }
  try {
    O o = O::fromYaml(tmp);
    std::remove(tmp.c_str());
    return o;
  } catch (const core::InputError& e) {
    std::remove(tmp.c_str());
    std::string what = e.what();
    if (what.rfind(tmp + ": ", 0) == 0) what = what.substr(tmp.size() + 2);
    throw core::InputError(path, "in '" + section + "': " + what);
  }
}

}  // namespace

void SystemOptions::validate() const {
  segment.validate();
  multimotion.validate();
  track.validate();
  opencv.validate();
  map.validate();
  if (!(min_valid_depth_fraction >= 0.0 && min_valid_depth_fraction < 1.0)) {
    throw core::ParameterError("SystemOptions.min_valid_depth_fraction must be in [0, 1)");
  }
  features.validate();
  if (!(matching.ratio > 0.0 && matching.ratio <= 1.0) || matching.max_hamming < 0) {
    throw core::ParameterError("SystemOptions.matching: ratio in (0, 1], max_hamming >= 0");
  }
  if (!(association.max_normal_angle_deg > 0.0) || !(association.max_plane_distance > 0.0) ||
      association.stride < 1) {
    throw core::ParameterError(
        "SystemOptions.association: angle and distance must be positive, stride >= 1");
  }
}

SystemOptions SystemOptions::fromYaml(const std::string& path) {
  SystemOptions o;
  const YAML::Node root = core::loadYamlMap(path, "SystemOptions");
  if (root.IsNull()) return o;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    try {
      if (key == "variant") {
        o.variant = parseVariant(v.as<std::string>());
      } else if (key == "min_valid_depth_fraction") {
        o.min_valid_depth_fraction = v.as<double>();
      } else if (key == "skip_repeated_frames") {
        o.skip_repeated_frames = v.as<bool>();
      } else if (key == "association_uses_prior") {
        o.association_uses_prior = v.as<bool>();
      } else if (key == "segment") {
        o.segment = loadSectionWithOwnReader<segment::SegmentOptions>(v, path, key);
      } else if (key == "track") {
        o.track = loadSectionWithOwnReader<track::TrackOptions>(v, path, key);
      } else if (key == "features") {
        applyBy(o.features, v, featureFields(), path, key);
      } else if (key == "matching") {
        applyBy(o.matching, v, matchFields(), path, key);
      } else if (key == "association") {
        applyBy(o.association, v, associationFields(), path, key);
      } else if (key == "opencv") {
        applyBy(o.opencv, v, opencvFields(), path, key);
      } else if (key == "map") {
        applyBy(o.map, v, mapFields(), path, key);
      } else if (key == "multimotion") {
        applyBy(o.multimotion, v, multimotionFields(), path, key, {"plane", "prior"});
        if (v["plane"])
          applyBy(o.multimotion.plane, v["plane"], planeMotionFields(), path, "multimotion.plane");
        if (v["prior"])
          applyBy(o.multimotion.prior, v["prior"], bodyPriorFields(), path, "multimotion.prior");
      } else {
        throw core::InputError(
            path, "unknown key '" + key +
                      "' (valid: variant, min_valid_depth_fraction, "
                      "skip_repeated_frames, association_uses_prior, segment, features, matching, "
                      "association, multimotion, track, opencv, map)");
      }
    } catch (const YAML::Exception& e) {
      throw core::InputError(path, "bad value for '" + key + "': " + e.what());
    } catch (const core::ParameterError& e) {
      throw core::InputError(path, e.what());
    }
  }
  core::validateLoaded(path, o);
  return o;
}

SystemOptions SystemOptions::variantAdjusted() const {
  SystemOptions o = *this;
  if (o.variant == Variant::kDenseStatic) o.track.estimate_gamma = false;
  // map.keyframe_max_frames / keyframe_denoised -1: the variant's choice (MapOptions).
  const bool ours = o.variant == Variant::kOurs, ours_prior = o.variant == Variant::kOursPrior;
  if (o.map.keyframe_max_frames < 0) {
    o.map.keyframe_max_frames = ours || ours_prior ? kOursKeyframeFrames : 0;
  }
  if (o.map.keyframe_denoised < 0) o.map.keyframe_denoised = ours_prior ? 1 : 0;
  if (o.variant == Variant::kSfLike) {
    // Above the pixel count of any image up to 4K (scaled by area from VGA, it stays > 1e7 px
    // at VGA): no plane survives, every valid pixel is a super-pixel's.
    o.segment.min_plane_pixels = 1 << 27;
  }
  return o;
}

nlohmann::ordered_json SystemOptions::toJson() const {
  const SystemOptions o = variantAdjusted();
  nlohmann::ordered_json j;
  j["variant"] = variantName(o.variant);
  j["min_valid_depth_fraction"] = o.min_valid_depth_fraction;
  j["skip_repeated_frames"] = o.skip_repeated_frames;
  j["association_uses_prior"] = o.association_uses_prior;
  j["segment"] = o.segment.toJson();
  j["features"] = toJsonBy(o.features, featureFields());
  j["matching"] = toJsonBy(o.matching, matchFields());
  j["association"] = toJsonBy(o.association, associationFields());
  nlohmann::ordered_json mm = toJsonBy(o.multimotion, multimotionFields());
  mm["plane"] = toJsonBy(o.multimotion.plane, planeMotionFields());
  mm["prior"] = toJsonBy(o.multimotion.prior, bodyPriorFields());
  j["multimotion"] = mm;
  j["track"] = o.track.toJson();
  j["opencv"] = toJsonBy(o.opencv, opencvFields());
  j["map"] = toJsonBy(o.map, mapFields());
  return j;
}

}  // namespace tessera::system
