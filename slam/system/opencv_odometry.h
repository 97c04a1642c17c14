#pragma once
// The OpenCV peers of `tessera run`: cv::rgbd::RgbdOdometry (Steinbruecker et al., photometric,
// dense) and cv::rgbd::RgbdICPOdometry (photometric + point-to-plane ICP) from opencv_contrib's
// rgbd module, frame to frame, at their default settings.
//
// Convention. OpenCV's compute(src, dst) returns Rt with dst_p = Rt src_p (points of the source
// camera frame expressed in the destination camera frame). We call it with src = the current
// frame and dst = the previous one, so Rt is directly our egocentric T_prev_cur (current
// camera-frame points into the previous camera frame); a test checks this on a rendered pair
// with a known motion.
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"

namespace cv::rgbd {
class Odometry;
struct OdometryFrame;
}  // namespace cv::rgbd

namespace tessera::system {

/// OpenCV's defaults (Odometry::DEFAULT_*), kept as fields so run.json records them and a
/// config can change them. The peers are run as a user would run them out of the box.
struct OpenCvOdometryOptions {
  /// Pixels nearer than this are ignored, metres (OpenCV: 0).
  double min_depth = 0.0;
  /// Pixels farther than this are ignored, metres (OpenCV: 4; Kinect depth is poor beyond).
  double max_depth = 4.0;
  /// Correspondences whose depths differ by more than this are rejected, metres (OpenCV: 0.07).
  double max_depth_diff = 0.07;
  /// Share of the pixels used per level (OpenCV: 0.07, a subset of the strongest gradients).
  double max_points_part = 0.07;
  /// A result moving more than this per frame is rejected as a failure, metres (OpenCV: 0.15).
  double max_translation = 0.15;
  /// ... or turning more than this, degrees (OpenCV: 15).
  double max_rotation_deg = 15.0;

  void validate() const;
};

class OpenCvOdometry {
 public:
  /// `icp` false: RgbdOdometry; true: RgbdICPOdometry. Throws core::ParameterError for invalid
  /// options or intrinsics.
  OpenCvOdometry(bool icp, const core::Intrinsics& K, const OpenCvOdometryOptions& options = {});
  ~OpenCvOdometry();
  OpenCvOdometry(const OpenCvOdometry&) = delete;
  OpenCvOdometry& operator=(const OpenCvOdometry&) = delete;

  /// Feeds frame t (`bgr` CV_8UC3, `depth` CV_32FC1 metres, 0/NaN invalid). Returns T_prev_cur
  /// against the previous frame fed, or nullopt for the first frame and when OpenCV reports a
  /// failure (too few correspondences, motion above the limits); the frame becomes the reference
  /// either way.
  std::optional<core::SE3> track(const cv::Mat& bgr, const cv::Mat& depth);
  /// Forgets the reference (the next frame is a first frame).
  void reset();

 private:
  cv::Ptr<cv::rgbd::Odometry> odometry_;
  cv::Ptr<cv::rgbd::OdometryFrame> previous_;
};

/// OpenCV's 4x4 CV_64F Rt as an SE3 (the rotation re-orthonormalised).
core::SE3 se3FromCvRt(const cv::Mat& Rt);

}  // namespace tessera::system
