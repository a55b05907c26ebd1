// teleop through the node harness: scripted key and js_event streams through a pipe.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/joystick.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <string>

#include "dfg/testing.hpp"
#include "teleop.hpp"

using dfg::from_seconds;
using dfg::msg::ControllerState;
using dfg::msg::Trigger;
using dfg::msg::VelocityCommand;
using dfg::testing::NodeRunner;
using Action = VelocityCommand::Action;

namespace {

struct Pipe {
  int r = -1, w = -1;
  Pipe() {
    int fds[2];
    if (pipe(fds) == 0) {
      r = fds[0];
      w = fds[1];
    }
  }
  ~Pipe() {
    if (r >= 0) close(r);
    if (w >= 0) close(w);
  }
  void send(const std::string& s) const {
    ASSERT_EQ(write(w, s.data(), s.size()), (ssize_t)s.size());
  }
  void send(const void* p, std::size_t n) const { ASSERT_EQ(write(w, p, n), (ssize_t)n); }
  std::string drain() const {
    fcntl(r, F_SETFL, fcntl(r, F_GETFL) | O_NONBLOCK);
    std::string out;
    char buf[256];
    ssize_t n;
    while ((n = read(r, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    return out;
  }
};

NodeRunner keyboard(const Pipe& p, dfg::Value::Map extra = {}) {
  dfg::Value::Map m{{"device", "keyboard"},    {"input_fd", p.r},     {"rate_hz", 20.0},
                    {"key_timeout_s", 0.3},    {"max_speed_xy", 0.8}, {"max_speed_z", 0.4},
                    {"max_yaw_rate_deg", 90.0}};
  for (auto& [k, v] : extra) m[k] = v;
  return NodeRunner::of<dfg::teleop::Teleop>(m);
}

js_event ev(std::uint8_t type, std::uint8_t number, std::int16_t value) {
  js_event e{};
  e.time = 0;
  e.type = type;
  e.number = number;
  e.value = value;
  return e;
}

}  // namespace

TEST(TeleopKeyboard, HeldKeyMovesAndReleaseStopsAfterTheTimeout) {
  Pipe p;
  auto r = keyboard(p);
  r.start();
  p.send("w");
  r.advance_to(from_seconds(0.05));
  auto c = r.last<VelocityCommand>("cmd");
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->vx, 0.8);
  EXPECT_EQ(c->vy, 0.0);
  EXPECT_FALSE(c->hover);
  // auto-repeat every 0.2 s keeps it held (timeout 0.3 s)
  for (double t : {0.25, 0.45}) {
    r.advance_to(from_seconds(t));
    p.send("w");
  }
  r.advance_to(from_seconds(0.70));
  EXPECT_DOUBLE_EQ(r.last<VelocityCommand>("cmd")->vx, 0.8);  // last repeat read at 0.50
  r.advance_to(from_seconds(0.85));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.0);  // 0.35 s without a repeat: released
  // steady rate: one command per 50 ms, stamped with the tick time
  auto all = r.outputs<VelocityCommand>("cmd");
  ASSERT_EQ(all.size(), 17u);
  for (std::size_t i = 0; i < all.size(); ++i)
    EXPECT_EQ(all[i]->stamp, from_seconds(0.05 * (i + 1)));
}

TEST(TeleopKeyboard, EveryMotionKeyMapsToItsAxisInQ) {
  Pipe p;
  auto r = keyboard(p);
  r.start();
  struct Case {
    char key;
    double vx, vy, vz, yaw;
  } cases[] = {{'w', 0.8, 0, 0, 0},      {'s', -0.8, 0, 0, 0},     {'a', 0, 0.8, 0, 0},
               {'d', 0, -0.8, 0, 0},     {'r', 0, 0, 0.4, 0},      {'f', 0, 0, -0.4, 0},
               {'q', 0, 0, 0, M_PI / 2}, {'E', 0, 0, 0, -M_PI / 2}};
  double t = 0;
  for (const auto& k : cases) {
    p.send(std::string(1, k.key));
    t += 0.05;
    r.advance_to(from_seconds(t));
    auto c = r.last<VelocityCommand>("cmd");
    EXPECT_NEAR(c->vx, k.vx, 1e-12) << k.key;
    EXPECT_NEAR(c->vy, k.vy, 1e-12) << k.key;
    EXPECT_NEAR(c->vz, k.vz, 1e-12) << k.key;
    EXPECT_NEAR(c->yaw_rate, k.yaw, 1e-12) << k.key;
    t += 0.5;  // let it release
    r.advance_to(from_seconds(t));
    EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.0);
  }
}

TEST(TeleopKeyboard, SpaceHoversAndReleasesEverything) {
  Pipe p;
  auto r = keyboard(p);
  p.send("wa");
  r.advance_to(from_seconds(0.05));
  auto c = r.last<VelocityCommand>("cmd");
  EXPECT_DOUBLE_EQ(c->vx, 0.8);
  EXPECT_DOUBLE_EQ(c->vy, 0.8);
  p.send(" ");
  r.advance_to(from_seconds(0.10));
  c = r.last<VelocityCommand>("cmd");
  EXPECT_EQ(c->vx, 0.0);
  EXPECT_EQ(c->vy, 0.0);
  EXPECT_TRUE(c->hover);
  p.send("s");
  r.advance_to(from_seconds(0.15));
  EXPECT_FALSE(r.last<VelocityCommand>("cmd")->hover);
}

