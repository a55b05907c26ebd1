#include "teleop.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <spdlog/logger.h>
#include <sys/wait.h>
#include <unistd.h>

#include <linux/joystick.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

namespace dfg::teleop {

void Teleop::declare(Contract& c) {
  c.doc(
      "Operator velocity commands in Q from the keyboard (terminal) or a Linux joystick; shows and "
      "sounds controller alerts");
  c.input<msg::ControllerState>(
       "state", "controller state; level alert is shown on the terminal and rung with the bell")
      .make_optional();
  c.input<msg::ControllerState>(
       "drone_status",
       "the drone node's status (e.g. tello: link lost, battery low); alerts shown the same way")
      .make_optional();
  c.output<msg::VelocityCommand>(
      "cmd", "operator command in Q (x front, y left, z up), every tick, stamp = tick time");
  c.output<msg::Trigger>("reset", "operator reset (key c / reset button)");
  c.param<std::string>("device", "keyboard",
                       "keyboard (the terminal on stdin), joystick, or none (hover commands only)")
      .one_of({"keyboard", "joystick", "none"});
  c.param<std::string>("joystick_path", "/dev/input/js0",
                       "Linux joystick device (device: joystick)");
  c.param<int>("input_fd", -1,
               "read this already open file descriptor instead of stdin/the joystick (tests, "
               "pipes); -1: off")
      .range(-1, 1 << 20);
  c.param<int>("alert_fd", 2, "where alerts are written (2: stderr)").range(0, 1 << 20);
  c.param<bool>("bell", true, "ring the terminal bell (BEL) with every alert");
  c.param<std::string>("alert_sound", "", "sound file played with every alert (empty: none)");
  c.param<std::string>("sound_player", "aplay -q",
                       "installed player run as '<player words...> <alert_sound>', not waited for");
  c.param<double>("rate_hz", 20.0, "command rate").range(0.5, 1000.0);
  c.param<double>("key_timeout_s", 0.6,
                  "keyboard: a key counts as released when no auto-repeat came for this long")
      .range(0.01, 10.0);
  c.param<double>("max_speed_xy", 0.5, "horizontal speed of a full key / full stick (m/s)")
      .range(0.0, 10.0);
  c.param<double>("max_speed_z", 0.5, "vertical speed of a full key / full stick (m/s)")
      .range(0.0, 10.0);
  c.param<double>("max_yaw_rate_deg", 45.0, "yaw rate of a full key / full stick (deg/s)")
      .range(0.0, 720.0);
  c.param<double>("dead_zone", 0.1,
                  "joystick: share of the half range around the centre that is zero")
      .range(0.0, 0.95);
  c.param<int>("axis_vx", 1, "joystick axis for forward (stick up = forward)").range(-1, 31);
  c.param<int>("axis_vy", 0, "joystick axis for sideways (stick left = left)").range(-1, 31);
  c.param<int>("axis_vz", 3, "joystick axis for up/down (stick up = up)").range(-1, 31);
  c.param<int>("axis_yaw", 2, "joystick axis for yaw (stick left = turn left)").range(-1, 31);
  c.param<int>("button_takeoff", 0, "joystick button: take off").range(-1, 255);
  c.param<int>("button_land", 1, "joystick button: land").range(-1, 255);
  c.param<int>("button_emergency", 2, "joystick button: emergency (motors off)").range(-1, 255);
  c.param<int>("button_reset", 3, "joystick button: reset").range(-1, 255);
  c.param<int>("button_hover", 4, "joystick button: hover").range(-1, 255);
  c.param<double>("reopen_s", 1.0, "joystick: retry opening a lost device this often (s)")
      .range(0.01, 60.0);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name :
       {"actions", "alert_write_failed", "alerts", "ignored_keys", "joystick_lost",
        "joystick_open_failed", "no_terminal", "resets", "sound_failed", "sound_skipped", "sounds"})
    c.counter(name);
}

static Limits limits(const Params& p) {
  Limits l;
  l.max_speed_xy = p.get<double>("max_speed_xy");
  l.max_speed_z = p.get<double>("max_speed_z");
  l.max_yaw_rate = p.get<double>("max_yaw_rate_deg") * M_PI / 180.0;
  return l;
}

