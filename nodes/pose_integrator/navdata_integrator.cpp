#include "navdata_integrator.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace dfg::pose_integrator {

namespace {
Eigen::Matrix3d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}
Eigen::Matrix3d rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}
Eigen::Matrix3d rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}
}  // namespace

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

Eigen::Matrix3d camera_rotation_from_q_angles(double rot_x_q, double rot_y_q, double rot_z_q) {
  // eq. 3.1
  const double cx = -rot_y_q, cy = -rot_z_q, cz = rot_x_q;
  // order z -> y -> x in Q is y -> x -> z in C (intrinsic: the first rotation is leftmost)
  return rot_y(cy) * rot_x(cx) * rot_z(cz);
}

void NavdataIntegrator::add(const NavdataSample& s) {
  if (!initialized_) {
    initialized_ = true;
    rx0_ = s.rot_x;
    ry0_ = s.rot_y;
    rz0_ = s.rot_z;
    R0t_ = camera_rotation_from_q_angles(s.rot_x, s.rot_y, s.rot_z).transpose();
    R_.setIdentity();
    x_.setZero();
    last_stamp_ = s.stamp;
    return;
  }
  if (offset_ == InitialOffset::kAngles) {
    R_ = camera_rotation_from_q_angles(wrap_angle(s.rot_x - rx0_), wrap_angle(s.rot_y - ry0_),
                                       wrap_angle(s.rot_z - rz0_));
  } else {
    R_ = R0t_ * camera_rotation_from_q_angles(s.rot_x, s.rot_y, s.rot_z);
  }
  const Eigen::Vector3d v_w = R_ * camera_velocity_from_q(s.v_x, s.v_y, s.v_z);  // eq. 3.2, 3.3
  const double dt = to_seconds(elapsed(last_stamp_, s.stamp));
  x_ += v_w * dt;  // eq. 3.4
  last_stamp_ = s.stamp;
}

}  // namespace dfg::pose_integrator
