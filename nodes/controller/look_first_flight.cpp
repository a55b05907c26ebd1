#include "look_first_flight.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace dfg::controller {

namespace {
using Level = msg::ControllerState::Level;
constexpr double kRadToDeg = 180.0 / M_PI;

StateReport report(std::string state, Level level, std::string cause, std::string reason,
                   double hr = 0) {
  return StateReport{std::move(state), level, std::move(cause), std::move(reason), hr};
}

double wrap_pi(double a) { return std::remainder(a, 2 * M_PI); }

// A cause of a fail-safe that the baseline motion cannot mend: the map could not be asked.
bool link_cause(const std::string& c) {
  return c == "timeout" || c == "unavailable" || c == "server_error" || c == "bad_reply";
}
}  // namespace

LookFirstFlight::LookFirstFlight(LookFirstSettings s, BaselineMotion baseline)
    : s_(s), baseline_(baseline), balance_(s.first_side) {}

int LookFirstFlight::ticks(Nanos d) const {
  return std::max(1, static_cast<int>(std::lround(to_seconds(d) / to_seconds(s_.period))));
}

void LookFirstFlight::restart() {
  interrupt();
  halted_ = false;
  set_target(0.0);
  blocked_.clear();
}

void LookFirstFlight::interrupt() {
  hold_ticks_ = 0;
  look_ticks_ = 0;
}

void LookFirstFlight::halt(std::string why) {
  halted_ = true;
  halt_reason_ = std::move(why);
  interrupt();
}

void LookFirstFlight::set_target(double heading) {
  target_ = heading;
  travelled_at_target_ = travelled_;
  look_ticks_ = 0;
}

std::vector<double> LookFirstFlight::candidates() const {
  std::vector<double> c{0.0};
  const auto order = balance_.order();
  const int n = static_cast<int>(std::floor(s_.max_turn / s_.turn_step + 1e-9));
  for (int k = 1; k <= n; ++k)
    for (Side side : order) c.push_back(sign_of(side) * k * s_.turn_step);
  return c;
}

bool LookFirstFlight::is_blocked(double heading) const {
  return std::any_of(blocked_.begin(), blocked_.end(),
                     [&](double b) { return std::abs(b - heading) < 1e-6; });
}

ControlOutput LookFirstFlight::hover(StateReport state, bool baseline) {
  ControlOutput out;
  out.cmd = hover_command();
  if (baseline && baseline_.enabled()) {
    // hold position but for the baseline motion: the depth estimate needs the parallax
    out.cmd.hover = false;
    baseline_.add_next_to(out.cmd);
  }
  out.state = std::move(state);
  return out;
}

ControlOutput LookFirstFlight::turn(double error, StateReport state) {
  ControlOutput out = hover(std::move(state), true);
  out.cmd.hover = false;
  out.cmd.yaw_rate = std::clamp(s_.yaw_gain * error, -s_.yaw_rate_max, s_.yaw_rate_max);
  return out;
}

ControlOutput LookFirstFlight::fly(double error, const CheckResult& r) {
  ControlOutput out;
  out.cmd.vx = s_.cruise_speed;
  if (s_.cruise_baseline) baseline_.add_next_to(out.cmd);
  out.cmd.yaw_rate = std::clamp(s_.yaw_gain * error, -s_.yaw_rate_max, s_.yaw_rate_max);
  const double dt = to_seconds(s_.period);
  travelled_ += s_.cruise_speed * dt;
  commanded_progress_ += s_.cruise_speed * dt * std::cos(heading_.value_or(0.0));
  const std::string name = std::abs(target_) < 1e-6 ? "forward"
                           : target_ > 0            ? "detour_left"
                                                    : "detour_right";
  out.state = report(name, Level::kInfo, "", r.reason, r.hit_rate);
  return out;
}

ControlOutput LookFirstFlight::failsafe_hold(const CheckResult& r) {
  hold_ticks_ = ticks(s_.hold) - 1;  // this tick is the first of the hold
  hold_baseline_ = !link_cause(r.cause);
  hold_state_ = report("hover_failsafe", Level::kWarning, r.cause, r.reason, r.hit_rate);
  return hover(hold_state_, hold_baseline_);
}

