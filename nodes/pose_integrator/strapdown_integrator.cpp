#include "strapdown_integrator.hpp"

#include <cmath>

namespace dfg::pose_integrator {

Eigen::Quaterniond quaternion_exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) {
    Eigen::Quaterniond q(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z());
    return q.normalized();
  }
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle));
}

StrapdownIntegrator::StrapdownIntegrator(double static_duration_s, double gravity_norm,
                                         const Eigen::Matrix3d& R_ci, const Eigen::Vector3d& t_ci,
                                         bool estimate_bias)
    : static_duration_(static_duration_s),
      gravity_norm_(gravity_norm),
      estimate_bias_(estimate_bias),
      R_ci_(R_ci),
      t_ci_(t_ci) {
  q_wi_ = Eigen::Quaterniond(R_ci_);  // R_WI at start = R_WC0 * R_CI = R_CI
  q_wi_.normalize();
  p_ = t_ci_;  // the IMU origin in C0 = W; the camera centre is then at 0
}

bool StrapdownIntegrator::add(const RawSample& s) {
  if (!initialized_) {
    if (!started_) {
      started_ = true;
      first_stamp_ = s.stamp;
    }
    ++n_;
    sum_g_ += s.gyro;
    sum_a_ += s.accel;
    sq_g_ += s.gyro.cwiseAbs2();
    sq_a_ += s.accel.cwiseAbs2();
    last_ = s;
    if (to_seconds(elapsed(first_stamp_, s.stamp)) >= static_duration_) {
      finish_static();
      return true;
    }
    return false;
  }

  const double dt = to_seconds(elapsed(last_.stamp, s.stamp));
  const Eigen::Vector3d w = 0.5 * (last_.gyro + s.gyro) - stats_.gyro_bias;
  q_wi_ = (q_wi_ * quaternion_exp(w * dt)).normalized();
  const Eigen::Vector3d a = q_wi_ * (s.accel - stats_.accel_bias) + stats_.gravity_w;
  const Eigen::Vector3d a_mean = 0.5 * (a_last_ + a);
  p_ += v_ * dt + 0.5 * a_mean * dt * dt;
  v_ += a_mean * dt;
  a_last_ = a;
  last_ = s;
  return false;
}

void StrapdownIntegrator::finish_static() {
  initialized_ = true;
  const double n = static_cast<double>(n_);
  const Eigen::Vector3d mg = sum_g_ / n, ma = sum_a_ / n;
  const Eigen::Vector3d var_g = (sq_g_ / n - mg.cwiseAbs2()).cwiseMax(0.0);
  const Eigen::Vector3d var_a = (sq_a_ / n - ma.cwiseAbs2()).cwiseMax(0.0);
  stats_.samples = n_;
  stats_.duration = to_seconds(elapsed(first_stamp_, last_.stamp));
  stats_.gyro_std = std::sqrt(var_g.sum() / 3.0);
  stats_.accel_std = std::sqrt(var_a.sum() / 3.0);
  stats_.gyro_bias = estimate_bias_ ? mg : Eigen::Vector3d::Zero();
  const double fnorm = ma.norm();
  Eigen::Vector3d f_true = ma;  // specific force at rest without bias, IMU frame
  if (gravity_norm_ > 0 && fnorm > 0) f_true = ma / fnorm * gravity_norm_;
  stats_.accel_bias = estimate_bias_ ? Eigen::Vector3d(ma - f_true) : Eigen::Vector3d::Zero();
  // at rest: 0 = R_WI f + g_W
  stats_.gravity_w = -(q_wi_ * f_true);
  v_.setZero();
  a_last_ = q_wi_ * (last_.accel - stats_.accel_bias) + stats_.gravity_w;
}

Eigen::Matrix3d StrapdownIntegrator::R_wc() const {
  return q_wi_.toRotationMatrix() * R_ci_.transpose();
}

Eigen::Vector3d StrapdownIntegrator::t_wc() const {
  // camera origin in I: -R_CI^T t_CI
  return p_ - q_wi_.toRotationMatrix() * (R_ci_.transpose() * t_ci_);
}

}  // namespace dfg::pose_integrator
