#pragma once
// AssistedFlight: the reactive controller for assisted flights (thesis 5.2.2). It sits between
// the operator and the drone: every control tick it takes the operator's latest velocity
// command, checks it with a map query in its direction of motion (alpha = atan2(vy, vx),
// beta = atan2(vz, |(vx, vy)|)) and
//   safe   -> forwards it, with the automatic baseline motion added to vz when enabled;
//   unsafe (obstacle) -> hover, alert, and keep hovering (the hold) until reset(); with the
//                        `distance` stop rule only once the obstacle is within the stopping
//                        distance (speed, latency, braking), and flies on until then;
//                        with `obstacle_memory` an obstacle a check found is kept for a while,
//                        brought nearer by the commanded motion, when later checks lose it;
//   unsafe (only unexplored, unknown_is_unsafe) -> hover for this tick, warning, not latched;
//   no usable answer (fail-safe) -> hover for this tick and say why; not latched.
// No fresh operator command (none yet, older than operator_timeout, or slower than
// min_speed) needs no query: the drone holds position (with the baseline motion when enabled,
// so key images keep coming and the map stays fresh).
#include <optional>

#include "baseline_motion.hpp"
#include "control_output.hpp"
#include "map_check.hpp"

namespace dfg::controller {

/// When an obstacle in the commanded direction stops the drone.
enum class StopRule {
  kFirstHit,  ///< the thesis: at the first check that finds one within d_crit
  kDistance,  ///< once it is within the stopping distance (AssistedSettings::stop_distance)
};

struct AssistedSettings {
  double min_speed = 0.05;                     ///< m/s, slower commands are "no motion"
  Nanos operator_timeout = from_seconds(0.5);  ///< 0: an operator command never expires
  StopRule stop = StopRule::kFirstHit;
  double standoff = 1.2;      ///< m, where the drone is to come to rest, camera to obstacle
  double stop_latency = 0.2;  ///< s, from a check to the command's effect, plus one period
  double velocity_tau = 0.4;  ///< s, the drone's velocity lag: braking from v covers v * tau
  /// `stop: distance`: how long an obstacle a check found is kept when later checks in the
  /// same direction no longer find it (its distance brought nearer by the commanded motion);
  /// 0: every check stands alone. Why: a thin obstacle's cell is crossed by the rays to what
  /// lies behind it far more often than it is hit, so the map can lose it while the drone
  /// flies on towards it.
  Nanos obstacle_memory = 0;

  /// How far ahead (m) an obstacle at `speed` (m/s) must be stopped for: the standoff, what the
  /// drone flies until the hover command acts, and what it flies braking (a first-order
  /// velocity lag from v to 0 covers v * tau).
  double stop_distance(double speed) const {
    return standoff + speed * (stop_latency + velocity_tau);
  }
};

class AssistedFlight {
 public:
  AssistedFlight(AssistedSettings s, BaselineMotion baseline) : s_(s), baseline_(baseline) {}

  /// A valid operator command arrived at time `now`.
  void command(const msg::VelocityCommand& c, Nanos now);
  /// An invalid operator command arrived: hover until the next valid one.
  void bad_command();
  /// The operator landed or stopped the drone: forget the last command.
  void forget_command() { latest_.reset(); }
  /// Releases the hold (the operator's reset); the last command is forgotten so that a
  /// command from before the alert is not executed again.
  void reset();

  ControlOutput tick(Context& ctx, MapCheck& map);
  bool holding() const { return hold_.has_value(); }

  /// Direction of motion of a command (rad): yaw offset alpha and pitch offset beta.
  static double alpha_of(const msg::VelocityCommand& c);
  static double beta_of(const msg::VelocityCommand& c);

 private:
  msg::VelocityCommand forward(const msg::VelocityCommand& c);
  /// The remembered obstacle, flown towards since it was seen: forgotten once older than
  /// obstacle_memory or when the command's direction left it (more than the angle the check's
  /// radius subtends at its distance).
  void age_memory(Nanos now, double alpha, double beta, double radius);

  /// An obstacle a check found, for obstacle_memory.
  struct Seen {
    double distance = 0;   ///< m ahead when it was seen
    double travelled = 0;  ///< m flown towards it since (the commanded speed over the ticks)
    double alpha = 0, beta = 0;
    Nanos at = 0;  ///< when it was seen
    double ahead() const { return distance - travelled; }
  };

  AssistedSettings s_;
  BaselineMotion baseline_;
  struct Received {
    msg::VelocityCommand cmd;
    Nanos at = 0;
  };
  std::optional<Received> latest_;
  std::optional<StateReport> hold_;  ///< the alert that started the hold
  std::optional<Seen> seen_;
  Nanos last_tick_ = 0;
  double last_speed_ = 0;  ///< m/s the last tick commanded (0 when it hovered)
  bool bad_ = false;
};

}  // namespace dfg::controller
