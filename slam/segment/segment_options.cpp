#include "slam/segment/segment_options.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "slam/core/error.h"
#include "slam/core/yaml_options.h"

namespace tessera::segment {

namespace {

constexpr int kReferenceWidth = 640;
constexpr int kReferenceHeight = 480;

int scaleLength(int value_at_vga, int width, int minimum) {
  const double s = static_cast<double>(width) / kReferenceWidth;
  return std::max(minimum, static_cast<int>(std::lround(value_at_vga * s)));
}

void requirePositive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw core::ParameterError(std::string("SegmentOptions.") + name +
                               " must be positive and finite");
  }
}

void requireNonNegative(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0) {
    throw core::ParameterError(std::string("SegmentOptions.") + name +
                               " must be non-negative and finite");
  }
}

void requireFraction(double v, const char* name) {
  if (!(v >= 0.0 && v <= 1.0)) {
    throw core::ParameterError(std::string("SegmentOptions.") + name + " must be in [0, 1]");
  }
}

void requireAngle(double deg, const char* name) {
  if (!std::isfinite(deg) || deg <= 0.0 || deg > 180.0) {
    throw core::ParameterError(std::string("SegmentOptions.") + name +
                               " must be an angle in (0, 180] degrees");
  }
}

// Field name -> (YAML setter, JSON getter), shared by fromYaml and toJson (one place lists
// every field, so none is readable but unrecorded or the other way round).
struct Field {
  std::function<void(SegmentOptions&, const YAML::Node&)> set;
  std::function<nlohmann::ordered_json(const SegmentOptions&)> get;
  void operator()(SegmentOptions& o, const YAML::Node& n) const { set(o, n); }
};

template <typename T>
Field field(T SegmentOptions::*member) {
  return {[member](SegmentOptions& o, const YAML::Node& n) { o.*member = n.as<T>(); },
          [member](const SegmentOptions& o) { return nlohmann::ordered_json(o.*member); }};
}

const std::map<std::string, Field>& setters() {
  static const std::map<std::string, Field> m = {
      {"block_size", field(&SegmentOptions::block_size)},
      {"block_max_invalid_fraction", field(&SegmentOptions::block_max_invalid_fraction)},
      {"discontinuity_alpha", field(&SegmentOptions::discontinuity_alpha)},
      {"discontinuity_beta", field(&SegmentOptions::discontinuity_beta)},
      {"mse_sigma", field(&SegmentOptions::mse_sigma)},
      {"mse_eps_init", field(&SegmentOptions::mse_eps_init)},
      {"mse_eps_merge", field(&SegmentOptions::mse_eps_merge)},
      {"init_angle_near_deg", field(&SegmentOptions::init_angle_near_deg)},
      {"init_angle_far_deg", field(&SegmentOptions::init_angle_far_deg)},
      {"init_depth_near", field(&SegmentOptions::init_depth_near)},
      {"init_depth_far", field(&SegmentOptions::init_depth_far)},
      {"merge_max_angle_deg", field(&SegmentOptions::merge_max_angle_deg)},
      {"merge_angle_min_conditioning", field(&SegmentOptions::merge_angle_min_conditioning)},
      {"flat_max_curvature", field(&SegmentOptions::flat_max_curvature)},
      {"flat_min_bulge", field(&SegmentOptions::flat_min_bulge)},
      {"flat_sample_step", field(&SegmentOptions::flat_sample_step)},
      {"join_occluded_planes", field(&SegmentOptions::join_occluded_planes)},
      {"join_max_behind_share", field(&SegmentOptions::join_max_behind_share)},
      {"join_refuse_ambiguous", field(&SegmentOptions::join_refuse_ambiguous)},
      {"merge_excess_rms", field(&SegmentOptions::merge_excess_rms)},
      {"merge_excess_rms_rel", field(&SegmentOptions::merge_excess_rms_rel)},
      {"merge_max_curvature", field(&SegmentOptions::merge_max_curvature)},
      {"merge_excess_min_pixels", field(&SegmentOptions::merge_excess_min_pixels)},
      {"merge_excess_noise_k", field(&SegmentOptions::merge_excess_noise_k)},
      {"min_plane_pixels", field(&SegmentOptions::min_plane_pixels)},
      {"refine_sigma", field(&SegmentOptions::refine_sigma)},
      {"refine_eps", field(&SegmentOptions::refine_eps)},
      {"refine_max_angle_deg", field(&SegmentOptions::refine_max_angle_deg)},
      {"refine_crease_min_angle_deg", field(&SegmentOptions::refine_crease_min_angle_deg)},
      {"refine_crease_sweep", field(&SegmentOptions::refine_crease_sweep)},
      {"plane_fragment_max_pixels", field(&SegmentOptions::plane_fragment_max_pixels)},
      {"refine_tangent_px_per_m", field(&SegmentOptions::refine_tangent_px_per_m)},
      {"superpixel_size", field(&SegmentOptions::superpixel_size)},
      {"superpixel_downsample", field(&SegmentOptions::superpixel_downsample)},
      {"superpixel_iterations", field(&SegmentOptions::superpixel_iterations)},
      {"superpixel_color_scale", field(&SegmentOptions::superpixel_color_scale)},
      {"superpixel_depth_scale", field(&SegmentOptions::superpixel_depth_scale)},
      {"superpixel_min_fraction", field(&SegmentOptions::superpixel_min_fraction)},
      {"plane_graph_max_pixel_gap", field(&SegmentOptions::plane_graph_max_pixel_gap)},
      {"plane_graph_gap_abs", field(&SegmentOptions::plane_graph_gap_abs)},
      {"plane_graph_gap_rel", field(&SegmentOptions::plane_graph_gap_rel)},
      {"plane_graph_min_border", field(&SegmentOptions::plane_graph_min_border)},
      {"parallel", field(&SegmentOptions::parallel)},
  };
  return m;
}

}  // namespace

