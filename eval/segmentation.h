#pragma once
// Segmentation IoU of predicted label images against ground-truth masks (docs/EVALUATION.md,
// "Segmentation IoU"; value conventions in docs/labels.md): the binary static/dynamic IoU and
// the per-object IoU after matching predicted ids to ground-truth ids.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <unordered_map>
#include <vector>

namespace tessera::eval {

struct SegmentationOptions {
  /// Count every pixel. false (default): count the pixels with valid depth when the frame has a
  /// valid-depth mask (the paper's N counts valid-depth pixels), else the pixels whose
  /// prediction is not 65535 ("no valid depth / not labelled"), so that a method is not charged
  /// for pixels it could not see. true: every pixel, and 65535 counts as a static prediction.
  bool all_pixels = false;
};

/// One frame: images of the same size. Only the CV_16UC1 label images are required.
struct SegmentationFrame {
  std::string name;         ///< frame name for per-frame output (the stamp as in the file name)
  cv::Mat pred;             ///< CV_16UC1 prediction (0 static, 1..65534 dynamic, 65535 unknown)
  cv::Mat gt;               ///< CV_16UC1 ground truth (0 static, k > 0 instance k)
  cv::Mat valid;            ///< optional CV_8UC1 or CV_16UC1 (raw depth): nonzero = valid depth
  /// GT ids counted as static by the binary static/dynamic IoU in this frame (objects standing
  /// still, eval/object_motion.h); the per-object IoU ignores it. Empty: every id != 0 dynamic.
  std::vector<int> resting_ids;
  std::string pred_source;  ///< file names for error messages (name is used when empty)
  std::string gt_source;
  std::string valid_source;
};

/// Intersection and union of the binary label "dynamic" in one frame.
struct FrameIou {
  std::string name;
  std::uint64_t pixels = 0;        ///< pixels counted in this frame
  std::uint64_t intersection = 0;  ///< dynamic in both
  std::uint64_t union_count = 0;   ///< dynamic in either
  double iou() const;              ///< NaN when union_count == 0
};

/// The matched prediction of one ground-truth object (pred_id -1: none).
struct ObjectMatch {
  int gt_id = 0;
  int pred_id = -1;
  double iou = 0.0;  ///< pooled IoU of the pair, 0 when unmatched
};

/// Co-Fusion's greedy rule, per estimate: the ground-truth id of largest IoU (gt_id -1: none).
struct EstimateChoice {
  int pred_id = 0;
  int gt_id = -1;
  double iou = 0.0;
};

struct SegmentationResult {
  std::size_t frames = 0;
  std::uint64_t counted_pixels = 0;
  /// Binary IoU of the label "dynamic" (any nonzero GT id; prediction 1..65534).
  std::uint64_t dynamic_intersection = 0;
  std::uint64_t dynamic_union = 0;
  double dynamic_iou_pooled = 0.0;  ///< sum I / sum U over frames; NaN when sum U == 0
  double dynamic_iou_mean = 0.0;    ///< mean of per-frame IoU over frames with U > 0; NaN if none
  std::size_t frames_with_union = 0;
  std::vector<FrameIou> per_frame;  ///< in the order the frames were added

  /// Ids present on counted pixels, ascending; iou(p, g) is the pooled IoU of pred_ids[p] and
  /// gt_ids[g]: sum_f I / sum_f U, with U = area(pred) + area(gt) - I over all counted pixels.
  std::vector<int> pred_ids;
  std::vector<int> gt_ids;
  Eigen::MatrixXd iou;
  /// One entry per gt_ids element (same order). Hungarian: one-to-one assignment maximising the
  /// total IoU; pairs of IoU 0 are not matches. Greedy: among the estimates whose argmax is this
  /// object, the one of largest IoU (ties: lower pred id).
  std::vector<ObjectMatch> hungarian;
  std::vector<ObjectMatch> greedy;
  /// Mean IoU over gt_ids, an unmatched object counting 0 (a missed object is an error); NaN
  /// without ground-truth objects.
  double hungarian_mean_iou = 0.0;
  double greedy_mean_iou = 0.0;
  /// One entry per pred_ids element: Co-Fusion's per-estimate argmax (ties: lower gt id; an
  /// estimate overlapping no object chooses none). Several estimates may choose one object.
  std::vector<EstimateChoice> greedy_per_estimate;

  /// The Hungarian matches as estimate id -> ground-truth id.
  std::map<int, int> hungarianEstimateToGt() const;
};

/// Accumulates frames one at a time, so that a long sequence never has to be in memory.
class SegmentationAccumulator {
 public:
  explicit SegmentationAccumulator(const SegmentationOptions& opt = {});

  /// Adds one frame. Throws core::InputError (naming the files) when pred or gt is not CV_16UC1,
  /// when the sizes of pred, gt and valid differ, or when valid is not CV_8UC1 / CV_16UC1.
  void add(const SegmentationFrame& frame);

  std::size_t frames() const { return per_frame_.size(); }
  /// The metrics of the frames added so far. Throws core::ComputeError when no frame was added.
  SegmentationResult result() const;

 private:
  SegmentationOptions opt_;
  std::vector<FrameIou> per_frame_;
  std::vector<std::uint64_t> pred_area_;  // indexed by label value
  std::vector<std::uint64_t> gt_area_;
  std::unordered_map<std::uint32_t, std::uint64_t> overlap_;  // key (pred << 16) | gt
};

/// All frames at once (a convenience over SegmentationAccumulator).
SegmentationResult computeSegmentation(const std::vector<SegmentationFrame>& frames,
                                       const SegmentationOptions& opt = {});

}  // namespace tessera::eval
