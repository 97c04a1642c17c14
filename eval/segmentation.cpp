#include "eval/segmentation.h"

#include <limits>

#include "eval/hungarian.h"
#include "eval/label_image.h"
#include "slam/core/error.h"

namespace tessera::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string sizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

const std::string& sourceOr(const std::string& source, const std::string& name) {
  return source.empty() ? name : source;
}

void checkLabels(const cv::Mat& m, const std::string& where, const std::string& kind) {
  if (m.empty()) throw core::InputError(where, kind + " is empty");
  if (m.type() != CV_16UC1) {
    throw core::InputError(where, kind + " must be a single-channel 16-bit image (" +
                                      (m.depth() == CV_8U ? "got 8-bit" : "got another type") +
                                      "; docs/labels.md)");
  }
}

}  // namespace

double FrameIou::iou() const {
  return union_count == 0 ? kNaN
                          : static_cast<double>(intersection) / static_cast<double>(union_count);
}

std::map<int, int> SegmentationResult::hungarianEstimateToGt() const {
  std::map<int, int> m;
  for (const ObjectMatch& o : hungarian) {
    if (o.pred_id >= 0) m[o.pred_id] = o.gt_id;
  }
  return m;
}

SegmentationAccumulator::SegmentationAccumulator(const SegmentationOptions& opt)
    : opt_(opt), pred_area_(65536, 0), gt_area_(65536, 0) {}

void SegmentationAccumulator::add(const SegmentationFrame& frame) {
  const std::string& pred_where = sourceOr(frame.pred_source, frame.name);
  const std::string& gt_where = sourceOr(frame.gt_source, frame.name);
  checkLabels(frame.pred, pred_where, "predicted label image");
  checkLabels(frame.gt, gt_where, "ground-truth mask");
  if (frame.pred.size() != frame.gt.size()) {
    throw core::InputError(pred_where, "size " + sizeText(frame.pred) +
                                           " differs from the ground-truth mask " + gt_where +
                                           " (" + sizeText(frame.gt) + ")");
  }
  const bool use_valid = !opt_.all_pixels && !frame.valid.empty();
  if (use_valid) {
    const std::string& valid_where = sourceOr(frame.valid_source, frame.name);
    if (frame.valid.type() != CV_8UC1 && frame.valid.type() != CV_16UC1) {
      throw core::InputError(valid_where, "valid-depth image must be single-channel 8- or 16-bit");
    }
    if (frame.valid.size() != frame.gt.size()) {
      throw core::InputError(valid_where, "size " + sizeText(frame.valid) +
                                              " differs from the ground-truth mask " + gt_where +
                                              " (" + sizeText(frame.gt) + ")");
    }
  }
  const bool valid16 = use_valid && frame.valid.type() == CV_16UC1;
  std::vector<char> resting;
  if (!frame.resting_ids.empty()) {
    resting.assign(65536, 0);
    for (int id : frame.resting_ids) {
      if (id > 0 && id < 65536) resting[static_cast<std::size_t>(id)] = 1;
    }
  }

  FrameIou f;
  f.name = frame.name;
  // Label images are piecewise constant, so consecutive pixels mostly hit the same (pred, gt)
  // pair: counting runs keeps the hash map out of the inner loop.
  std::uint32_t run_key = 0;
  std::uint64_t run_length = 0;
  for (int r = 0; r < frame.gt.rows; ++r) {
    const std::uint16_t* pred = frame.pred.ptr<std::uint16_t>(r);
    const std::uint16_t* gt = frame.gt.ptr<std::uint16_t>(r);
    const std::uint8_t* valid8 = use_valid && !valid16 ? frame.valid.ptr<std::uint8_t>(r) : nullptr;
    const std::uint16_t* valid_16 = valid16 ? frame.valid.ptr<std::uint16_t>(r) : nullptr;
    for (int c = 0; c < frame.gt.cols; ++c) {
      const std::uint16_t p = pred[c];
      const std::uint16_t g = gt[c];
      bool counted = true;
      if (valid8) {
        counted = valid8[c] != 0;
      } else if (valid_16) {
        counted = valid_16[c] != 0;
      } else if (!opt_.all_pixels) {
        counted = p != kLabelUnknown;
      }
      if (!counted) continue;
      ++f.pixels;
      const bool pred_dynamic = isDynamicPrediction(p);
      const bool gt_dynamic = g != 0 && (resting.empty() || !resting[g]);
      f.intersection += (pred_dynamic && gt_dynamic) ? 1 : 0;
      f.union_count += (pred_dynamic || gt_dynamic) ? 1 : 0;
      ++pred_area_[p];
      ++gt_area_[g];
      if (pred_dynamic && gt_dynamic) {
        const std::uint32_t key = (static_cast<std::uint32_t>(p) << 16) | g;
        if (run_length > 0 && key != run_key) {
          overlap_[run_key] += run_length;
          run_length = 0;
        }
        run_key = key;
        ++run_length;
      }
    }
  }
  if (run_length > 0) overlap_[run_key] += run_length;
  per_frame_.push_back(std::move(f));
}

