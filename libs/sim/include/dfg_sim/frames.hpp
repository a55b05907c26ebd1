#pragma once
// The frames of thesis 3.2 and how the simulator relates them.
//
//   S  simulator frame: x, y horizontal, z up (the scene file's frame)
//   Q  quad-rotor frame: x front, y left, z up (thesis figure 3.6), origin at the centre of gravity
//   C  camera frame: x right, y down, z forward (thesis figure 3.7)
//   W  world frame: the camera frame at start-up (thesis figure 3.8); everything published is in W
//
// Attitude: R_SQ = Rz(rot_z) * Ry(rot_y) * Rx(rot_x), the rotation order the thesis found for the
// AR.Drone's navdata angles (rot_z first, then rot_y, then rot_x). With eq. 3.1 and the camera
// order y -> x -> z this gives R_WC = Ry(-drot_z) * Rx(-drot_y) * Rz(drot_x) = R_QC^T R_Q0Q R_QC,
// which the tests verify.
#include <array>

#include "dfg_msg/geometry.hpp"
#include "dfg_sim/geometry.hpp"

namespace dfg::sim {

/// Camera axes expressed in Q (columns): x_C = -y_Q, y_C = -z_Q, z_C = x_Q. X_Q = kRQC * X_C.
inline Mat3 R_QC() { return Mat3::from_cols({0, -1, 0}, {0, 0, -1}, {1, 0, 0}); }

struct EulerZYX {
  double yaw = 0, pitch = 0, roll = 0;  ///< rot_z, rot_y, rot_x (rad)
};

/// Angles of R = Rz(yaw) Ry(pitch) Rx(roll); pitch in [-pi/2, pi/2].
inline EulerZYX euler_zyx(const Mat3& R) {
  EulerZYX e;
  double s = -R(2, 0);
  s = s > 1 ? 1 : s < -1 ? -1 : s;
  e.pitch = std::asin(s);
  e.yaw = std::atan2(R(1, 0), R(0, 0));
  e.roll = std::atan2(R(2, 1), R(2, 2));
  return e;
}

inline msg::Transform to_msg(const Rigid& T) {
  msg::Transform out;
  for (int i = 0; i < 9; ++i) out.R[static_cast<std::size_t>(i)] = T.R.m[i];
  out.t = {T.t.x, T.t.y, T.t.z};
  return out;
}

inline msg::Vec3 to_msg(const Vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace dfg::sim
