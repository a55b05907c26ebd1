#include "controller.hpp"

#include <cmath>

#include <fmt/format.h>
#include <spdlog/logger.h>

namespace dfg::controller {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
using Level = msg::ControllerState::Level;

bool finite(const msg::VelocityCommand& c) {
  return std::isfinite(c.vx) && std::isfinite(c.vy) && std::isfinite(c.vz) &&
         std::isfinite(c.yaw_rate);
}
bool finite(const msg::Pose& p) {
  for (double v : p.T.R)
    if (!std::isfinite(v)) return false;
  return std::isfinite(p.T.t.x) && std::isfinite(p.T.t.y) && std::isfinite(p.T.t.z);
}

QuerySettings query_settings(const Params& p) {
  QuerySettings s;
  s.hr_max = p.get<double>("hr_max");
  s.d_crit = p.get<double>("d_crit");
  s.width = p.get<double>("rect_width");
  s.height = p.get<double>("rect_height");
  s.mode = p.get<std::string>("check") == "corridor" ? msg::MapQuery::Mode::kCorridor
                                                     : msg::MapQuery::Mode::kRectangle;
  s.radius = p.get<double>("body_radius") + p.get<double>("clearance_margin");
  s.min_observations = static_cast<int>(p.get<std::int64_t>("corridor_min_observations"));
  s.min_cells = static_cast<int>(p.get<std::int64_t>("corridor_min_cells"));
  // look_first moves only into space its camera has seen: unknown space is always unsafe there
  s.unknown_is_unsafe =
      p.get<bool>("unknown_is_unsafe") || p.get<std::string>("mode") == "look_first";
  s.unknown_from = p.get<double>("unknown_from");
  s.unknown_rate_max = p.get<double>("unknown_rate_max");
  s.timeout = from_seconds(p.get<double>("query_timeout_s"));
  s.max_map_age = from_seconds(p.get<double>("max_map_age_s"));
  s.max_empty = from_seconds(p.get<double>("max_empty_s"));
  return s;
}
}  // namespace