static JoystickMap joystick_map(const Params& p) {
  JoystickMap m;
  m.axis_vx = p.get<int>("axis_vx");
  m.axis_vy = p.get<int>("axis_vy");
  m.axis_vz = p.get<int>("axis_vz");
  m.axis_yaw = p.get<int>("axis_yaw");
  m.button_takeoff = p.get<int>("button_takeoff");
  m.button_land = p.get<int>("button_land");
  m.button_emergency = p.get<int>("button_emergency");
  m.button_reset = p.get<int>("button_reset");
  m.button_hover = p.get<int>("button_hover");
  m.dead_zone = p.get<double>("dead_zone");
  return m;
}

Teleop::Teleop(const Params& p)
    : device_(p.get<std::string>("device")),
      joystick_path_(p.get<std::string>("joystick_path")),
      given_fd_(p.get<int>("input_fd")),
      alert_fd_(p.get<int>("alert_fd")),
      bell_(p.get<bool>("bell")),
      alert_sound_(p.get<std::string>("alert_sound")),
      sound_player_(p.get<std::string>("sound_player")),
      rate_hz_(p.get<double>("rate_hz")),
      reopen_s_(p.get<double>("reopen_s")),
      keys_(limits(p), from_seconds(p.get<double>("key_timeout_s"))),
      stick_(limits(p), joystick_map(p)) {}

Teleop::~Teleop() { close_input(); }

void Teleop::start(Context& ctx) {
  open_input(ctx);
  ctx.every("tick", std::max<Nanos>(1, from_seconds(1.0 / rate_hz_)));
}

void Teleop::stop(Context&) { close_input(); }

void Teleop::open_input(Context& ctx) {
  if (device_ == "none") return;
  if (given_fd_ >= 0) {
    fd_ = given_fd_;
    own_fd_ = false;
  } else if (device_ == "keyboard") {
    if (!isatty(STDIN_FILENO)) {
      ctx.log().warn(
          "stdin is not a terminal: no keyboard input, the operator commands stay hover");
      ctx.count("no_terminal");
      return;
    }
    fd_ = STDIN_FILENO;
    own_fd_ = false;
    if (tcgetattr(fd_, &saved_) == 0) {
      struct termios raw = saved_;
      raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
      raw.c_cc[VMIN] = 0;
      raw.c_cc[VTIME] = 0;
      if (tcsetattr(fd_, TCSANOW, &raw) == 0) tty_raw_ = true;
    }
    ctx.log().info(
        "keyboard: w/s a/d r/f q/e move, space hover, t take-off, l land, x emergency, c reset");
  } else {
    fd_ = ::open(joystick_path_.c_str(), O_RDONLY | O_NONBLOCK);
    if (fd_ < 0) {
      ctx.log().warn("cannot open joystick {}: {} (retrying)", joystick_path_,
                     std::strerror(errno));
      ctx.count("joystick_open_failed");
      next_open_ = ctx.now() + from_seconds(reopen_s_);
      return;
    }
    own_fd_ = true;
    ctx.log().info("joystick {} opened", joystick_path_);
  }
  const int fl = fcntl(fd_, F_GETFL);
  if (fl >= 0 && !(fl & O_NONBLOCK) && fcntl(fd_, F_SETFL, fl | O_NONBLOCK) == 0) saved_flags_ = fl;
}

void Teleop::close_input() {
  if (tty_raw_) tcsetattr(fd_, TCSANOW, &saved_);
  tty_raw_ = false;
  // a shared descriptor (stdin, a given fd) gets its blocking mode back: the shell needs it
  if (saved_flags_ >= 0 && fd_ >= 0 && !own_fd_) fcntl(fd_, F_SETFL, saved_flags_);
  saved_flags_ = -1;
  if (own_fd_ && fd_ >= 0) ::close(fd_);
  fd_ = -1;
  own_fd_ = false;
  partial_n_ = 0;
}

void Teleop::apply(Context& ctx, Action a) {
  using VA = msg::VelocityCommand::Action;
  switch (a) {
    case Action::kNone:
      return;
    case Action::kTakeOff:
      pending_ = VA::kTakeOff;
      break;
    case Action::kLand:
      pending_ = VA::kLand;
      break;
    case Action::kEmergency:
      pending_ = VA::kEmergency;
      break;  // wins over anything pending
    case Action::kReset: {
      msg::Trigger t;
      t.stamp = ctx.now();
      t.reason = "operator reset";
      ctx.publish("reset", t);
      ctx.count("resets");
      return;
    }
  }
  ctx.count("actions");
}