void SegmentOptions::validate() const {
  if (block_size < 2) throw core::ParameterError("SegmentOptions.block_size must be >= 2");
  if (flat_sample_step < 1) {
    throw core::ParameterError("SegmentOptions.flat_sample_step must be >= 1");
  }
  if (!(block_max_invalid_fraction >= 0.0 && block_max_invalid_fraction < 1.0)) {
    throw core::ParameterError("SegmentOptions.block_max_invalid_fraction must be in [0, 1)");
  }
  requireNonNegative(discontinuity_alpha, "discontinuity_alpha");
  requireNonNegative(discontinuity_beta, "discontinuity_beta");
  requireNonNegative(mse_sigma, "mse_sigma");
  requirePositive(mse_eps_init, "mse_eps_init");
  requirePositive(mse_eps_merge, "mse_eps_merge");
  requireAngle(init_angle_near_deg, "init_angle_near_deg");
  requireAngle(init_angle_far_deg, "init_angle_far_deg");
  requirePositive(init_depth_near, "init_depth_near");
  requirePositive(init_depth_far, "init_depth_far");
  if (init_depth_far <= init_depth_near) {
    throw core::ParameterError("SegmentOptions.init_depth_far must exceed init_depth_near");
  }
  requireAngle(merge_max_angle_deg, "merge_max_angle_deg");
  requireNonNegative(merge_angle_min_conditioning, "merge_angle_min_conditioning");
  requireNonNegative(flat_max_curvature, "flat_max_curvature");
  requireNonNegative(flat_min_bulge, "flat_min_bulge");
  requireFraction(join_max_behind_share, "join_max_behind_share");
  requireNonNegative(merge_excess_rms, "merge_excess_rms");
  requireNonNegative(merge_excess_rms_rel, "merge_excess_rms_rel");
  requireNonNegative(merge_max_curvature, "merge_max_curvature");
  if (merge_excess_min_pixels < 0) {
    throw core::ParameterError("SegmentOptions.merge_excess_min_pixels must be >= 0");
  }
  if (!std::isfinite(merge_excess_noise_k)) {
    throw core::ParameterError("SegmentOptions.merge_excess_noise_k must be finite");
  }
  if (min_plane_pixels < 1)
    throw core::ParameterError("SegmentOptions.min_plane_pixels must be >= 1");
  requireNonNegative(refine_sigma, "refine_sigma");
  requirePositive(refine_eps, "refine_eps");
  requireAngle(refine_max_angle_deg, "refine_max_angle_deg");
  if (!std::isfinite(refine_crease_min_angle_deg) || refine_crease_min_angle_deg < 0.0 ||
      refine_crease_min_angle_deg >= 90.0) {
    throw core::ParameterError(
        "SegmentOptions.refine_crease_min_angle_deg must be in [0, 90) degrees (0 = off)");
  }
  if (plane_fragment_max_pixels < 0) {
    throw core::ParameterError("SegmentOptions.plane_fragment_max_pixels must be >= 0");
  }
  requirePositive(refine_tangent_px_per_m, "refine_tangent_px_per_m");
  if (superpixel_size < 2)
    throw core::ParameterError("SegmentOptions.superpixel_size must be >= 2");
  if (superpixel_downsample < 1 || superpixel_downsample > superpixel_size / 2) {
    throw core::ParameterError(
        "SegmentOptions.superpixel_downsample must be in [1, superpixel_size / 2]");
  }
  if (superpixel_iterations < 1) {
    throw core::ParameterError("SegmentOptions.superpixel_iterations must be >= 1");
  }
  requirePositive(superpixel_color_scale, "superpixel_color_scale");
  requirePositive(superpixel_depth_scale, "superpixel_depth_scale");
  requireFraction(superpixel_min_fraction, "superpixel_min_fraction");
  if (plane_graph_max_pixel_gap < 1) {
    throw core::ParameterError("SegmentOptions.plane_graph_max_pixel_gap must be >= 1");
  }
  requireNonNegative(plane_graph_gap_abs, "plane_graph_gap_abs");
  requireNonNegative(plane_graph_gap_rel, "plane_graph_gap_rel");
  if (plane_graph_min_border < 1) {
    throw core::ParameterError("SegmentOptions.plane_graph_min_border must be >= 1");
  }
}

