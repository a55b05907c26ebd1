#include "assisted_flight.hpp"

#include <algorithm>
#include <cmath>
#include <string>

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
  seen_.reset();
}

void AssistedFlight::age_memory(Nanos now, double alpha, double beta, double radius) {
  if (!seen_) return;
  const double ahead = std::max(seen_->ahead(), 0.1);
  // the angle between the two directions, on the unit sphere
  const double cos_angle = std::cos(beta) * std::cos(seen_->beta) * std::cos(alpha - seen_->alpha) +
                           std::sin(beta) * std::sin(seen_->beta);
  const double angle = std::acos(std::clamp(cos_angle, -1.0, 1.0));
  if (now - seen_->at > s_.obstacle_memory || angle > std::atan2(radius, ahead)) seen_.reset();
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
  const Nanos now = ctx.now();
  // what the last tick commanded was flown until now; this tick sets it again when it forwards
  if (seen_) seen_->travelled += last_speed_ * to_seconds(now - last_tick_);
  last_tick_ = now;
  last_speed_ = 0;
  if (bad_) {
    out.cmd = hover_command();
    out.state = {"hover_bad_input", Level::kWarning, "bad_input",
                 "invalid operator command: hovering until a valid one", 0};
    return out;
  }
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
  const double alpha = alpha_of(*c), beta = beta_of(*c);
  if (by_distance) {
    const QuerySettings& q = map.settings();
    age_memory(now, alpha, beta, q.mode == msg::MapQuery::Mode::kCorridor ? q.radius : q.width / 2);
  }
  // one cannot stop for what one does not look at: the check reaches the stopping distance
  const CheckResult r = map.check(ctx, alpha, beta, by_distance ? d_stop : 0.0);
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
  if (by_distance) {
    const bool found = !r.safe();
    // what a check finds replaces the memory, nearer or farther: a depth seen from nearer is
    // the better one, and a phantom cell seen once must not outweigh it. The memory stands in
    // only for checks that find nothing.
    if (found && s_.obstacle_memory > 0) seen_ = Seen{r.distance, 0.0, alpha, beta, now};
    const bool remembered = seen_ && !found;
    if (found || remembered) {
      const double ahead = remembered ? seen_->ahead() : r.distance;
      const std::string why =
          remembered ? fmt::format(
                           "obstacle seen {:.2f} m ahead {:.1f} s ago, {:.2f} m ahead by "
                           "the commanded motion since (this check found none: {})",
                           seen_->distance, to_seconds(now - seen_->at), ahead, r.reason)
                     : r.reason;
      const std::string cause = remembered ? "obstacle_remembered" : r.cause;
      if (ahead > d_stop) {
        // seen, but farther than the drone needs to stop: fly on, checked again next tick
        ctx.count("approaching");
        out.cmd = forward(*c);
        last_speed_ = speed;
        out.state = {"approach", Level::kWarning, cause,
                     fmt::format("{}: stopping at {:.2f} m (at {:.2f} m/s)", why, d_stop, speed),
                     r.hit_rate};
        return out;
      }
      ctx.count("alerts");
      if (remembered) ctx.count("remembered_stops");
      hold_ = StateReport{"hold_obstacle", Level::kAlert, cause,
                          fmt::format("{}: within the stopping distance {:.2f} m at {:.2f} m/s: "
                                      "hovering until reset",
                                      why, d_stop, speed),
                          r.hit_rate};
      out.cmd = hover_command();
      out.state = *hold_;
      return out;
    }
  } else if (!r.safe()) {
    ctx.count("alerts");
    hold_ = StateReport{"hold_obstacle", Level::kAlert, r.cause,
                        r.reason + ": hovering until reset", r.hit_rate};
    out.cmd = hover_command();
    out.state = *hold_;
    return out;
  }
  out.cmd = forward(*c);
  last_speed_ = speed;
  out.state = {"pass", Level::kInfo, "", r.reason, r.hit_rate};
  return out;
}

}  // namespace dfg::controller
