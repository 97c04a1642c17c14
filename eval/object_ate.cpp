#include "eval/object_ate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "slam/core/error.h"

namespace tessera::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Visible ids per frame, looked up by the nearest stamp within max_difference.
class VisibilityLookup {
 public:
  explicit VisibilityLookup(const std::vector<FrameVisibility>& v) : frames_(v) {
    std::sort(frames_.begin(), frames_.end(),
              [](const FrameVisibility& a, const FrameVisibility& b) { return a.stamp < b.stamp; });
    // binary_search below needs ascending ids; callers may pass them in any order.
    for (FrameVisibility& f : frames_) std::sort(f.ids.begin(), f.ids.end());
  }
  bool visible(double t, int id, double max_difference) const {
    if (frames_.empty()) return true;
    auto it = std::lower_bound(frames_.begin(), frames_.end(), t,
                               [](const FrameVisibility& f, double s) { return f.stamp < s; });
    const FrameVisibility* best = nullptr;
    if (it != frames_.end()) best = &*it;
    if (it != frames_.begin() && (!best || t - (it - 1)->stamp <= best->stamp - t)) {
      best = &*(it - 1);
    }
    if (!best || std::abs(best->stamp - t) > max_difference) return false;
    return std::binary_search(best->ids.begin(), best->ids.end(), id);
  }

 private:
  std::vector<FrameVisibility> frames_;
};

bool moved(const core::SE3& a, const core::SE3& b, const ObjectAteOptions& opt) {
  const double dt = (b.translation() - a.translation()).norm();
  const double dr = core::rotationAngle(a.rotation().transpose() * b.rotation()) * kRadToDeg;
  return dt > opt.moving_translation || dr > opt.moving_rotation_deg;
}

ObjectAtePart evaluatePart(const core::Trajectory& part, const ObjectAteInput& in,
                           const core::Trajectory& gt_object, const ObjectAteOptions& opt) {
  ObjectAtePart out;
  out.first_stamp = part.front().stamp;
  out.last_stamp = part.back().stamp;
  out.poses = part.size();
  // Reference frame: the first pose of the part at which all four poses of the anchor exist.
  std::optional<std::size_t> ref, ec, gc, go;
  for (std::size_t k = 0; k < part.size() && !ref; ++k) {
    const double t = part[k].stamp;
    ec = in.est_camera.closestIndexWithin(t, opt.max_difference);
    gc = in.gt_camera.closestIndexWithin(t, opt.max_difference);
    go = gt_object.closestIndexWithin(t, opt.max_difference);
    if (ec && gc && go) ref = k;
  }
  if (!ref) {
    out.note =
        "no frame of the part has an estimated camera pose and ground-truth camera and "
        "object poses within " +
        std::to_string(opt.max_difference) + " s";
    return out;
  }
  out.reference_stamp = part[*ref].stamp;
  const core::SE3& est_cam = in.est_camera[*ec].pose;
  const core::SE3& gt_cam = in.gt_camera[*gc].pose;
  out.anchor = coFusionAnchor(part[*ref].pose, est_cam, gt_cam, gt_object[*go].pose);
  core::Trajectory converted = part.transformed(core::SE3(), out.anchor);

  const std::size_t pairs =
      associateTum(gt_object.stamps(), converted.stamps(), 0.0, opt.max_difference).size();
  if (pairs == 0) {
    out.note = "no estimated pose associates with a ground-truth object pose";
    return out;
  }
  AteOptions ate;
  ate.mode = Mode::kTum;
  ate.max_difference = opt.max_difference;
  if (opt.align == AlignMode::kNone) {
    ate.align = AlignMode::kNone;
    out.alignment = "none";
  } else if (pairs >= opt.min_alignment_poses) {
    ate.align = AlignMode::kSE3;
    out.alignment = "se3";
  } else {
    // Too few pairs to fit a rotation; trust the estimated camera at f to relate the two worlds.
    converted = converted.transformed(gt_cam * est_cam.inverse());
    ate.align = AlignMode::kNone;
    out.alignment = "camera";
  }
  out.ate = computeAte(gt_object, converted, ate);
  out.evaluated = true;
  return out;
}

}  // namespace

core::SE3 coFusionAnchor(const core::SE3& est_object, const core::SE3& est_camera,
                         const core::SE3& gt_camera, const core::SE3& gt_object) {
  return est_object.inverse() * est_camera * gt_camera.inverse() * gt_object;
}

