#include "assisted_flight.hpp"

#include <cmath>

#include <fmt/format.h>

namespace dfg::controller {

namespace {
using Level = msg::ControllerState::Level;
}

double AssistedFlight::alpha_of(const msg::VelocityCommand& c) { return std::atan2(c.vy, c.vx); }
double AssistedFlight::beta_of(const msg::VelocityCommand& c) {
  return std::atan2(c.vz, std::hypot(c.vx, c.vy));
}

void AssistedFlight::command(const msg::VelocityCommand& c, Nanos now) {
  latest_ = Received{c, now};
  bad_ = false;
}

void AssistedFlight::bad_command() {
  latest_.reset();
  bad_ = true;
}

void AssistedFlight::reset() {
  hold_.reset();
  latest_.reset();
}

// The operator's command as the drone gets it: with the baseline motion, without its own stamp.
msg::VelocityCommand AssistedFlight::forward(const msg::VelocityCommand& c) {
  msg::VelocityCommand out = c;
  out.stamp = 0;
  out.seq = 0;
  out.action = msg::VelocityCommand::Action::kNone;
  baseline_.add_next_to(out);
  return out;
}

ControlOutput AssistedFlight::tick(Context& ctx, MapCheck& map) {
  ControlOutput out;
  if (hold_) {
    out.cmd = hover_command();
    out.state = *hold_;
    return out;
  }
  if (bad_) {
    out.cmd = hover_command();
    out.state = {"hover_bad_input", Level::kWarning, "bad_input",
                 "invalid operator command: hovering until a valid one", 0};
    return out;
  }
  const Nanos now = ctx.now();
  const bool fresh =
      latest_ && (s_.operator_timeout <= 0 || now - latest_->at <= s_.operator_timeout);
  if (fresh && latest_->cmd.hover) {
    out.cmd = hover_command();
    out.state = {"hover", Level::kInfo, "operator", "operator commands hover", 0};
    return out;
  }
  const msg::VelocityCommand* c = fresh ? &latest_->cmd : nullptr;
  const double speed = c ? std::sqrt(c->vx * c->vx + c->vy * c->vy + c->vz * c->vz) : 0.0;

  if (!c || speed < s_.min_speed) {
    // nothing to check: hold position, keep the baseline motion going
    out.cmd.yaw_rate = c ? c->yaw_rate : 0.0;
    baseline_.add_next_to(out.cmd);
    out.cmd.hover = out.cmd.vy == 0.0 && out.cmd.vz == 0.0 && out.cmd.yaw_rate == 0.0;
    if (!latest_)
      out.state = {"idle", Level::kInfo, "no_command", "no operator command", 0};
    else if (!fresh)
      out.state = {"idle", Level::kWarning, "operator_timeout",
                   fmt::format("operator command older than {:.2f} s: holding position",
                               to_seconds(s_.operator_timeout)),
                   0};
    else
      out.state = {"idle", Level::kInfo, "zero_command", "operator commands no motion", 0};
    return out;
  }

  const bool by_distance = s_.stop == StopRule::kDistance;
  const double d_stop = s_.stop_distance(speed);
  // one cannot stop for what one does not look at: the check reaches the stopping distance
  const CheckResult r = map.check(ctx, alpha_of(*c), beta_of(*c), by_distance ? d_stop : 0.0);
  if (r.verdict == Verdict::kFailsafe) {
    out.cmd = hover_command();
    out.state = {"hover_failsafe", Level::kWarning, r.cause, r.reason, r.hit_rate};
    return out;
  }
  if (!r.safe() && r.cause == "unknown") {
    // unexplored is not an obstacle: hover while it lasts, no latched alert (a reset would
    // only clear the map and make it more unknown)
    out.cmd = hover_command();
    out.state = {"hover_unknown", Level::kWarning, r.cause, r.reason, r.hit_rate};
    return out;
  }
  if (!r.safe() && by_distance && r.distance > d_stop) {
    // seen, but farther than the drone needs to stop: fly on, checked again next tick
    ctx.count("approaching");
    out.cmd = forward(*c);
    out.state = {"approach", Level::kWarning, r.cause,
                 fmt::format("{}: stopping at {:.2f} m (at {:.2f} m/s)", r.reason, d_stop, speed),
                 r.hit_rate};
    return out;
  }
  if (!r.safe()) {
    ctx.count("alerts");
    hold_ = StateReport{
        "hold_obstacle", Level::kAlert, r.cause,
        by_distance ? fmt::format("{}: within the stopping distance {:.2f} m at {:.2f} m/s: "
                                  "hovering until reset",
                                  r.reason, d_stop, speed)
                    : r.reason + ": hovering until reset",
        r.hit_rate};
    out.cmd = hover_command();
    out.state = *hold_;
    return out;
  }
  out.cmd = forward(*c);
  out.state = {"pass", Level::kInfo, "", r.reason, r.hit_rate};
  return out;
}

}  // namespace dfg::controller
