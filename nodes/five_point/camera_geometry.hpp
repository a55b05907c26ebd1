#pragma once
// Small pose and camera helpers of the five_point node (Eigen views of the message types).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "dfg_msg/vision.hpp"

namespace dfg::five_point {

struct RigidPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< camera -> world rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      ///< camera centre in world
};

inline RigidPose from_msg(const msg::Pose& p) {
  RigidPose r;
  for (int i = 0; i < 9; ++i) r.R(i / 3, i % 3) = p.T.R[static_cast<std::size_t>(i)];
  r.t = {p.T.t.x, p.T.t.y, p.T.t.z};
  return r;
}

inline void to_msg(const RigidPose& r, msg::Pose& p) {
  for (int i = 0; i < 9; ++i) p.T.R[static_cast<std::size_t>(i)] = r.R(i / 3, i % 3);
  p.T.t = {r.t.x(), r.t.y(), r.t.z()};
}

/// Finite, and R a rotation (orthonormal, det +1) to within `tol`.
inline bool valid(const RigidPose& p, double tol = 1e-6) {
  if (!p.R.allFinite() || !p.t.allFinite()) return false;
  return (p.R * p.R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < tol &&
         std::abs(p.R.determinant() - 1.0) < tol;
}

/// The motion from camera 1 to camera 2 as OpenCV's recoverPose gives it: X_2 = R X_1 + t.
inline void relative(const RigidPose& p1, const RigidPose& p2, Eigen::Matrix3d& R,
                     Eigen::Vector3d& t) {
  R = p2.R.transpose() * p1.R;
  t = p2.R.transpose() * (p1.t - p2.t);
}

inline Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& t) {
  Eigen::Matrix3d m;
  m << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return m;
}

/// Angle of a rotation matrix (rad).
inline double rotation_angle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}

inline bool camera_ok(const msg::CameraModel& c) {
  return std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) && std::isfinite(c.cy) &&
         c.fx > 0 && c.fy > 0;
}

}  // namespace dfg::five_point
