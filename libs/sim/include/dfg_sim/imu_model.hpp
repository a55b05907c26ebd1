#pragma once
// The IMU messages the simulator (and the EuRoC replay, as a derived signal) publishes.
//
// Navdata kind (thesis 3.2, AR.Drone): the attitude angles rot_x/y/z (ZYX Euler angles of Q) and
// the velocity in Q, each with white noise; the velocities carry a bias that starts at a random
// value (velocity_bias, per axis) and drifts as a random walk (velocity_bias_walk), the yaw angle
// a random-walk drift (yaw_bias_walk). Integrated with eqs. 3.1-3.4 this makes the position
// drift: per axis the error variance grows as velocity_bias^2 t^2 + velocity_bias_walk^2 t^3 / 3
// (+ velocity_noise^2 dt t), so the 3-D RMS over a flight of T seconds is about
// sqrt(velocity_bias^2 T^2 + velocity_bias_walk^2 T^3 / 4) (0.75 m for the defaults and T = 60 s,
// thesis table 6.1: 0.79 m).
//
// Raw kind: angular rate and specific force in the IMU frame (= Q here), with white noise and a
// constant random bias each.
#include <cstdint>

#include "dfg/value.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_sim/geometry.hpp"
#include "dfg_sim/rng.hpp"

namespace dfg::sim {

struct NavdataNoise {
  double velocity_noise = 0.02;        ///< m/s, white, per axis
  double velocity_bias = 0.008;        ///< m/s, standard deviation of the initial bias
  double velocity_bias_walk = 0.0025;  ///< m/s/sqrt(s), bias random walk
  double angle_noise = 0.002;          ///< rad, white, on all three angles
  double yaw_bias_walk = 0.002;        ///< rad/sqrt(s), yaw drift random walk
};

struct RawNoise {
  double gyro_noise = 0.003;  ///< rad/s, white
  double gyro_bias = 0.002;   ///< rad/s, standard deviation of the constant bias
  double accel_noise = 0.05;  ///< m/s^2, white
  double accel_bias = 0.03;   ///< m/s^2, standard deviation of the constant bias
};

class ImuModel {
 public:
  ImuModel(const NavdataNoise& nav, const RawNoise& raw, std::uint64_t seed);

  /// A navdata message at time t (s) from the true angles and the true velocity in Q.
  msg::Imu navdata(double t, double rot_x, double rot_y, double rot_z, const Vec3& v_Q);
  /// A raw message from the true angular rate and specific force in the IMU frame.
  msg::Imu raw(const Vec3& gyro, const Vec3& accel);

  const Vec3& velocity_bias() const { return vbias_; }
  double yaw_bias() const { return yaw_bias_; }

 private:
  NavdataNoise nav_;
  RawNoise raw_;
  Rng rng_;
  Vec3 vbias_, gbias_, abias_;
  double yaw_bias_ = 0;
  double last_t_ = 0;
  bool started_ = false;
};

/// The noise settings from the node's navdata_* / raw_* parameters (both backends use them).
NavdataNoise navdata_noise_from(const Params& p);
RawNoise raw_noise_from(const Params& p);

}  // namespace dfg::sim
