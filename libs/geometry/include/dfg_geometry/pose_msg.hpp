#pragma once
// Camera poses and camera models of the messages, checked and read into Eigen: what every node
// that takes a pose or an undistorted frame checks first (key_image_gate, depth_filter,
// visual_correction), written once.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "dfg_msg/image.hpp"
#include "dfg_msg/pose.hpp"

namespace dfg::geometry {

/// The rotation R_WC and the centre c (X_w = R X_c + c) a pose message carries; false when a
/// number is NaN/Inf, or the matrix is no rotation: R^T R off the identity by more than
/// `tolerance` in some entry, or a reflection (det <= 0).
inline bool pose_from_msg(const msg::Pose& p, Eigen::Matrix3d& R, Eigen::Vector3d& c,
                          double tolerance = 1e-3) {
  R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.T.R.data());
  c = Eigen::Vector3d(p.T.t.x, p.T.t.y, p.T.t.z);
  if (!R.allFinite() || !c.allFinite()) return false;
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tolerance &&
         R.determinant() > 0;
}

/// True when the image's camera model is a usable undistorted pinhole for it: finite, positive
/// focal lengths, no distortion, and its size (where it gives one) the image's.
inline bool undistorted_camera_usable(const msg::Image& img) {
  const auto& c = img.camera;
  return std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) && std::isfinite(c.cy) &&
         c.fx > 0 && c.fy > 0 && !c.distorted() && (c.width == 0 || c.width == img.width) &&
         (c.height == 0 || c.height == img.height);
}

}  // namespace dfg::geometry
