#include "dfg_sim/dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace dfg::sim {

namespace {
constexpr double kGravity = 9.81;

// Exact first-order lag over h with a constant target: new value and its integral over the step.
inline void lag(double x, double target, double tau, double h, double& x_new, double& integral) {
  if (tau <= 0) {
    x_new = target;
    integral = target * h;
    return;
  }
  double a = 1.0 - std::exp(-h / tau);
  x_new = x + (target - x) * a;
  integral = target * h + (x - target) * tau * a;
}
}  // namespace

Dynamics::Dynamics(const DynamicsParams& p, const Vec3& start, double start_yaw, std::uint64_t seed)
    : p_(p), rng_(seed) {
  s_.p = start;
  s_.yaw = start_yaw;
}

DroneState Dynamics::propagate(const DynamicsParams& p, const DroneCommand& c, const DroneState& s,
                               double h, Rng* rng) {
  DroneState n = s;
  n.t = s.t + h;
  // velocity lag, in S, towards the command turned by the current heading
  const double cy = std::cos(s.yaw), sy = std::sin(s.yaw);
  const Vec3 target{cy * c.vx - sy * c.vy, sy * c.vx + cy * c.vy, c.vz};
  Vec3 integral;
  lag(s.v_lag.x, target.x, p.velocity_tau, h, n.v_lag.x, integral.x);
  lag(s.v_lag.y, target.y, p.velocity_tau, h, n.v_lag.y, integral.y);
  lag(s.v_lag.z, target.z, p.velocity_tau, h, n.v_lag.z, integral.z);
  n.p = s.p + integral + s.v_turb * h;
  // altitude hold: the gusts' vertical displacement decays instead of adding up
  auto hold = [&](double gust_altitude) {
    return p.altitude_hold_tau > 0 ? -gust_altitude / p.altitude_hold_tau : 0.0;
  };
  const double v_hold = hold(s.gust_altitude);
  n.p.z += v_hold * h;
  n.gust_altitude = s.gust_altitude + (s.v_turb.z + v_hold) * h;
  double yaw_int;
  lag(s.yaw_rate_lag, c.yaw_rate, p.yaw_rate_tau, h, n.yaw_rate_lag, yaw_int);
  n.yaw = wrap_pi(s.yaw + yaw_int + s.yaw_rate_turb * h);
  // turbulence: Ornstein-Uhlenbeck, exact discretization
  if (rng && p.turbulence_time > 0) {
    double e = std::exp(-h / p.turbulence_time);
    double q = std::sqrt(std::max(0.0, 1 - e * e));
    n.v_turb = Vec3{s.v_turb.x * e + p.turbulence_velocity * q * rng->normal(),
                    s.v_turb.y * e + p.turbulence_velocity * q * rng->normal(),
                    s.v_turb.z * e + p.turbulence_velocity * q * rng->normal()};
    n.yaw_rate_turb = s.yaw_rate_turb * e + p.turbulence_yaw_rate * q * rng->normal();
  }
  n.v = n.v_lag + n.v_turb;
  n.v.z += hold(n.gust_altitude);
  n.yaw_rate = n.yaw_rate_lag + n.yaw_rate_turb;
  // tilt from the acceleration the lag demands, in the heading frame
  Vec3 acc = p.velocity_tau > 0 ? (target - n.v_lag) / p.velocity_tau : Vec3{};
  const double cn = std::cos(n.yaw), sn = std::sin(n.yaw);
  double a_fwd = cn * acc.x + sn * acc.y, a_left = -sn * acc.x + cn * acc.y;
  double pitch_t = std::clamp(std::atan(a_fwd / kGravity), -p.max_tilt, p.max_tilt);
  double roll_t = std::clamp(-std::atan(a_left / kGravity), -p.max_tilt, p.max_tilt);
  double unused;
  lag(s.pitch, pitch_t, p.tilt_tau, h, n.pitch, unused);
  lag(s.roll, roll_t, p.tilt_tau, h, n.roll, unused);
  return n;
}

void Dynamics::advance_to(double t) {
  if (frozen_) {
    s_.t = std::max(s_.t, t);
    return;
  }
  for (;;) {
    double next = static_cast<double>(k_ + 1) * p_.step;
    if (next > t + 1e-12) break;
    DroneState n = propagate(p_, cmd_, s_, next - s_.t, &rng_);
    n.t = next;
    s_ = n;
    ++k_;
  }
}

void Dynamics::freeze(double t) {
  if (frozen_) return;
  s_ = state_at(t);
  s_.v = s_.v_lag = s_.v_turb = Vec3{};
  s_.yaw_rate = s_.yaw_rate_lag = s_.yaw_rate_turb = 0;
  frozen_ = true;
}

DroneState Dynamics::state_at(double t) const {
  if (frozen_ || t <= s_.t) {
    DroneState s = s_;
    s.t = std::max(s.t, t);
    return s;
  }
  return propagate(p_, cmd_, s_, t - s_.t, nullptr);
}

}  // namespace dfg::sim
