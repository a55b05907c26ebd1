#pragma once
// Flight dynamics of the simulated quad-rotor (the AR.Drone's behaviour as the thesis used it:
// open-loop body-frame velocity commands, thesis 5.2 and 6.5).
//
// Commands (vx forward, vy left, vz up, yaw rate) are given in the heading frame (Q without its
// tilt). The velocity and the yaw rate follow them with first-order lags (time constants
// velocity_tau, yaw_rate_tau), plus seeded turbulence: Ornstein-Uhlenbeck processes on the
// velocity (each axis) and on the yaw rate, which makes the heading wander like the thesis'
// figure 6.10. Roll and pitch follow the acceleration the lag demands (a quad-rotor tilts to
// accelerate: pitch = atan(a_forward / g), roll = -atan(a_left / g)) through a further lag.
//
// Integration runs on a fixed grid of `step` seconds; state_at(t) evaluates between grid points
// without drawing noise, so the result does not depend on when it is asked for.
#include <cstdint>

#include "dfg_sim/geometry.hpp"
#include "dfg_sim/rng.hpp"

namespace dfg::sim {

struct DynamicsParams {
  double velocity_tau = 0.4;          ///< s
  double yaw_rate_tau = 0.25;         ///< s
  double tilt_tau = 0.15;             ///< s
  double max_tilt = 0.35;             ///< rad
  double turbulence_velocity = 0.03;  ///< m/s, standard deviation of the gusts (each axis)
  double turbulence_yaw_rate = 0.01;  ///< rad/s, standard deviation
  double turbulence_time = 1.0;       ///< s, correlation time of the gusts
  /// s; 0: off. The drone's own altitude loop (the AR.Drone's ultrasonic sensors, thesis 3.2)
  /// pulls the vertical displacement the gusts caused back with this time constant, so gusts
  /// do not add up to a drift in altitude; commanded vertical motion is not affected.
  double altitude_hold_tau = 0.0;
  double step = 0.001;  ///< s, integration step
};

struct DroneCommand {
  double vx = 0, vy = 0, vz = 0, yaw_rate = 0;
};

struct DroneState {
  double t = 0;  ///< s of simulated time
  Vec3 p;        ///< centre of gravity in S
  Vec3 v;        ///< velocity in S (lag + turbulence)
  Vec3 v_lag, v_turb;
  double gust_altitude = 0;  ///< m, vertical displacement from gusts not yet held back
  double yaw = 0, yaw_rate = 0, yaw_rate_lag = 0, yaw_rate_turb = 0;
  double roll = 0, pitch = 0;
  /// R_SQ = Rz(yaw) Ry(pitch) Rx(roll).
  Mat3 R_SQ() const { return rot_zyx(yaw, pitch, roll); }
};

class Dynamics {
 public:
  Dynamics(const DynamicsParams& p, const Vec3& start, double start_yaw, std::uint64_t seed);

  void set_command(const DroneCommand& c) { cmd_ = c; }
  const DroneCommand& command() const { return cmd_; }
  /// Integrates up to the last grid point <= t.
  void advance_to(double t);
  /// The state at t >= the last grid point (no noise drawn between grid points).
  DroneState state_at(double t) const;
  const DroneState& grid_state() const { return s_; }
  /// Stops all motion for good from time t on (the drone crashed).
  void freeze(double t);
  bool frozen() const { return frozen_; }

 private:
  /// One step of length h; draws the turbulence's next values when rng is given.
  static DroneState propagate(const DynamicsParams& p, const DroneCommand& c, const DroneState& s,
                              double h, Rng* rng);

  DynamicsParams p_;
  DroneCommand cmd_;
  DroneState s_;
  Rng rng_;
  std::int64_t k_ = 0;  // grid index of s_
  bool frozen_ = false;
};

}  // namespace dfg::sim