TEST(TeleopKeyboard, ActionKeysGoOutOnceAndResetIsATrigger) {
  Pipe p;
  auto r = keyboard(p);
  p.send("t");
  r.advance_to(from_seconds(0.05));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->action, Action::kTakeOff);
  r.advance_to(from_seconds(0.10));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->action, Action::kNone);
  p.send("c");
  r.advance_to(from_seconds(0.15));
  ASSERT_EQ(r.outputs<Trigger>("reset").size(), 1u);
  EXPECT_EQ(r.last<Trigger>("reset")->stamp, from_seconds(0.15));
  p.send("wl");
  r.advance_to(from_seconds(0.20));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->action, Action::kLand);
  // emergency wins over a land in the same tick and zeroes the motion
  p.send("wxt");
  r.advance_to(from_seconds(0.25));
  auto c = r.last<VelocityCommand>("cmd");
  EXPECT_EQ(c->action, Action::kEmergency);
  EXPECT_EQ(c->vx, 0.0);
  EXPECT_EQ(r.counter("actions"), 3);
}

TEST(TeleopKeyboard, UnknownBytesAreCountedAndIgnored) {
  Pipe p;
  auto r = keyboard(p);
  p.send(
      "\x1b[A"
      "9w");  // an arrow key (ESC [ A, not a left "a"), a digit, then w
  r.advance_to(from_seconds(0.05));
  EXPECT_EQ(r.counter("ignored_keys"), 4);
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vy, 0.0);  // the arrow did not move left
  EXPECT_DOUBLE_EQ(r.last<VelocityCommand>("cmd")->vx, 0.8);
}

TEST(TeleopKeyboard, WithoutATerminalItStillPublishesHoverCommands) {
  if (isatty(STDIN_FILENO)) GTEST_SKIP() << "stdin is a terminal here";
  auto r = NodeRunner::of<dfg::teleop::Teleop>({{"device", "keyboard"}});
  r.advance_to(from_seconds(0.5));
  EXPECT_EQ(r.counter("no_terminal"), 1);
  auto all = r.outputs<VelocityCommand>("cmd");
  EXPECT_EQ(all.size(), 10u);
  EXPECT_EQ(all.back()->vx, 0.0);
}

TEST(TeleopJoystick, AxesWithDeadZoneButtonsAndSplitEvents) {
  Pipe p;
  auto r = NodeRunner::of<dfg::teleop::Teleop>({{"device", "joystick"},
                                                {"input_fd", p.r},
                                                {"rate_hz", 10.0},
                                                {"dead_zone", 0.2},
                                                {"max_speed_xy", 1.0},
                                                {"max_yaw_rate_deg", 60.0}});
  // initial state events (JS_EVENT_INIT) set axes but press no button
  js_event init[] = {ev(JS_EVENT_BUTTON | JS_EVENT_INIT, 0, 1),
                     ev(JS_EVENT_AXIS | JS_EVENT_INIT, 1, 0)};
  p.send(init, sizeof init);
  r.advance_to(from_seconds(0.1));
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->action, Action::kNone);
  // full stick forward, half stick right, yaw inside the dead zone
  js_event move[] = {ev(JS_EVENT_AXIS, 1, -32767), ev(JS_EVENT_AXIS, 0, 16384),
                     ev(JS_EVENT_AXIS, 2, 6000)};
  p.send(move, sizeof move);
  r.advance_to(from_seconds(0.2));
  auto c = r.last<VelocityCommand>("cmd");
  EXPECT_NEAR(c->vx, 1.0, 1e-9);
  EXPECT_NEAR(c->vy, -(16384 / 32767.0 - 0.2) / 0.8, 1e-9);
  EXPECT_EQ(c->yaw_rate, 0.0);
  // no events: the stick keeps its position (no timeout for a joystick)
  r.advance_to(from_seconds(1.0));
  EXPECT_NEAR(r.last<VelocityCommand>("cmd")->vx, 1.0, 1e-9);
  // an event split over two writes, then button 1 (land) pressed and released
  js_event yaw = ev(JS_EVENT_AXIS, 2, -32767);
  p.send(&yaw, 3);
  r.advance_to(from_seconds(1.1));
  p.send(reinterpret_cast<const char*>(&yaw) + 3, sizeof yaw - 3);
  js_event land[] = {ev(JS_EVENT_BUTTON, 1, 1), ev(JS_EVENT_BUTTON, 1, 0)};
  p.send(land, sizeof land);
  r.advance_to(from_seconds(1.2));
  c = r.last<VelocityCommand>("cmd");
  EXPECT_NEAR(c->yaw_rate, M_PI / 3, 1e-9);  // stick left = turn left (positive)
  EXPECT_EQ(c->action, Action::kLand);
  EXPECT_EQ(r.counter("actions"), 1);
  // writer gone: device lost, axes centred, commands continue
  close(p.w);
  p.w = -1;
  r.advance_to(from_seconds(1.3));
  EXPECT_EQ(r.counter("joystick_lost"), 1);
  EXPECT_EQ(r.last<VelocityCommand>("cmd")->vx, 0.0);
}