SegmentationResult SegmentationAccumulator::result() const {
  if (per_frame_.empty()) {
    throw core::ComputeError("segmentation IoU: no frames (no prediction matched a mask)");
  }
  SegmentationResult r;
  r.frames = per_frame_.size();
  r.per_frame = per_frame_;
  double iou_sum = 0.0;
  for (const FrameIou& f : per_frame_) {
    r.counted_pixels += f.pixels;
    r.dynamic_intersection += f.intersection;
    r.dynamic_union += f.union_count;
    if (f.union_count > 0) {
      iou_sum += f.iou();
      ++r.frames_with_union;
    }
  }
  r.dynamic_iou_pooled = r.dynamic_union == 0 ? kNaN
                                              : static_cast<double>(r.dynamic_intersection) /
                                                    static_cast<double>(r.dynamic_union);
  r.dynamic_iou_mean =
      r.frames_with_union == 0 ? kNaN : iou_sum / static_cast<double>(r.frames_with_union);

  std::vector<int> pred_index(65536, -1), gt_index(65536, -1);
  for (int v = 1; v < 65536; ++v) {
    if (isDynamicPrediction(static_cast<std::uint16_t>(v)) && pred_area_[v] > 0) {
      pred_index[v] = static_cast<int>(r.pred_ids.size());
      r.pred_ids.push_back(v);
    }
    if (gt_area_[v] > 0) {
      gt_index[v] = static_cast<int>(r.gt_ids.size());
      r.gt_ids.push_back(v);
    }
  }
  const int np = static_cast<int>(r.pred_ids.size());
  const int ng = static_cast<int>(r.gt_ids.size());
  r.iou = Eigen::MatrixXd::Zero(np, ng);
  for (const auto& [key, inter] : overlap_) {
    const int p = static_cast<int>(key >> 16);
    const int g = static_cast<int>(key & 0xffffu);
    const double uni = static_cast<double>(pred_area_[p] + gt_area_[g] - inter);
    r.iou(pred_index[p], gt_index[g]) = static_cast<double>(inter) / uni;
  }

  // Co-Fusion's greedy rule: every estimate takes its best object, collisions allowed.
  r.greedy.resize(ng);
  for (int g = 0; g < ng; ++g) r.greedy[g].gt_id = r.gt_ids[g];
  for (int p = 0; p < np; ++p) {
    EstimateChoice choice;
    choice.pred_id = r.pred_ids[p];
    for (int g = 0; g < ng; ++g) {
      if (r.iou(p, g) > choice.iou) {
        choice.iou = r.iou(p, g);
        choice.gt_id = r.gt_ids[g];
      }
    }
    if (choice.gt_id >= 0) {
      ObjectMatch& m = r.greedy[gt_index[choice.gt_id]];
      if (choice.iou > m.iou) {
        m.pred_id = choice.pred_id;
        m.iou = choice.iou;
      }
    }
    r.greedy_per_estimate.push_back(choice);
  }

  const Assignment a = maxWeightAssignment(r.iou);
  r.hungarian.resize(ng);
  for (int g = 0; g < ng; ++g) {
    ObjectMatch& m = r.hungarian[g];
    m.gt_id = r.gt_ids[g];
    const int p = a.col_to_row[g];
    // A zero-IoU pair only fills the assignment; it does not make the object found.
    if (p >= 0 && r.iou(p, g) > 0.0) {
      m.pred_id = r.pred_ids[p];
      m.iou = r.iou(p, g);
    }
  }

  double hungarian_sum = 0.0, greedy_sum = 0.0;
  for (int g = 0; g < ng; ++g) {
    hungarian_sum += r.hungarian[g].iou;
    greedy_sum += r.greedy[g].iou;
  }
  r.hungarian_mean_iou = ng == 0 ? kNaN : hungarian_sum / ng;
  r.greedy_mean_iou = ng == 0 ? kNaN : greedy_sum / ng;
  return r;
}

SegmentationResult computeSegmentation(const std::vector<SegmentationFrame>& frames,
                                       const SegmentationOptions& opt) {
  SegmentationAccumulator acc(opt);
  for (const SegmentationFrame& f : frames) acc.add(f);
  return acc.result();
}

}  // namespace tessera::eval