void Controller::declare(Contract& c) {
  c.doc(
      "Reactive controller (thesis 5.2): autonomous forward flight with evasion, or assisted "
      "flight "
      "gating operator commands by map queries; hovers when the map cannot vouch for a motion");
  c.client<msg::MapQuery, msg::MapQueryResult>("map", "collision-check service (query_server)");
  c.input<msg::Pose>("pose", "camera pose in W; gives the forward progress for goal_distance")
      .make_optional();
  c.input<msg::VelocityCommand>("operator_cmd", "operator velocity commands in Q (assisted mode)")
      .make_optional();
  c.input<msg::Trigger>("reset", "operator reset: releases the hold, clears the map")
      .make_optional();
  c.output<msg::VelocityCommand>("cmd",
                                 "velocity command for the drone, in Q (x front, y left, z up)");
  c.output<msg::ControllerState>("state",
                                 "what the controller does and why (alerts), on every change");
  c.output<msg::Trigger>("map_reset", "forwarded reset for the map node");
  c.output<msg::MapQueryResult>(
      "check",
      "every collision-check reply the controller judged, as received (map_age: how old the map "
      "its decision was based on was); none for a query that got no reply");

  c.param<std::string>("mode", "autonomous",
                       "autonomous (thesis 5.2.1), assisted (5.2.2), or look_first (autonomous: "
                       "turns to a heading and looks before it flies there, every tick)")
      .one_of({"autonomous", "assisted", "look_first"});
  c.param<double>("control_period_s", 0.1, "control tick period").range(0.001, 10.0);
  // map query (thesis 5.1, table 6.2)
  c.param<double>("hr_max", 0.1, "a direction is safe when its hit rate is below this")
      .range(0.0, 1.0);
  c.param<double>("d_crit", 2.0, "critical distance of the query (m)").range(0.05, 100.0);
  c.param<double>("rect_width", 1.0, "collision-check rectangle width (m)").range(0.01, 100.0);
  c.param<double>("rect_height", 0.5, "collision-check rectangle height (m)").range(0.01, 100.0);
  c.param<std::string>("check", "rectangle",
                       "rectangle: the thesis' rays and hit rate; corridor: every map cell the "
                       "body sweeps towards the direction, one occupied cell blocks it")
      .one_of({"rectangle", "corridor"});
  c.param<double>("body_radius", 0.25, "corridor: the drone's radius (m)").range(0.01, 10.0);
  c.param<double>("clearance_margin", 0.1, "corridor: added to body_radius (m)").range(0.0, 10.0);
  c.param<int>("corridor_min_observations", 1,
               "corridor: an occupied cell blocks when the map's log-odds of it amounts to at "
               "least this many hits")
      .range(1, 1000);
  c.param<int>("corridor_min_cells", 1,
               "corridor: how many occupied cells block it (a pole or a cable fills several; "
               "a lone phantom point one)")
      .range(1, 100000);
  c.param<bool>("unknown_is_unsafe", false,
                "ask for unexplored rays (corridor: cells) and treat them as unsafe");
  c.param<double>("unknown_rate_max", 0.1,
                  "with unknown_is_unsafe: unsafe when unknown_rate >= this")
      .range(0.0, 1.0);
  c.param<double>("unknown_from", 0.9,
                  "with unknown_is_unsafe: unexplored space nearer than this is not counted (m; "
                  "the camera cannot see the edges of the drone's width closer by; 0: all)")
      .range(0.0, 100.0);
  // fail-safe (beyond the thesis)
  c.param<double>("query_timeout_s", 0.05, "map query deadline; no reply in time: hover")
      .range(0.0001, 10.0);
  c.param<double>("max_map_age_s", 3.0, "hover when the map's newest cloud is older than this (s)")
      .range(0.0, 1e6);
  c.param<double>("max_empty_s", 5.0, "hover when the map stayed empty longer than this (s)")
      .range(0.0, 1e6);
  c.param<double>("hold_s", 1.0,
                  "autonomous: hover this long after a fail-safe or when trapped (s)")
      .range(0.0, 600.0);
  // baseline motion (thesis 5.2.1, 5.2.2; 6.6: +-0.2 m at about 0.5 m/s)
  c.param<double>("baseline_amplitude", 0.2,
                  "deviation of the baseline motion along its axis, +- (m); 0: off")
      .range(0.0, 10.0);
  c.param<double>("baseline_speed", 0.5, "speed of the baseline motion along its axis (m/s)")
      .range(0.01, 10.0);
  c.param<double>("baseline_axis_deg", 0.0,
                  "axis of the baseline motion from the vertical towards the drone's left "
                  "(deg): 0 up and down (thesis), 90 side to side; tilted, edges of every "
                  "orientation get parallax")
      .range(-90.0, 90.0);
  c.param<bool>("assisted_baseline", true,
                "assisted: add the baseline motion to the operator's commands");
  // autonomous motion steps (open loop: fixed speed for distance/speed seconds)
  c.param<double>("forward_distance", 0.5, "forward step (m)").range(0.01, 100.0);
  c.param<double>("forward_speed", 0.5, "forward speed (m/s)").range(0.01, 10.0);
  c.param<double>("evade_angle_deg", 45.0, "evasion direction off forward (deg)").range(1.0, 89.0);
  c.param<double>("evade_distance", 0.5, "evasion step along the diagonal (m)").range(0.01, 100.0);
  c.param<double>("evade_speed", 0.5, "evasion speed (m/s)").range(0.01, 10.0);
  c.param<double>("sidestep_distance", 0.25,
                  "sideways step when forward and both diagonals are blocked (m)")
      .range(0.01, 100.0);
  c.param<double>("sidestep_speed", 0.5, "sideways speed (m/s)").range(0.01, 10.0);
  c.param<bool>("check_sidestep", true,
                "query +-90 deg before a sideways step; none free: hover (trapped)");
  c.param<bool>("check_during_motion", true,
                "re-query the direction of a horizontal motion every tick; abort when unsafe");
  c.param<std::string>("first_side", "left",
                       "side tried first while both were evaded equally often")
      .one_of({"left", "right"});
  c.param<double>("settle_s", 0.0, "autonomous: hover between baseline motion and decision (s)")
      .range(0.0, 10.0);
  c.param<double>("goal_distance", 0.0, "autonomous: hover once this far forward (m); 0: never")
      .range(0.0, 1e6);
  // look_first (forward_speed is its cruise speed, hold_s, first_side, goal_distance as above)
  c.param<bool>("cruise_baseline", true,
                "look_first: the baseline motion goes on while flying forward (else only while "
                "hovering and turning)");
  c.param<double>("yaw_rate_max_deg", 45.0, "look_first: fastest turn (deg/s)").range(1.0, 360.0);
  c.param<double>("yaw_gain", 2.0, "look_first: yaw rate per heading error (1/s)").range(0.1, 20.0);
  c.param<double>("yaw_tolerance_deg", 5.0,
                  "look_first: facing a heading within this; no check before (deg)")
      .range(0.1, 45.0);
  c.param<double>("turn_step_deg", 30.0, "look_first: between candidate headings (deg)")
      .range(1.0, 90.0);
  c.param<double>("max_turn_deg", 90.0, "look_first: farthest candidate off the goal (deg)")
      .range(0.0, 180.0);
  c.param<double>("look_s", 3.0,
                  "look_first: hover with the baseline motion at most this long while the way "
                  "ahead is unexplored; then it counts as blocked (s)")
      .range(0.0, 60.0);
  c.param<double>("detour_distance", 0.75,
                  "look_first: flown on a detour before the headings nearer the goal are tried "
                  "again, and before blocked headings are (m)")
      .range(0.01, 100.0);
  // assisted
  c.param<double>("operator_timeout_s", 0.5,
                  "assisted: an operator command older than this is void (s); 0: never")
      .range(0.0, 600.0);
  c.param<double>("min_speed", 0.05, "assisted: commands slower than this are no motion (m/s)")
      .range(0.0, 10.0);
  c.param<std::string>(
       "stop", "first_hit",
       "assisted: first_hit (the thesis: at the first check that finds an obstacle "
       "within d_crit) or distance (once it is within the stopping distance "
       "stop_standoff + v * (stop_latency_s + velocity_tau_s), flying on until then)")
      .one_of({"first_hit", "distance"});
  c.param<double>("stop_standoff", 1.2,
                  "assisted, stop: distance: where the drone is to come to rest (m, camera to "
                  "obstacle)")
      .range(0.0, 50.0);
  c.param<double>("stop_latency_s", 0.2,
                  "assisted, stop: distance: from a check to the command's effect plus one "
                  "control period (s)")
      .range(0.0, 10.0);
  c.param<double>("velocity_tau_s", 0.4,
                  "assisted, stop: distance: the drone's velocity lag (s); braking from v covers "
                  "v * tau")
      .range(0.0, 10.0);
  c.param<double>("obstacle_memory_s", 0.0,
                  "assisted, stop: distance: how long an obstacle a check found is kept, brought "
                  "nearer by the commanded motion, when later checks in its direction lose it "
                  "(s); 0: every check stands alone")
      .range(0.0, 60.0);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name :
       {"alerts", "approaching", "dropped_nan", "dropped_nan_pose", "dropped_out_of_order",
        "failsafe_bad_reply", "failsafe_map_age", "failsafe_map_empty", "failsafe_map_lost",
        "failsafe_pose_late", "failsafe_timeout", "failsafe_unavailable", "forwarded_actions",
        "ignored_operator_cmd", "queries", "remembered_stops", "resets"})
    c.counter(name);
}

