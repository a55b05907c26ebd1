#include "autonomous_flight.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace dfg::controller {

namespace {
using Level = msg::ControllerState::Level;
constexpr double kSideways = M_PI / 2;  // sidestep check direction

StateReport report(std::string state, Level level, std::string cause, std::string reason,
                   double hr = 0) {
  return StateReport{std::move(state), level, std::move(cause), std::move(reason), hr};
}
StateReport failsafe_report(const CheckResult& r) {
  return report("hover_failsafe", Level::kWarning, r.cause, r.reason, r.hit_rate);
}
}  // namespace

AutonomousFlight::AutonomousFlight(AutonomousSettings s, BaselineMotion baseline)
    : s_(s), baseline_(baseline), balance_(s.first_side) {}

int AutonomousFlight::ticks(double seconds) const {
  return std::max(1, static_cast<int>(std::lround(seconds / to_seconds(s_.period))));
}

void AutonomousFlight::restart() {
  seg_ = Segment{};
  halted_ = false;
}

void AutonomousFlight::halt(std::string why) {
  halted_ = true;
  halt_reason_ = std::move(why);
  seg_ = Segment{};
}

AutonomousFlight::Segment AutonomousFlight::motion(std::string name, double vx, double vy,
                                                   double alpha, double distance, double speed,
                                                   StateReport state) const {
  Segment g;
  g.kind = Segment::Kind::kMotion;
  g.vx = vx;
  g.vy = vy;
  g.alpha = alpha;
  g.ticks_left = ticks(distance / speed);
  g.state = std::move(state);
  g.state.state = std::move(name);
  return g;
}

AutonomousFlight::Segment AutonomousFlight::hold(StateReport state, Nanos duration) const {
  Segment g;
  g.kind = Segment::Kind::kHold;
  g.ticks_left = ticks(to_seconds(duration));
  g.state = std::move(state);
  return g;
}

AutonomousFlight::Segment AutonomousFlight::next_segment(Context& ctx, MapCheck& map) {
  using K = Segment::Kind;
  const K after = seg_.kind;
  // A fail-safe because the map could not be asked (no reply, no server, a bad reply) goes on
  // hovering and asks again after each hold: baseline motion would move the drone without any
  // collision check and cannot bring the link back. (A stale or empty map, the other fail-safe
  // causes, does need new key images: the baseline motion follows as after any other hold.)
  const std::string& cause = seg_.state.cause;
  if (after == K::kHold && seg_.state.state == "hover_failsafe" &&
      (cause == "timeout" || cause == "unavailable" || cause == "server_error" ||
       cause == "bad_reply"))
    return decide(ctx, map);
  if ((after == K::kNone || after == K::kMotion || after == K::kHold) && baseline_.enabled()) {
    Segment g;
    g.kind = K::kBaseline;
    g.ticks_left = baseline_.cycle_ticks();
    g.state = report("baseline", Level::kInfo, "", "up-and-down baseline motion for key images");
    baseline_.restart();
    return g;
  }
  if (after != K::kSettle && s_.settle > 0) {
    Segment g;
    g.kind = K::kSettle;
    g.ticks_left = ticks(to_seconds(s_.settle));
    g.state = report("settle", Level::kInfo, "", "hovering until the map has the last key image");
    return g;
  }
  return decide(ctx, map);
}

AutonomousFlight::Segment AutonomousFlight::decide(Context& ctx, MapCheck& map) {
  const CheckResult fwd = map.check(ctx, 0.0, 0.0);
  if (fwd.verdict == Verdict::kFailsafe) return hold(failsafe_report(fwd), s_.hold);
  if (fwd.safe())
    return motion("forward", s_.forward_speed, 0.0, 0.0, s_.forward_distance, s_.forward_speed,
                  report("", Level::kInfo, "", fwd.reason, fwd.hit_rate));

  const auto order = balance_.order();
  const double c = std::cos(s_.evade_angle), sn = std::sin(s_.evade_angle);
  for (Side side : order) {
    const double alpha = sign_of(side) * s_.evade_angle;
    const CheckResult r = map.check(ctx, alpha, 0.0);
    if (r.verdict == Verdict::kFailsafe) return hold(failsafe_report(r), s_.hold);
    if (r.safe()) {
      balance_.evaded(side);
      return motion(std::string("evade_") + name_of(side), s_.evade_speed * c,
                    sign_of(side) * s_.evade_speed * sn, alpha, s_.evade_distance, s_.evade_speed,
                    report("", Level::kInfo, "obstacle",
                           fmt::format("forward blocked (HR {:.2f}); {}", fwd.hit_rate, r.reason),
                           fwd.hit_rate));
    }
  }

  auto sidestep = [&](Side side, std::string why) {
    return motion(std::string("sidestep_") + name_of(side), 0.0, sign_of(side) * s_.sidestep_speed,
                  sign_of(side) * kSideways, s_.sidestep_distance, s_.sidestep_speed,
                  report("", Level::kWarning, "obstacle", std::move(why), fwd.hit_rate));
  };
  const std::string blocked = fmt::format("forward and +-{:.0f} deg blocked (forward HR {:.2f})",
                                          s_.evade_angle * 180.0 / M_PI, fwd.hit_rate);
  if (!s_.check_sidestep) return sidestep(order[0], blocked);
  for (Side side : order) {
    const CheckResult r = map.check(ctx, sign_of(side) * kSideways, 0.0);
    if (r.verdict == Verdict::kFailsafe) return hold(failsafe_report(r), s_.hold);
    if (r.safe()) return sidestep(side, blocked + "; " + r.reason);
  }
  return hold(report("trapped", Level::kAlert, "obstacle",
                     blocked + "; both sides blocked too: hovering", fwd.hit_rate),
              s_.hold);
}

ControlOutput AutonomousFlight::tick(Context& ctx, MapCheck& map) {
  using K = Segment::Kind;
  ControlOutput out;
  if (halted_) {
    out.cmd = hover_command();
    out.state = report("halted", Level::kInfo, "", halt_reason_);
    return out;
  }
  if (s_.goal_distance > 0 && progress() >= s_.goal_distance - 1e-9) {
    out.cmd = hover_command();
    out.state = report("goal_reached", Level::kInfo, "",
                       fmt::format("flew {:.2f} m forward (goal {:.2f} m): hovering", progress(),
                                   s_.goal_distance));
    return out;
  }

  if (seg_.kind == K::kNone || seg_.ticks_left <= 0) {
    seg_ = next_segment(ctx, map);
  } else if (seg_.kind == K::kMotion && s_.check_during_motion) {
    // the first tick of a motion was checked by the decision; later ticks re-check the way
    const CheckResult r = map.check(ctx, seg_.alpha, 0.0);
    if (r.verdict == Verdict::kFailsafe) {
      seg_ = hold(failsafe_report(r), s_.hold);
    } else if (!r.safe()) {
      seg_ = hold(report("abort", Level::kWarning, r.cause,
                         seg_.state.state + " aborted: " + r.reason, r.hit_rate),
                  0);
    }
  }

  switch (seg_.kind) {
    case K::kBaseline:
      baseline_.add_next_to(out.cmd);
      break;
    case K::kMotion:
      out.cmd.vx = seg_.vx;
      out.cmd.vy = seg_.vy;
      commanded_progress_ += seg_.vx * to_seconds(s_.period);
      break;
    case K::kSettle:
    case K::kHold:
    case K::kNone:
      out.cmd = hover_command();
      break;
  }
  --seg_.ticks_left;
  out.state = seg_.state;
  return out;
}

}  // namespace dfg::controller
