#include "datasets/sequence_summary.h"

#include <algorithm>
#include <cstdio>

#include "datasets/tum_trajectory.h"

namespace tessera::datasets {

namespace {

std::string line(const char* key, const std::string& value) {
  return std::string(key) + " " + value + "\n";
}

std::string printed(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

SequenceSummary summarizeSequence(const TumSequence& seq, bool check_all_frames,
                                  const std::function<void(std::size_t, const TumFrame&)>& visit) {
  SequenceSummary s;
  s.frames = seq.size();
  s.first_stamp = seq.frame(0).stamp;
  s.last_stamp = seq.frames().back().stamp;
  s.duration = seq.duration();
  s.fps = seq.frameRate();
  const TumFrame f = seq.loadFrame(0);
  s.width = f.rgb.cols;
  s.height = f.rgb.rows;
  const double pixels = static_cast<double>(f.depth.total());
  s.valid_depth_fraction = pixels > 0 ? cv::countNonZero(f.depth) / pixels : 0.0;
  if (check_all_frames) {
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const TumFrame frame = seq.loadFrame(i);
      if (visit) visit(i, frame);
    }
    s.frames_checked = seq.size();
  }
  return s;
}

std::string formatSequenceSummary(const TumSequence& seq, const SequenceSummary& s) {
  const core::Intrinsics& K = seq.intrinsics().K;
  std::string out;
  out += line("sequence", seq.folder());
  out += line("frames", std::to_string(s.frames));
  out += line("first_stamp", formatStamp(s.first_stamp));
  out += line("last_stamp", formatStamp(s.last_stamp));
  out += line("duration", printed("%.6f", s.duration) + " s");
  out += line("fps", printed("%.3f", s.fps));
  out += line("image_size", std::to_string(s.width) + "x" + std::to_string(s.height));
  char k[160];
  std::snprintf(k, sizeof k, "fx %g fy %g cx %g cy %g (%dx%d)", K.fx, K.fy, K.cx, K.cy, K.width,
                K.height);
  out += line("intrinsics", k);
  out += line("intrinsics_source", seq.intrinsics().describe());
  out += line("depth_scale", printed("%g", seq.depthScale()) + " (" + seq.depthScaleSource() + ")");
  out += line("frame0_valid_depth", printed("%.1f", 100.0 * s.valid_depth_fraction) + " %");
  out += line("association", seq.association().describe());
  const GroundTruthInfo& gt = seq.groundTruthInfo();
  out += line("ground_truth", gt.describe());
  if (gt.mode != GroundTruthMode::kNone) {
    out += line("ground_truth_coverage",
                std::to_string(gt.covered) + "/" + std::to_string(s.frames) + " frames (" +
                    printed("%.1f", s.frames ? 100.0 * gt.covered / s.frames : 0.0) + " %)");
  }
  if (gt.mode == GroundTruthMode::kByOrder && gt.covered > 0) {
    // The frame stamps are list indices here; the real time span comes from the poses.
    double lo = 0, hi = 0;
    bool first = true;
    for (const TumFrameInfo& f : seq.frames()) {
      if (!f.groundtruth_stamp) continue;
      lo = first ? *f.groundtruth_stamp : std::min(lo, *f.groundtruth_stamp);
      hi = first ? *f.groundtruth_stamp : std::max(hi, *f.groundtruth_stamp);
      first = false;
    }
    out += line("ground_truth_stamps", formatStamp(lo) + " .. " + formatStamp(hi) + " (" +
                                           printed("%.6f", hi - lo) + " s)");
  }
  if (s.frames_checked > 0) out += line("frames_checked", std::to_string(s.frames_checked));
  return out;
}

}  // namespace tessera::datasets