nlohmann::ordered_json SegmentOptions::toJson() const {
  nlohmann::ordered_json j;
  for (const auto& [name, f] : setters()) j[name] = f.get(*this);
  return j;
}

SegmentOptions SegmentOptions::fromYaml(const std::string& path) {
  SegmentOptions o;
  core::applyYamlFields(path, core::loadYamlMap(path, "SegmentOptions"), setters(),
                        "SegmentOptions", o);
  core::validateLoaded(path, o);
  return o;
}

int SegmentOptions::blockSizeFor(int width) const { return scaleLength(block_size, width, 2); }

int SegmentOptions::minPlanePixelsFor(int width, int height) const {
  const double s = static_cast<double>(width) * height / (kReferenceWidth * kReferenceHeight);
  return std::max(1, static_cast<int>(std::lround(min_plane_pixels * s)));
}

int SegmentOptions::planeFragmentMaxPixelsFor(int width, int height) const {
  const double s = static_cast<double>(width) * height / (kReferenceWidth * kReferenceHeight);
  return static_cast<int>(std::lround(plane_fragment_max_pixels * s));
}

double SegmentOptions::refineTangentPxPerMetreFor(int width) const {
  return refine_tangent_px_per_m * width / kReferenceWidth;
}

int SegmentOptions::superpixelSizeFor(int width) const {
  return scaleLength(superpixel_size, width, 2);
}

int SegmentOptions::flatSampleStepFor(int width) const {
  return scaleLength(flat_sample_step, width, 1);
}

int SegmentOptions::planeGraphGapFor(int width) const {
  return scaleLength(plane_graph_max_pixel_gap, width, 1);
}

}  // namespace tessera::segment
