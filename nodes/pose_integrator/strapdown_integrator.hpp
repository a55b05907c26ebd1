#pragma once
// Strapdown integration of a raw IMU (gyro rad/s, specific force m/s^2, both in the IMU frame
// I) into the camera pose in W (the camera frame at start-up), from a static start:
//
//   initialisation: the first `static_duration` seconds are taken as still. Their mean gyro is
//   the gyro bias; their mean specific force f0 gives the direction of gravity (at rest
//   f = -R_WI^T g_W). With a known gravity norm g, the accelerometer bias along f0 is
//   |f0| - g (the part across f0 cannot be told from tilt and is taken as zero); with g = 0 the
//   measured |f0| is taken as gravity (no accelerometer bias). With estimate_bias = false
//   (biases already removed upstream) both biases stay zero and only gravity's direction
//   (and, for g = 0, its norm) is taken from the window.
//   propagation (trapezoidal, second order):
//     R_i = R_{i-1} * Exp(((w_{i-1} + w_i)/2 - b_g) * dt)
//     a_i = R_i * (f_i - b_a) + g_W             (acceleration of the IMU in W)
//     p_i = p_{i-1} + v_{i-1} dt + (a_{i-1} + a_i)/4 dt^2,  v_i = v_{i-1} + (a_{i-1} + a_i)/2 dt
//   camera pose: R_WC = R_WI * R_CI^T, c_W = p_WI - R_WC * t_CI (X_C = R_CI X_I + t_CI).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dfg/time.hpp"

namespace dfg::pose_integrator {

struct RawSample {
  Nanos stamp = 0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< rad/s, IMU frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< m/s^2 specific force, IMU frame
};

struct StaticStartStats {
  int samples = 0;
  double duration = 0;   ///< s, first to last sample of the static window
  double gyro_std = 0;   ///< rad/s, RMS over the axes of the per-axis standard deviation
  double accel_std = 0;  ///< m/s^2, same
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_w = Eigen::Vector3d::Zero();
};

class StrapdownIntegrator {
 public:
  /// `R_ci`, `t_ci`: the IMU-to-camera extrinsic. `gravity_norm` 0: use the measured norm.
  StrapdownIntegrator(double static_duration_s, double gravity_norm, const Eigen::Matrix3d& R_ci,
                      const Eigen::Vector3d& t_ci, bool estimate_bias = true);

  /// Adds one sample (stamps strictly increasing: the caller checks). Returns true when this
  /// sample completed the static initialisation.
  bool add(const RawSample& s);

  /// False while the static window is being collected (the pose is the identity then).
  bool initialized() const { return initialized_; }
  const StaticStartStats& static_stats() const { return stats_; }

  Eigen::Matrix3d R_wc() const;                           ///< camera orientation in W
  Eigen::Vector3d t_wc() const;                           ///< camera centre in W
  const Eigen::Vector3d& velocity() const { return v_; }  ///< IMU velocity in W

 private:
  void finish_static();

  double static_duration_, gravity_norm_;
  bool estimate_bias_;
  Eigen::Matrix3d R_ci_;
  Eigen::Vector3d t_ci_;

  // static window sums
  bool started_ = false, initialized_ = false;
  Nanos first_stamp_ = 0;
  int n_ = 0;
  Eigen::Vector3d sum_g_ = Eigen::Vector3d::Zero(), sum_a_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sq_g_ = Eigen::Vector3d::Zero(), sq_a_ = Eigen::Vector3d::Zero();
  StaticStartStats stats_;

  // state
  RawSample last_;
  Eigen::Quaterniond q_wi_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_last_ = Eigen::Vector3d::Zero();  // IMU acceleration in W at last_
};

/// exp map of a rotation vector.
Eigen::Quaterniond quaternion_exp(const Eigen::Vector3d& w);

}  // namespace dfg::pose_integrator