ControlOutput LookFirstFlight::replan(Context& ctx, MapCheck& map, const CheckResult& why) {
  if (!is_blocked(target_)) blocked_.push_back(target_);
  travelled_at_block_ = travelled_;
  const double heading = heading_.value_or(0.0);
  for (double c : candidates()) {
    if (is_blocked(c)) continue;
    // Known blocked (the map holds an occupied cell there): no need to turn and look.
    const CheckResult r = map.check(ctx, wrap_pi(c - heading), 0.0);
    if (r.verdict == Verdict::kFailsafe) return failsafe_hold(r);
    if (r.cause == "obstacle") {
      blocked_.push_back(c);
      continue;
    }
    if (std::abs(c) > 1e-6 && std::abs(target_) < 1e-6)
      balance_.evaded(c > 0 ? Side::kLeft : Side::kRight);
    set_target(c);
    return turn(wrap_pi(c - heading),
                report("turning", Level::kInfo, why.cause,
                       fmt::format("{}; turning to {:.0f} deg off the goal heading to look there",
                                   why.reason, c * kRadToDeg),
                       why.hit_rate));
  }
  // nothing left: hover, then start over from the goal heading
  hold_ticks_ = ticks(s_.hold) - 1;
  hold_baseline_ = true;
  hold_state_ = report("trapped", Level::kAlert, why.cause,
                       fmt::format("{}; every heading within +-{:.0f} deg blocked: hovering",
                                   why.reason, s_.max_turn * kRadToDeg),
                       why.hit_rate);
  blocked_.clear();
  set_target(0.0);
  return hover(hold_state_, hold_baseline_);
}

ControlOutput LookFirstFlight::tick(Context& ctx, MapCheck& map) {
  if (halted_) return hover(report("halted", Level::kInfo, "", halt_reason_), false);
  if (s_.goal_distance > 0 && progress() >= s_.goal_distance - 1e-9)
    return hover(report("goal_reached", Level::kInfo, "",
                        fmt::format("flew {:.2f} m forward (goal {:.2f} m): hovering", progress(),
                                    s_.goal_distance)),
                 false);
  if (!heading_)
    return hover(
        report("waiting_for_pose", Level::kInfo, "", "no pose yet: the heading is not known"),
        false);
  if (hold_ticks_ > 0) {
    --hold_ticks_;
    return hover(hold_state_, hold_baseline_);
  }
  // Moved on far enough since the last block: the blocked headings are worth another look.
  if (!blocked_.empty() && travelled_ - travelled_at_block_ >= s_.detour_distance) blocked_.clear();

  const double error = wrap_pi(target_ - *heading_);
  if (std::abs(error) > s_.yaw_tolerance) {
    // While it turns, the heading it turns to is checked every tick too: the map may learn
    // there is an obstacle before the camera faces it (then the next heading at once), and a
    // map that cannot answer stops the turn.
    const CheckResult r = map.check(ctx, error, 0.0);
    if (r.verdict == Verdict::kFailsafe) return failsafe_hold(r);
    if (r.cause == "obstacle") return replan(ctx, map, r);
    return turn(error, report("turning", Level::kInfo, "",
                              fmt::format("turning to {:.0f} deg off the goal heading (at {:.0f})",
                                          target_ * kRadToDeg, *heading_ * kRadToDeg)));
  }

  // On a detour, once far enough along it: the headings nearer the goal first, if the map does
  // not already know them blocked. (The check is the same as replan's screening.)
  if (std::abs(target_) > 1e-6 && travelled_ - travelled_at_target_ >= s_.detour_distance) {
    for (double c : candidates()) {
      if (std::abs(c) >= std::abs(target_) - 1e-6) break;
      if (is_blocked(c)) continue;
      const CheckResult r = map.check(ctx, wrap_pi(c - *heading_), 0.0);
      if (r.verdict == Verdict::kFailsafe) break;  // the forward check below will say so
      if (r.cause == "obstacle") continue;
      set_target(c);
      return turn(wrap_pi(c - *heading_),
                  report("turning", Level::kInfo, "",
                         fmt::format("{:.2f} m on the detour: turning to {:.0f} deg off the goal "
                                     "heading to look there",
                                     s_.detour_distance, c * kRadToDeg)));
    }
    travelled_at_target_ = travelled_;  // none: stay on the detour for another stretch
  }

  const CheckResult r = map.check(ctx, error, 0.0);
  if (r.verdict == Verdict::kFailsafe) return failsafe_hold(r);
  if (r.safe()) {
    look_ticks_ = 0;
    return fly(error, r);
  }
  if (r.cause == "unknown" && look_ticks_ < ticks(s_.look)) {
    ++look_ticks_;
    return hover(
        report("looking", Level::kInfo, "unknown",
               fmt::format("{}; hovering with the baseline motion until the map has "
                           "seen it ({:.1f} of {:.1f} s)",
                           r.reason, look_ticks_ * to_seconds(s_.period), to_seconds(s_.look))),
        true);
  }
  return replan(ctx, map, r);
}

}  // namespace dfg::controller