Controller::Controller(const Params& p)
    : autonomous_(p.get<std::string>("mode") != "assisted"),
      period_(from_seconds(p.get<double>("control_period_s"))),
      map_(query_settings(p)) {
  const double amplitude = p.get<double>("baseline_amplitude");
  const double vb = p.get<double>("baseline_speed");
  const double axis = p.get<double>("baseline_axis_deg");
  constexpr double deg = kDegToRad;
  if (p.get<std::string>("mode") == "look_first") {
    LookFirstSettings s;
    s.period = period_;
    s.cruise_speed = p.get<double>("forward_speed");
    s.cruise_baseline = p.get<bool>("cruise_baseline");
    s.yaw_rate_max = p.get<double>("yaw_rate_max_deg") * deg;
    s.yaw_gain = p.get<double>("yaw_gain");
    s.yaw_tolerance = p.get<double>("yaw_tolerance_deg") * deg;
    s.turn_step = p.get<double>("turn_step_deg") * deg;
    s.max_turn = p.get<double>("max_turn_deg") * deg;
    s.look = from_seconds(p.get<double>("look_s"));
    s.detour_distance = p.get<double>("detour_distance");
    s.first_side = p.get<std::string>("first_side") == "left" ? Side::kLeft : Side::kRight;
    s.hold = from_seconds(p.get<double>("hold_s"));
    s.goal_distance = p.get<double>("goal_distance");
    look_.emplace(s, BaselineMotion(amplitude, vb, period_, axis));
  } else if (autonomous_) {
    AutonomousSettings s;
    s.period = period_;
    s.forward_distance = p.get<double>("forward_distance");
    s.forward_speed = p.get<double>("forward_speed");
    s.evade_angle = p.get<double>("evade_angle_deg") * kDegToRad;
    s.evade_distance = p.get<double>("evade_distance");
    s.evade_speed = p.get<double>("evade_speed");
    s.sidestep_distance = p.get<double>("sidestep_distance");
    s.sidestep_speed = p.get<double>("sidestep_speed");
    s.check_sidestep = p.get<bool>("check_sidestep");
    s.check_during_motion = p.get<bool>("check_during_motion");
    s.first_side = p.get<std::string>("first_side") == "left" ? Side::kLeft : Side::kRight;
    s.hold = from_seconds(p.get<double>("hold_s"));
    s.settle = from_seconds(p.get<double>("settle_s"));
    s.goal_distance = p.get<double>("goal_distance");
    auto_.emplace(s, BaselineMotion(amplitude, vb, period_, axis));
  } else {
    AssistedSettings s;
    s.min_speed = p.get<double>("min_speed");
    s.operator_timeout = from_seconds(p.get<double>("operator_timeout_s"));
    s.stop = p.get<std::string>("stop") == "distance" ? StopRule::kDistance : StopRule::kFirstHit;
    s.standoff = p.get<double>("stop_standoff");
    s.stop_latency = p.get<double>("stop_latency_s");
    s.velocity_tau = p.get<double>("velocity_tau_s");
    s.obstacle_memory = from_seconds(p.get<double>("obstacle_memory_s"));
    const bool with_baseline = p.get<bool>("assisted_baseline");
    assisted_.emplace(s, BaselineMotion(with_baseline ? amplitude : 0.0, vb, period_, axis));
  }
}