std::vector<core::Trajectory> splitTrackedParts(const core::Trajectory& object,
                                                const core::Trajectory& frames,
                                                double same_frame_tolerance) {
  std::vector<core::Trajectory> parts;
  if (object.empty()) return parts;
  const std::vector<double> stamps = frames.stamps();
  parts.emplace_back();
  parts.back().push_back(object.front());
  for (std::size_t k = 1; k < object.size(); ++k) {
    const double a = object[k - 1].stamp + same_frame_tolerance;
    const double b = object[k].stamp - same_frame_tolerance;
    const auto it = std::upper_bound(stamps.begin(), stamps.end(), a);
    if (it != stamps.end() && *it < b) parts.emplace_back();
    parts.back().push_back(object[k]);
  }
  return parts;
}

ObjectAteResult computeObjectAte(const ObjectAteInput& in, const ObjectAteOptions& opt) {
  if (opt.align == AlignMode::kSim3) {
    throw core::ParameterError("object ATE: sim3 alignment is not supported (use se3 or none)");
  }
  if (in.est_camera.empty()) {
    throw core::ParameterError("object ATE: the estimated camera trajectory is empty");
  }
  if (!(opt.max_difference > 0.0) || !(opt.same_frame_tolerance >= 0.0)) {
    throw core::ParameterError(
        "object ATE: max_difference must be > 0 and "
        "same_frame_tolerance >= 0");
  }
  for (const auto& [est_id, gt_id] : in.est_to_gt) {
    if (!in.est_objects.count(est_id)) {
      throw core::ParameterError("object ATE: estimated object " + std::to_string(est_id) +
                                 " is matched but has no trajectory");
    }
    if (!in.gt_objects.count(gt_id)) {
      throw core::ParameterError("object ATE: ground-truth object " + std::to_string(gt_id) +
                                 " is matched (to estimate " + std::to_string(est_id) +
                                 ") but has no trajectory");
    }
  }
  const VisibilityLookup visibility(in.visibility);
  ObjectAteResult result;
  std::set<int> matched_gt;
  for (const auto& [est_id, gt_id] : in.est_to_gt) {
    matched_gt.insert(gt_id);
    const core::Trajectory& est = in.est_objects.at(est_id);
    const core::Trajectory& gt = in.gt_objects.at(gt_id);
    ObjectAteEntry e;
    e.est_id = est_id;
    e.gt_id = gt_id;
    double max_rmse = -1.0;
    for (const core::Trajectory& part :
         splitTrackedParts(est, in.est_camera, opt.same_frame_tolerance)) {
      e.parts.push_back(evaluatePart(part, in, gt, opt));
      if (e.parts.back().evaluated) {
        ++e.evaluated_parts;
        max_rmse = std::max(max_rmse, e.parts.back().ate.stats.rmse);
      }
    }
    e.max_rmse = e.evaluated_parts == 0 ? kNaN : max_rmse;

    // Tracked fraction over the estimate's frames; the first frame has no previous pose, so it
    // can never count as moving.
    std::optional<std::size_t> prev_gt;
    for (std::size_t k = 0; k < in.est_camera.size(); ++k) {
      const double t = in.est_camera[k].stamp;
      const std::optional<std::size_t> cur_gt = gt.closestIndexWithin(t, opt.max_difference);
      const bool moving = prev_gt && cur_gt && moved(gt[*prev_gt].pose, gt[*cur_gt].pose, opt);
      prev_gt = cur_gt;
      if (!moving || !visibility.visible(t, gt_id, opt.max_difference)) continue;
      ++e.visible_moving_frames;
      if (est.closestIndexWithin(t, opt.same_frame_tolerance)) ++e.tracked_frames;
    }
    e.tracked_fraction =
        e.visible_moving_frames == 0
            ? kNaN
            : static_cast<double>(e.tracked_frames) / static_cast<double>(e.visible_moving_frames);
    result.objects.push_back(std::move(e));
  }
  std::sort(result.objects.begin(), result.objects.end(),
            [](const ObjectAteEntry& a, const ObjectAteEntry& b) {
              return a.gt_id != b.gt_id ? a.gt_id < b.gt_id : a.est_id < b.est_id;
            });
  for (const auto& [gt_id, traj] : in.gt_objects) {
    if (!matched_gt.count(gt_id)) result.unmatched_gt.push_back(gt_id);
  }
  return result;
}

}  // namespace tessera::eval
