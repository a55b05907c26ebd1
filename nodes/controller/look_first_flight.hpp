#pragma once
// LookFirstFlight: an autonomous flight that only ever flies where its camera looks (beyond the
// thesis' figure 5.10, whose evasions at +-45 and +-90 deg go where the +-29.5 deg camera has
// never looked).
//
// Every control tick it decides anew from one check of the map:
//
//   facing the heading it wants (within yaw_tolerance)?
//     no  -> turn towards it (yaw only, no translation), baseline motion on; the heading is
//            checked on the way, and one the map finds blocked is given up at once
//     yes -> check straight ahead (unknown space counts as unsafe):
//              free     -> fly forward (baseline motion on while flying, if cruise_baseline)
//              unknown  -> hover with the baseline motion ("looking") until the map has seen
//                          it, at most look_s; then it counts as blocked
//              obstacle -> blocked: pick the next heading
//
// Headings are relative to the goal heading (the camera's initial viewing direction), in steps
// of turn_step up to +-max_turn, the one nearest the goal first and, between the two sides, the
// one evaded less often. A heading the map already knows to be blocked (an occupied cell in it,
// though the camera does not look there now) is skipped without turning; every other candidate
// is turned to and looked at before the drone moves. After detour_distance on a heading off the
// goal it tries the headings nearer the goal again, so that it turns back once past the
// obstacle; what it evaded stays in the map, so the check keeps the body radius plus margin
// clear of it on the way back. No heading left: hover, alert ("trapped"), and after hold_s
// start over from the goal heading.
//
// Fail-safe as the thesis' flight: a check without a usable answer hovers for hold_s (with
// the baseline motion when the map is stale or empty, which gives it key images; without when
// the map could not be asked). No heading estimate yet: hover.
#include <optional>
#include <string>
#include <vector>

#include "baseline_motion.hpp"
#include "control_output.hpp"
#include "evasion_balance.hpp"
#include "map_check.hpp"

namespace dfg::controller {

struct LookFirstSettings {
  Nanos period = from_millis(100);
  double cruise_speed = 0.5;                   ///< m/s forward, along the camera's heading
  bool cruise_baseline = true;                 ///< baseline motion while flying, too
  double yaw_rate_max = 0.7853981633974483;    ///< rad/s (45 deg/s)
  double yaw_gain = 2.0;                       ///< 1/s: yaw rate = gain * heading error
  double yaw_tolerance = 0.08726646259971647;  ///< rad (5 deg): facing the heading
  double turn_step = 0.5235987755982988;       ///< rad (30 deg) between candidate headings
  double max_turn = 1.5707963267948966;        ///< rad (90 deg) off the goal heading at most
  Nanos look = from_seconds(3.0);              ///< hover while ahead is unknown, at most
  double detour_distance = 0.75;               ///< m on a detour before trying nearer the goal
  Side first_side = Side::kLeft;
  Nanos hold = from_seconds(1.0);  ///< hover after a fail-safe or when trapped
  double goal_distance = 0;        ///< m forward, 0: fly on forever
};

class LookFirstFlight {
 public:
  LookFirstFlight(LookFirstSettings s, BaselineMotion baseline);

  /// One control tick: the command to send now and the state to report.
  ControlOutput tick(Context& ctx, MapCheck& map);

  /// The camera's heading (rad, positive left) relative to the goal heading, from the pose.
  void set_heading(double rad) { heading_ = rad; }
  /// Forward progress measured from the pose (replaces the open-loop estimate).
  void set_measured_progress(double metres) { measured_progress_ = metres; }
  double progress() const { return measured_progress_ ? *measured_progress_ : commanded_progress_; }

  /// Starts over from the goal heading (after a reset or a take-off).
  void restart();
  /// Drops what is under way (a hold, a look); the next tick decides anew. A halt stays.
  void interrupt();
  /// Hover from the next tick on until restart() (the operator landed or stopped the drone).
  void halt(std::string why);

 private:
  ControlOutput hover(StateReport state, bool baseline);
  ControlOutput turn(double error, StateReport state);
  ControlOutput fly(double error, const CheckResult& r);
  /// A check without a usable answer: hover for hold_s (baseline motion unless the map could
  /// not be asked at all).
  ControlOutput failsafe_hold(const CheckResult& r);
  /// The forward check found the heading blocked: the next one, or trapped.
  ControlOutput replan(Context& ctx, MapCheck& map, const CheckResult& why);
  /// The candidate headings, nearest the goal first.
  std::vector<double> candidates() const;
  bool is_blocked(double heading) const;
  void set_target(double heading);
  int ticks(Nanos d) const;

  LookFirstSettings s_;
  BaselineMotion baseline_;
  EvasionBalance balance_;
  std::optional<double> heading_;
  double target_ = 0;
  std::vector<double> blocked_;  ///< headings found blocked since the drone last moved on
  double travelled_ = 0;         ///< m flown forward in all
  double travelled_at_target_ = 0, travelled_at_block_ = 0;
  int look_ticks_ = 0;
  int hold_ticks_ = 0;
  bool hold_baseline_ = false;
  StateReport hold_state_;
  bool halted_ = false;
  std::string halt_reason_;
  double commanded_progress_ = 0;
  std::optional<double> measured_progress_;
};

}  // namespace dfg::controller
