#include "datasets/synth/scene_json.h"
#include "datasets/synth/sequence_writer.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "datasets/synth/generator.h"

namespace tessera::synth {

namespace {

using Json = nlohmann::ordered_json;

Json vec(const core::Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }
Json timeOrNull(double t) { return std::isfinite(t) ? Json(t) : Json(nullptr); }
double round6(double x) { return std::round(x * 1e6) / 1e6; }

Json sensorJson(const SensorOptions& o) {
  return Json{{"axial_noise", o.axial_noise},
              {"axial_a", o.axial_a},
              {"axial_b", o.axial_b},
              {"axial_z0", o.axial_z0},
              {"lateral_noise", o.lateral_noise},
              {"lateral_sigma_px", o.lateral_sigma_px},
              {"quantisation", o.quantisation},
              {"baseline_m", o.baseline_m},
              {"subpixel_steps", o.subpixel_steps},
              {"range_limits", o.range_limits},
              {"min_depth", o.min_depth},
              {"max_depth", o.max_depth},
              {"grazing_dropout", o.grazing_dropout},
              {"grazing_start_deg", o.grazing_start_deg},
              {"grazing_full_deg", o.grazing_full_deg},
              {"shadows", o.shadows},
              {"edge_jump_rel", o.edge_jump_rel},
              {"colour_noise", o.colour_noise},
              {"colour_sigma", o.colour_sigma},
              {"exposure_drift", o.exposure_drift},
              {"exposure_step", o.exposure_step},
              {"exposure_range", o.exposure_range}};
}

}  // namespace

std::string formatSceneJson(const SceneJsonInputs& in) {
  const SceneModel& m = *in.model;
  const Scene& s = m.scene();
  const core::Intrinsics& K = m.intrinsics();
  Json j;
  j["format"] = "tessera-synth-1";
  j["name"] = s.name;
  j["description"] = s.description;
  j["generator"] = Json{{"program", "tessera synth"},
                        {"seed", s.seed},
                        {"frames", in.frames},
                        {"fps", s.fps},
                        {"duration", s.duration},
                        {"width", s.width},
                        {"height", s.height},
                        {"stamp_epoch", kStampEpoch},
                        {"depth_scale", kDepthScale},
                        {"png_compression", in.png_compression},
                        {"sensor_enabled", s.sensor_enabled},
                        {"sensor", sensorJson(s.sensor)},
                        {"prior_drift", s.prior_drift},
                        {"prior_file", "prior/" + priorFileName(s.prior_drift)},
                        {"renderer", in.renderer}};
  j["intrinsics"] = Json{{"fx", K.fx}, {"fy", K.fy},       {"cx", K.cx},
                         {"cy", K.cy}, {"width", K.width}, {"height", K.height}};
  Json instances = Json::array();
  instances.push_back(Json{{"id", 0}, {"name", "background"}, {"kind", "static"}});
  for (const InstanceInfo& i : m.instances()) {
    Json e{{"id", i.id},
           {"name", i.name},
           {"kind", i.kind},
           {"size", vec(i.size)},
           {"t_begin", timeOrNull(i.t_begin)},
           {"t_end", timeOrNull(i.t_end)}};
    if (i.kind == "planar_rigid") e["trajectory"] = "objects/" + std::to_string(i.id) + ".txt";
    if (i.kind == "person") {
      e["posture"] = i.posture;
      e["pushes"] = i.pushes;
    }
    instances.push_back(e);
  }
  j["instances"] = instances;
  Json surfaces = Json::array();
  for (const SurfaceInfo& f : m.surfaces()) {
    surfaces.push_back(Json{{"id", f.id},
                            {"instance_id", f.instance_id},
                            {"owner", f.owner},
                            {"face", f.face},
                            {"frame", f.object_frame ? "object" : "world"},
                            {"n", vec(f.normal)},
                            {"d", f.d}});
  }
  j["surfaces_convention"] =
      "n . x + d = 0, n unit and pointing to the side the face is seen from; frame world: x in "
      "world coordinates; frame object: x in the moving object's frame (objects/<instance_id>.txt)";
  j["surfaces"] = surfaces;
  const GenerationResult& r = *in.result;
  Json per_frame = Json::array();
  for (const double d : r.dynamic_share) per_frame.push_back(round6(d));
  j["dynamic_share"] = Json{{"definition",
                             "pixels with valid depth whose mask id is not 0, over pixels with "
                             "valid depth, per frame"},
                            {"mean", round6(r.dynamic_share_mean)},
                            {"max", round6(r.dynamic_share_max)},
                            {"per_frame", per_frame}};
  Json gains = Json::array();
  for (const double g : r.exposure_gain) gains.push_back(round6(g));
  j["exposure_gain"] = Json{{"definition",
                             "sensor-model exposure gain multiplying the colour image, per frame "
                             "(1 = none)"},
                            {"per_frame", gains}};
  return j.dump(1) + "\n";
}

}  // namespace tessera::synth