void Controller::start(Context& ctx) {
  map_.map_emptied(ctx.now());
  ctx.every("control", period_);
}

void Controller::process(Context& ctx) {
  const std::string_view trig = ctx.trigger();
  if (trig == "control")
    on_tick(ctx);
  else if (trig == "operator_cmd")
    on_operator(ctx);
  else if (trig == "pose")
    on_pose(ctx);
  else if (trig == "reset")
    on_reset(ctx);
}

void Controller::on_tick(Context& ctx) {
  // The pose stream's deadline (graph file: `deadline:` on the pose edge, e.g. from another
  // host over DDS): without fresh poses the drone's state is unknown, so it hovers, and the
  // flight logic starts over once poses are back.
  if (ctx.input_late("pose")) {
    ControlOutput out;
    out.cmd = hover_command();
    out.state = StateReport{"hover_failsafe", msg::ControllerState::Level::kWarning, "pose_late",
                            "no pose within the pose edge's deadline: hovering", 0.0};
    if (auto_) auto_->interrupt();
    if (look_) look_->interrupt();
    ctx.count("failsafe_pose_late");
    emit(ctx, std::move(out));
    return;
  }
  if (look_)
    emit(ctx, look_->tick(ctx, map_));
  else
    emit(ctx, autonomous_ ? auto_->tick(ctx, map_) : assisted_->tick(ctx, map_));
}

void Controller::emit(Context& ctx, ControlOutput out) {
  out.cmd.stamp = ctx.now();
  // How long the drone waited for what it saw: from the capture of the newest image in the map
  // to the first command decided on that map (on the run's clock: the wall clock in live runs,
  // where the camera stamps its frames on it too).
  if (auto capture = map_.take_new_capture())
    ctx.observe("capture_to_command", out.cmd.stamp - *capture);
  ctx.publish("cmd", out.cmd);
  report(ctx, out.state);
}

void Controller::report(Context& ctx, const StateReport& s) {
  if (last_state_ && same_state(*last_state_, s)) return;
  last_state_ = s;
  msg::ControllerState m;
  m.stamp = ctx.now();
  m.level = s.level;
  m.state = s.state;
  m.reason = s.reason;
  m.hit_rate = s.hit_rate;
  if (s.level == Level::kInfo)
    ctx.log().debug("{}: {}", s.state, s.reason);
  else
    ctx.log().warn("{}: {}", s.state, s.reason);
  ctx.publish("state", std::move(m));
}

