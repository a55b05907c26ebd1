#pragma once
// Thesis 4.1, eq. 4.1: the motion since the last key image, expressed in that key image's
// camera frame, t^C = R_i^-1 * (t_cam - t_i). A frame becomes the next key image when the
// sideways |t_x| or the vertical |t_y| exceeds B_min; motion along the optical axis (t_z)
// never counts, because it adds no triangulation angle.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dfg::key_image_gate {

inline Eigen::Vector3d motion_in_key_frame(const Eigen::Quaterniond& R_key,
                                           const Eigen::Vector3d& t_key,
                                           const Eigen::Vector3d& t_cam) {
  return R_key.conjugate() * (t_cam - t_key);
}

inline bool exceeds_baseline(const Eigen::Vector3d& t_c, double min_baseline) {
  return std::abs(t_c.x()) > min_baseline || std::abs(t_c.y()) > min_baseline;
}

}  // namespace dfg::key_image_gate