TEST(TeleopJoystick, MissingDeviceIsRetriedAndCommandsHover) {
  auto r = NodeRunner::of<dfg::teleop::Teleop>({{"device", "joystick"},
                                                {"joystick_path", "/nonexistent/js9"},
                                                {"reopen_s", 0.25},
                                                {"rate_hz", 20.0}});
  r.advance_to(from_seconds(1.0));
  EXPECT_GE(r.counter("joystick_open_failed"), 4);
  EXPECT_EQ(r.outputs<VelocityCommand>("cmd").size(), 20u);
}

TEST(TeleopAlerts, AlertsAreWrittenWithTheBellOthersAreNot) {
  Pipe in, out;
  auto r = keyboard(in, {{"alert_fd", out.w}});
  ControllerState info;
  info.stamp = 1;
  info.state = "forward";
  info.reason = "clear";
  r.push("state", info);
  ControllerState alert;
  alert.stamp = 2;
  alert.level = ControllerState::Level::kAlert;
  alert.state = "blocked";
  alert.reason = "obstacle ahead at 1.2 m";
  r.push("state", alert);
  r.step();
  EXPECT_EQ(out.drain(), "\a[ALERT] blocked: obstacle ahead at 1.2 m\n");
  EXPECT_EQ(r.counter("alerts"), 1);
  ControllerState lost;
  lost.stamp = 3;
  lost.level = ControllerState::Level::kAlert;
  lost.state = "link_lost";
  lost.reason = "no state datagram";
  r.push("drone_status", lost);
  r.step();
  EXPECT_EQ(out.drain(), "\a[ALERT] link_lost: no state datagram\n");
  EXPECT_EQ(r.counter("alerts"), 2);
}

TEST(TeleopAlerts, SoundFileIsPlayedByTheConfiguredPlayer) {
  // the "player" is touch(1): the alert must run it with the sound file as its argument
  char dir[] = "/tmp/teleop_sound_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string played = std::string(dir) + "/played";
  Pipe in, out;
  auto r = keyboard(in, {{"alert_fd", out.w}, {"alert_sound", played}, {"sound_player", "touch"}});
  ControllerState alert;
  alert.level = ControllerState::Level::kAlert;
  alert.state = "blocked";
  r.push("state", alert);
  r.step();
  bool exists = false;
  for (int i = 0; i < 200 && !exists; ++i) {
    exists = access(played.c_str(), F_OK) == 0;
    if (!exists) usleep(10000);
  }
  EXPECT_TRUE(exists);
  EXPECT_EQ(r.counter("sounds"), 1);
  r.advance(from_seconds(0.1));  // reaps the player
  unlink(played.c_str());
  rmdir(dir);
  // a player that does not exist is counted, not thrown
  auto r2 = keyboard(
      in, {{"alert_fd", out.w}, {"alert_sound", played}, {"sound_player", "no-such-player-xyz"}});
  r2.push("state", alert);
  r2.step();
  EXPECT_EQ(r2.counter("sound_failed"), 1);
}

TEST(TeleopKeyboard, TerminalIsRawWhileRunningAndRestoredAtStop) {
  // a pseudo-terminal stands in for the operator's terminal on stdin
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const int slave = open(ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  termios before{};
  ASSERT_EQ(tcgetattr(slave, &before), 0);
  ASSERT_NE(before.c_lflag & ICANON, 0u);  // a fresh pty is canonical (line-buffered)
  const int saved_stdin = dup(STDIN_FILENO);
  ASSERT_EQ(dup2(slave, STDIN_FILENO), STDIN_FILENO);
  {
    auto r = NodeRunner::of<dfg::teleop::Teleop>(
        {{"device", "keyboard"}, {"rate_hz", 20.0}, {"max_speed_xy", 0.8}});
    r.start();
    termios during{};
    tcgetattr(STDIN_FILENO, &during);
    EXPECT_EQ(during.c_lflag & ICANON, 0u);
    EXPECT_EQ(during.c_lflag & ECHO, 0u);
    ASSERT_EQ(write(master, "w", 1), 1);  // no newline: raw mode delivers it at once
    usleep(20000);
    r.advance_to(from_seconds(0.05));
    EXPECT_DOUBLE_EQ(r.last<VelocityCommand>("cmd")->vx, 0.8);
    r.stop();
    termios after{};
    tcgetattr(STDIN_FILENO, &after);
    EXPECT_NE(after.c_lflag & ICANON, 0u);
    EXPECT_NE(after.c_lflag & ECHO, 0u);
    EXPECT_EQ(fcntl(STDIN_FILENO, F_GETFL) & O_NONBLOCK, 0);  // blocking again for the shell
  }
  dup2(saved_stdin, STDIN_FILENO);
  close(saved_stdin);
  close(slave);
  close(master);
}
