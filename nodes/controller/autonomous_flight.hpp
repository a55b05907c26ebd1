#pragma once
// AutonomousFlight: the reactive controller for autonomous forward flights (thesis 5.2.1,
// figure 5.10), as open-loop motion segments of whole control ticks:
//
//   baseline (up/down) -> [settle] -> query forward (alpha 0)
//     safe -> forward step
//     else -> query +-evade_angle, the less evaded side first
//               first safe side -> evade step that way (counted for the balance)
//               neither -> sideways step to the less evaded side (checked at +-90 deg first
//                          when check_sidestep; none free -> trapped: hover, alert)
//   after any motion: repeat.
//
// Beyond the thesis: a query without a usable answer (timeout, error, stale or long-empty
// map) holds the drone in hover for `hold` before the cycle repeats; with
// check_during_motion every tick of a horizontal motion re-queries its direction and aborts
// the motion (hover) when it became unsafe; an optional goal distance ends the flight.
#include <optional>
#include <string>

#include "baseline_motion.hpp"
#include "control_output.hpp"
#include "evasion_balance.hpp"
#include "map_check.hpp"

namespace dfg::controller {

struct AutonomousSettings {
  Nanos period = from_millis(100);
  double forward_distance = 0.5, forward_speed = 0.5;  ///< m, m/s
  double evade_angle = 0.7853981633974483;             ///< rad (45 deg)
  double evade_distance = 0.5, evade_speed = 0.5;      ///< m, m/s (along the diagonal)
  double sidestep_distance = 0.25, sidestep_speed = 0.5;
  bool check_sidestep = true;
  bool check_during_motion = true;
  Side first_side = Side::kLeft;
  Nanos hold = from_seconds(1.0);  ///< hover after a fail-safe or when trapped
  Nanos settle = 0;                ///< hover between baseline motion and the decision
  double goal_distance = 0;        ///< m forward, 0: fly on forever
};

class AutonomousFlight {
 public:
  AutonomousFlight(AutonomousSettings s, BaselineMotion baseline);

  /// One control tick: the command to send now and the state to report.
  ControlOutput tick(Context& ctx, MapCheck& map);

  /// The next tick begins a new cycle (after a reset or a take-off).
  void restart();
  /// Drops the segment under way (the next tick decides anew); a halt stays.
  void interrupt() { seg_ = Segment{}; }
  /// Hover from the next tick on until restart() (the operator landed or stopped the drone).
  void halt(std::string why);
  /// Forward progress measured from the pose (replaces the open-loop estimate).
  void set_measured_progress(double metres) { measured_progress_ = metres; }
  /// Forward progress so far (m): measured when a pose was given, else commanded.
  double progress() const { return measured_progress_ ? *measured_progress_ : commanded_progress_; }
  const EvasionBalance& balance() const { return balance_; }

 private:
  struct Segment {
    enum class Kind { kNone, kBaseline, kSettle, kMotion, kHold } kind = Kind::kNone;
    double vx = 0, vy = 0;  ///< motion segments, m/s in Q
    double alpha = 0;       ///< direction of the motion, for monitoring
    int ticks_left = 0;
    StateReport state;
  };
  Segment next_segment(Context& ctx, MapCheck& map);
  Segment decide(Context& ctx, MapCheck& map);
  Segment motion(std::string name, double vx, double vy, double alpha, double distance,
                 double speed, StateReport state) const;
  Segment hold(StateReport state, Nanos duration) const;
  int ticks(double seconds) const;

  AutonomousSettings s_;
  BaselineMotion baseline_;
  EvasionBalance balance_;
  Segment seg_;
  bool halted_ = false;
  std::string halt_reason_;
  double commanded_progress_ = 0;
  std::optional<double> measured_progress_;
};

}  // namespace dfg::controller