void Teleop::read_keyboard(Context& ctx) {
  char buf[256];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) {
      if (n == 0 && given_fd_ >= 0) {  // a pipe's writer went away: no more input
        ctx.log().info("input closed");
        close_input();
      }
      return;
    }
    for (ssize_t i = 0; i < n; ++i) {
      auto a = keys_.key(buf[i], ctx.now());
      if (!a) {
        ctx.count("ignored_keys");
        continue;
      }
      if (pending_ == msg::VelocityCommand::Action::kEmergency && *a != Action::kReset) continue;
      apply(ctx, *a);
    }
  }
}

void Teleop::read_joystick(Context& ctx) {
  for (;;) {
    const ssize_t n = ::read(fd_, partial_ + partial_n_, sizeof(js_event) - partial_n_);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
    if (n <= 0) {
      ctx.log().warn("joystick lost ({}): commands hover until it is back",
                     n == 0 ? "end of input" : std::strerror(errno));
      ctx.count("joystick_lost");
      stick_.release();
      close_input();
      next_open_ = ctx.now() + from_seconds(reopen_s_);
      return;
    }
    partial_n_ += static_cast<std::size_t>(n);
    if (partial_n_ < sizeof(js_event)) continue;
    partial_n_ = 0;
    js_event e;
    std::memcpy(&e, partial_, sizeof e);
    const auto a =
        stick_.event(static_cast<std::uint8_t>(e.type & ~JS_EVENT_INIT), e.number, e.value);
    if ((e.type & JS_EVENT_INIT) == 0) apply(ctx, a);  // initial button states are no presses
  }
}

void Teleop::show_state(Context& ctx, const msg::ControllerState& s) {
  if (s.level != msg::ControllerState::Level::kAlert) return;
  ctx.count("alerts");
  std::string line = bell_ ? "\a" : "";
  line += "[ALERT] " + s.state + ": " + s.reason + "\n";
  if (::write(alert_fd_, line.data(), line.size()) < 0) ctx.count("alert_write_failed");
  if (!alert_sound_.empty()) play_sound(ctx);
}

extern "C" char** environ;

void Teleop::play_sound(Context& ctx) {
  reap_players();
  if (players_.size() >= 4) {  // a player that hangs must not pile up processes
    ctx.count("sound_skipped");
    return;
  }
  std::vector<std::string> words;
  std::istringstream in(sound_player_);
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty()) return;
  words.push_back(alert_sound_);
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int e = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (e != 0) {
    ctx.count("sound_failed");
    ctx.log().warn("cannot run sound player '{}': {}", words[0], std::strerror(e));
    return;
  }
  players_.push_back(pid);
  ctx.count("sounds");
}

void Teleop::reap_players() {
  // only our own children: other nodes in the process may have theirs
  for (std::size_t i = 0; i < players_.size();) {
    int status = 0;
    if (waitpid(players_[i], &status, WNOHANG) != 0) {
      players_.erase(players_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
}

void Teleop::tick(Context& ctx) {
  if (!players_.empty()) reap_players();
  if (fd_ < 0 && device_ == "joystick" && given_fd_ < 0 && ctx.now() >= next_open_) open_input(ctx);
  if (fd_ >= 0) {
    if (device_ == "joystick")
      read_joystick(ctx);
    else
      read_keyboard(ctx);
  }
  const Demand d = device_ == "joystick" ? stick_.demand() : keys_.demand(ctx.now());
  msg::VelocityCommand c;
  c.stamp = ctx.now();
  c.vx = d.vx;
  c.vy = d.vy;
  c.vz = d.vz;
  c.yaw_rate = d.yaw_rate;
  c.hover = d.hover;
  c.action = pending_;
  pending_ = msg::VelocityCommand::Action::kNone;
  if (c.action == msg::VelocityCommand::Action::kEmergency) {
    c.vx = c.vy = c.vz = c.yaw_rate = 0;
    c.hover = true;
  }
  ctx.publish("cmd", c);
}

void Teleop::process(Context& ctx) {
  if (ctx.trigger() == "tick") {
    tick(ctx);
    return;
  }
  if (ctx.trigger() == "drone_status") {
    if (auto s = ctx.input<msg::ControllerState>("drone_status")) show_state(ctx, *s);
    return;
  }
  if (auto s = ctx.input<msg::ControllerState>("state")) show_state(ctx, *s);
}

}  // namespace dfg::teleop

DFG_NODE(dfg::teleop::Teleop, "teleop")