void Controller::on_operator(Context& ctx) {
  auto in = ctx.input<msg::VelocityCommand>("operator_cmd");
  if (!in) return;
  if (last_operator_stamp_ && in->stamp < *last_operator_stamp_) {
    ctx.count("dropped_out_of_order");
    ctx.log().warn("operator command stamped {} ns is older than the previous one ({} ns): dropped",
                   in->stamp, *last_operator_stamp_);
    return;
  }
  last_operator_stamp_ = in->stamp;
  if (!finite(*in)) {
    ctx.count("dropped_nan");
    ctx.log().warn("operator command with a non-finite velocity dropped: hovering");
    if (assisted_) {
      assisted_->bad_command();
      emit(ctx, assisted_->tick(ctx, map_));  // hover at once, not a tick later
    }
    return;
  }
  using Action = msg::VelocityCommand::Action;
  if (in->action != Action::kNone) {
    // take-off, land, emergency: always forwarded at once, never gated (stopping is safe)
    msg::VelocityCommand fwd = *in;
    fwd.stamp = ctx.now();
    ctx.publish("cmd", fwd);
    ctx.count("forwarded_actions");
    const bool stop = in->action == Action::kLand || in->action == Action::kEmergency;
    const char* why =
        in->action == Action::kLand ? "operator landed the drone" : "operator emergency stop";
    if (auto_) {
      if (stop)
        auto_->halt(why);
      else
        auto_->restart();
    }
    if (look_) {
      if (stop)
        look_->halt(why);
      else
        look_->restart();
    }
    if (assisted_ && stop) assisted_->forget_command();
    return;
  }
  if (assisted_)
    assisted_->command(*in, ctx.now());
  else
    ctx.count("ignored_operator_cmd");
}

void Controller::on_pose(Context& ctx) {
  auto in = ctx.input<msg::Pose>("pose");
  if (!in) return;
  if (!finite(*in)) {
    ctx.count("dropped_nan_pose");
    ctx.log().warn("pose with non-finite values dropped");
    return;
  }
  if (last_pose_stamp_ && in->stamp < *last_pose_stamp_) {
    ctx.count("dropped_out_of_order");
    ctx.log().warn("pose stamped {} ns is older than the previous one ({} ns): dropped", in->stamp,
                   *last_pose_stamp_);
    return;
  }
  last_pose_stamp_ = in->stamp;
  const auto& R = in->T.R;
  if (!origin_) {
    origin_ = in->T.t;
    forward_axis_ = msg::Vec3{R[2], R[5], R[8]};  // the camera's z (viewing) axis in W
    up_axis_ = msg::Vec3{-R[1], -R[4], -R[7]};    // and its -y (up) axis
  }
  const msg::Vec3 d{in->T.t.x - origin_->x, in->T.t.y - origin_->y, in->T.t.z - origin_->z};
  const double progress = d.x * forward_axis_->x + d.y * forward_axis_->y + d.z * forward_axis_->z;
  if (auto_) auto_->set_measured_progress(progress);
  if (look_) {
    look_->set_measured_progress(progress);
    if (auto yaw = heading(*in)) look_->set_heading(*yaw);
  }
}

// The camera's heading about the initial up axis, relative to its initial viewing direction
// (rad, positive left); none while the camera looks straight up or down.
std::optional<double> Controller::heading(const msg::Pose& p) const {
  const msg::Vec3 u = *up_axis_;
  auto level = [&](msg::Vec3 v) {  // v without its component along u
    const double k = v.x * u.x + v.y * u.y + v.z * u.z;
    return msg::Vec3{v.x - k * u.x, v.y - k * u.y, v.z - k * u.z};
  };
  const msg::Vec3 f0 = level(*forward_axis_);
  const msg::Vec3 f = level(msg::Vec3{p.T.R[2], p.T.R[5], p.T.R[8]});
  const double along = f0.x * f.x + f0.y * f.y + f0.z * f.z;
  // (f0 x f) . u: positive when f lies to the left of f0 (forward x left = up)
  const double across = (f0.y * f.z - f0.z * f.y) * u.x + (f0.z * f.x - f0.x * f.z) * u.y +
                        (f0.x * f.y - f0.y * f.x) * u.z;
  if (std::hypot(along, across) < 1e-6) return std::nullopt;
  return std::atan2(across, along);
}

void Controller::on_reset(Context& ctx) {
  auto in = ctx.input<msg::Trigger>("reset");
  if (!in) return;
  msg::Trigger t;
  t.stamp = in->stamp;
  t.reason = in->reason.empty() ? "operator reset" : in->reason;
  ctx.publish("map_reset", t);
  map_.map_emptied(ctx.now());
  if (assisted_) assisted_->reset();
  if (auto_) auto_->restart();
  if (look_) look_->restart();
  ctx.count("resets");
  ctx.log().info("reset: hold released, map reset requested");
}

}  // namespace dfg::controller

DFG_NODE(dfg::controller::Controller, "controller")
