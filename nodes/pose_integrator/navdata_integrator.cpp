#include "navdata_integrator.hpp"

#include <algorithm>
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

void NavdataIntegrator::start(const NavdataSample& s) {
  if (still_n_ == 0) first_ = s;
  // Differences to the first sample, wrapped, so that a yaw near +-pi averages right.
  const Eigen::Vector3d d(wrap_angle(s.rot_x - first_.rot_x), wrap_angle(s.rot_y - first_.rot_y),
                          wrap_angle(s.rot_z - first_.rot_z));
  ++still_n_;
  still_sum_ += d;
  still_sum_sq_ += d.cwiseProduct(d);
  R_.setIdentity();
  x_.setZero();
  last_stamp_ = s.stamp;
  if (elapsed(first_.stamp, s.stamp) < still_window_) return;
  initialized_ = true;
  const Eigen::Vector3d mean = still_sum_ / still_n_;
  rx0_ = wrap_angle(first_.rot_x + mean.x());
  ry0_ = wrap_angle(first_.rot_y + mean.y());
  rz0_ = wrap_angle(first_.rot_z + mean.z());
  R0t_ = camera_rotation_from_q_angles(rx0_, ry0_, rz0_).transpose();
}

double NavdataIntegrator::still_angle_std() const {
  if (still_n_ == 0) return 0;
  const Eigen::Vector3d mean = still_sum_ / still_n_;
  const Eigen::Vector3d var = still_sum_sq_ / still_n_ - mean.cwiseProduct(mean);
  return std::sqrt(std::max(0.0, var.maxCoeff()));
}

void NavdataIntegrator::add(const NavdataSample& s) {
  if (!initialized_) {
    start(s);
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
