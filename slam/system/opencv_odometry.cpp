#include "slam/system/opencv_odometry.h"

#include <Eigen/SVD>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include "slam/core/error.h"

namespace tessera::system {

void OpenCvOdometryOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw core::ParameterError(std::string("OpenCvOdometryOptions.") + name +
                                 " must be positive and finite");
    }
  };
  if (!std::isfinite(min_depth) || min_depth < 0.0) {
    throw core::ParameterError("OpenCvOdometryOptions.min_depth must be >= 0");
  }
  positive(max_depth, "max_depth");
  if (max_depth <= min_depth) {
    throw core::ParameterError("OpenCvOdometryOptions.max_depth must exceed min_depth");
  }
  positive(max_depth_diff, "max_depth_diff");
  if (!(max_points_part > 0.0 && max_points_part <= 1.0)) {
    throw core::ParameterError("OpenCvOdometryOptions.max_points_part must be in (0, 1]");
  }
  positive(max_translation, "max_translation");
  positive(max_rotation_deg, "max_rotation_deg");
}

core::SE3 se3FromCvRt(const cv::Mat& Rt) {
  if (Rt.rows != 4 || Rt.cols != 4 || Rt.type() != CV_64FC1) {
    throw core::ParameterError("se3FromCvRt: expected a 4x4 CV_64F matrix");
  }
  core::Mat3 R;
  core::Vec3 t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = Rt.at<double>(r, c);
    t(r) = Rt.at<double>(r, 3);
  }
  // OpenCV composes its increments in single steps of exp maps; the product drifts from SO(3)
  // by ~1e-12 only, but SE3's quaternion conversion expects an exact rotation.
  const Eigen::JacobiSVD<core::Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  core::Mat3 Rn = svd.matrixU() * svd.matrixV().transpose();
  if (Rn.determinant() < 0) {
    core::Mat3 U = svd.matrixU();
    U.col(2) *= -1.0;
    Rn = U * svd.matrixV().transpose();
  }
  return core::SE3(Rn, t);
}

OpenCvOdometry::OpenCvOdometry(bool icp, const core::Intrinsics& K,
                               const OpenCvOdometryOptions& o) {
  o.validate();
  if (!K.isValid()) throw core::ParameterError("OpenCvOdometry: invalid intrinsics");
  const cv::Mat camera =
      (cv::Mat_<float>(3, 3) << static_cast<float>(K.fx), 0.f, static_cast<float>(K.cx), 0.f,
       static_cast<float>(K.fy), static_cast<float>(K.cy), 0.f, 0.f, 1.f);
  if (icp) {
    auto p = cv::rgbd::RgbdICPOdometry::create(
        camera, static_cast<float>(o.min_depth), static_cast<float>(o.max_depth),
        static_cast<float>(o.max_depth_diff), static_cast<float>(o.max_points_part));
    p->setMaxTranslation(o.max_translation);
    p->setMaxRotation(o.max_rotation_deg);
    odometry_ = p;
  } else {
    auto p = cv::rgbd::RgbdOdometry::create(
        camera, static_cast<float>(o.min_depth), static_cast<float>(o.max_depth),
        static_cast<float>(o.max_depth_diff), std::vector<int>(), std::vector<float>(),
        static_cast<float>(o.max_points_part));
    p->setMaxTranslation(o.max_translation);
    p->setMaxRotation(o.max_rotation_deg);
    odometry_ = p;
  }
}

OpenCvOdometry::~OpenCvOdometry() = default;

void OpenCvOdometry::reset() { previous_.release(); }

std::optional<core::SE3> OpenCvOdometry::track(const cv::Mat& bgr, const cv::Mat& depth) {
  if (bgr.type() != CV_8UC3 || depth.type() != CV_32FC1 || bgr.size() != depth.size()) {
    throw core::ParameterError(
        "OpenCvOdometry::track: expected CV_8UC3 colour and CV_32FC1 "
        "depth of the same size");
  }
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  // The frame keeps its own buffers: OpenCV caches pyramids, normals and masks in it, and it is
  // the next call's reference.
  cv::Ptr<cv::rgbd::OdometryFrame> cur =
      cv::rgbd::OdometryFrame::create(grey, depth.clone(), cv::Mat(), cv::Mat(), -1);
  odometry_->prepareFrameCache(cur, cv::rgbd::OdometryFrame::CACHE_ALL);
  std::optional<core::SE3> result;
  if (previous_) {
    cv::Mat Rt;
    // src = current, dst = previous: dst_p = Rt src_p is T_prev_cur.
    if (odometry_->compute(cur, previous_, Rt)) result = se3FromCvRt(Rt);
  }
  previous_ = cur;
  return result;
}

}  // namespace tessera::system
