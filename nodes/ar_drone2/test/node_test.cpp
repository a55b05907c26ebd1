// ar_drone2 against a scripted AR.Drone on loopback (UDP sockets on ephemeral ports, the
// harness' manual clock): navdata handshake, navdata into Q, AT numbering and rate, watchdog,
// hover on timeout, take-off/land/emergency, low battery, link loss, stop.
#include <gtest/gtest.h>

#include <chrono>

#include <unistd.h>
#include <cmath>

#include <cstdio>
#include <string>
#include <vector>

#include "ar_drone2.hpp"
#include "dfg/testing.hpp"
#include "dfg_drivers/camera_calibration.hpp"
#include "dfg_drivers/camera_model.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/scalar.hpp"
#include "fake_drone.hpp"

using dfg::from_seconds;
using dfg::msg::ControllerState;
using dfg::msg::Imu;
using dfg::msg::Scalar;
using dfg::msg::VelocityCommand;
using dfg::testing::NodeRunner;
using namespace dfg::ar_drone2;
namespace fake = dfg::ar_drone2::testing;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr std::uint32_t kDemoState = state_bit::kNavdataDemo;

struct Rig {
  fake::FakeDrone drone;
  NodeRunner r;
  std::uint32_t nav_seq = 100;
  explicit Rig(dfg::Value::Map extra = {}) : r(NodeRunner::of<ArDrone2>(params(drone, extra))) {}
  static dfg::Value::Map params(const fake::FakeDrone& d, const dfg::Value::Map& extra) {
    dfg::Value::Map m{
        {"drone_ip", "127.0.0.1"},
        {"bind_ip", "127.0.0.1"},
        {"navdata_port", d.navdata_port()},
        {"at_port", d.at_port()},
        {"video", false},
        {"configure_limits", false},
        {"at_period_s", 0.03},
        {"poll_rate_hz", 200.0},
        // the runner's manual clock drives the AT timer; ThreadSender* test the thread
        {"at_sender", "timer"}};
    for (auto& [k, v] : extra) m[k] = v;
    return m;
  }
  void step(double s) { r.advance_to(r.now() + from_seconds(s)); }
  void navdata(std::uint32_t state, const fake::Demo* demo) {
    drone.send_navdata(fake::navdata_packet(state, ++nav_seq, demo));
  }
  /// Start, wake-up, bootstrap, navdata_demo config with its ACK handshake, first demo packet.
  void connect(fake::Demo demo = {}) {
    r.start();
    ASSERT_GE(drone.wakeups(), 1);
    navdata(state_bit::kNavdataBootstrap, nullptr);
    step(0.035);
    auto lines = drone.at_lines();
    ASSERT_TRUE(has(lines, "AT*CONFIG=", "\"general:navdata_demo\",\"TRUE\""));
    navdata(state_bit::kNavdataBootstrap | state_bit::kCommandAck, nullptr);
    step(0.035);
    lines = drone.at_lines();
    ASSERT_TRUE(has(lines, "AT*CTRL=", ",5,0"));
    navdata(kDemoState, &demo);
    step(0.035);
    drone.at_lines(5);
  }
  static bool has(const std::vector<std::string>& lines, const std::string& prefix,
                  const std::string& part = "") {
    for (auto& l : lines)
      if (l.rfind(prefix, 0) == 0 && l.find(part) != std::string::npos) return true;
    return false;
  }
  static std::vector<std::string> only(const std::vector<std::string>& lines,
                                       const std::string& prefix) {
    std::vector<std::string> o;
    for (auto& l : lines)
      if (l.rfind(prefix, 0) == 0) o.push_back(l);
    return o;
  }
};

/// "AT*PCMD=17,1,a,b,c,d" -> {17, 1, a, b, c, d}
std::vector<long long> args(const std::string& line) {
  std::vector<long long> v;
  const std::size_t eq = line.find('=');
  std::size_t at = eq + 1;
  while (at <= line.size()) {
    const std::size_t comma = line.find(',', at);
    const std::string part =
        line.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    v.push_back(part.empty() || part[0] == '"' ? 0 : std::stoll(part));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return v;
}

float as_float(long long bits) {
  const std::int32_t i = static_cast<std::int32_t>(bits);
  float f;
  std::memcpy(&f, &i, 4);
  return f;
}

VelocityCommand cmd(double vx, double vy, double vz, double yaw,
                    VelocityCommand::Action a = VelocityCommand::Action::kNone) {
  VelocityCommand c;
  c.vx = vx;
  c.vy = vy;
  c.vz = vz;
  c.yaw_rate = yaw;
  c.action = a;
  return c;
}

}  // namespace

TEST(ArDrone2Handshake, WakeUpConfigAckAndConnected) {
  Rig g({{"wakeup_retry_s", 0.2}});
  g.r.start();
  EXPECT_EQ(g.drone.wakeups(), 1);
  // AT commands flow from the start (REF land + PCMD hover), numbered from 1
  auto lines = g.drone.at_lines();
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[0], "AT*REF=1,290717696");
  EXPECT_EQ(lines[1], "AT*PCMD=2,0,0,0,0,0");
  EXPECT_FALSE(Rig::has(lines, "AT*CONFIG"));  // no config before the drone answered
  g.step(0.25);
  EXPECT_EQ(g.drone.wakeups(), 1);  // resent while nothing arrives
  g.drone.at_lines(5);
  g.navdata(state_bit::kNavdataBootstrap, nullptr);
  g.step(0.035);
  lines = g.drone.at_lines();
  EXPECT_EQ(Rig::only(lines, "AT*CONFIG").size(), 1u);
  EXPECT_TRUE(Rig::has(lines, "AT*CONFIG=", ",\"general:navdata_demo\",\"TRUE\""));
  // no ACK: the same key again after config_retry_s; the ACK: AT*CTRL=<seq>,5,0
  g.step(0.6);
  EXPECT_TRUE(Rig::has(g.drone.at_lines(), "AT*CONFIG=", "navdata_demo"));
  g.navdata(state_bit::kNavdataBootstrap | state_bit::kCommandAck, nullptr);
  g.step(0.035);
  lines = g.drone.at_lines();
  EXPECT_TRUE(Rig::has(lines, "AT*CTRL=", ",5,0"));
  EXPECT_FALSE(Rig::has(lines, "AT*CONFIG"));
  EXPECT_TRUE(g.r.outputs<ControllerState>("status").empty());
  fake::Demo d;
  g.navdata(kDemoState, &d);
  g.step(0.035);
  auto st = g.r.outputs<ControllerState>("status");
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0]->state, "connected");
  EXPECT_EQ(g.r.outputs<Imu>("imu").size(), 1u);
  EXPECT_FALSE(Rig::has(g.drone.at_lines(), "AT*CONFIG"));  // done
}

TEST(ArDrone2Handshake, LimitsAndVideoSettingsAreConfiguredOneByOne) {
  Rig g({{"configure_limits", true},
         {"max_speed_z", 0.8},
         {"max_yaw_rate_deg", 90.0},
         {"max_tilt_deg", 10.0}});
  g.r.start();
  g.drone.wakeups();
  std::vector<std::string> keys;
  std::uint32_t state = state_bit::kNavdataBootstrap;
  for (int i = 0; i < 20 && keys.size() < 5; ++i) {
    g.navdata(state, nullptr);
    g.step(0.035);
    for (auto& l : g.drone.at_lines()) {
      if (l.rfind("AT*CONFIG=", 0) == 0) {
        keys.push_back(l.substr(l.find(',') + 1));
        state |= state_bit::kCommandAck;  // the drone acknowledges
      } else if (l.rfind("AT*CTRL=", 0) == 0) {
        state &= ~state_bit::kCommandAck;
      }
    }
  }
  const std::vector<std::string> want = {
      "\"general:navdata_demo\",\"TRUE\"", "\"control:euler_angle_max\",\"0.174533\"",
      "\"control:control_vz_max\",\"800\"", "\"control:control_yaw\",\"1.570796\"",
      "\"control:outdoor\",\"FALSE\""};
  EXPECT_EQ(keys, want);
}

TEST(ArDrone2Navdata, DemoBecomesNavdataInQAndBadPacketsAreCounted) {
  Rig g({{"link_timeout_s", 10.0}});
  g.connect();
  fake::Demo d;
  d.theta = 3000;  // 3 deg nose up
  d.phi = -5000;   // 5 deg left side down
  d.psi = 90000;   // 90 deg clockwise
  d.vx = 1200;     // mm/s forward
  d.vy = -400;     // left
  d.vz = 600;      // down
  d.battery = 87;
  d.altitude = 1200;  // mm
  g.navdata(kDemoState, &d);
  g.step(0.01);
  auto m = g.r.last<Imu>("imu");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->kind, Imu::Kind::kNavdata);
  EXPECT_NEAR(m->rot_x, -5 * kDeg, 1e-9);
  EXPECT_NEAR(m->rot_y, -3 * kDeg, 1e-9);   // nose up is negative about Q's y (left)
  EXPECT_NEAR(m->rot_z, -90 * kDeg, 1e-9);  // clockwise is negative about Q's z (up)
  EXPECT_NEAR(m->v_x, 1.2, 1e-6);
  EXPECT_NEAR(m->v_y, 0.4, 1e-6);
  EXPECT_NEAR(m->v_z, -0.6, 1e-6);
  EXPECT_LE(m->stamp, g.r.now());
  EXPECT_EQ(g.r.last<Scalar>("battery")->value, 87.0);
  EXPECT_NEAR(g.r.last<Scalar>("height")->value, 1.2, 1e-12);
  const std::size_t before = g.r.outputs<Imu>("imu").size();
  auto bad = fake::navdata_packet(kDemoState, ++g.nav_seq, &d);
  bad[30] ^= 0x10;  // checksum mismatch
  g.drone.send_navdata(bad);
  auto good = fake::navdata_packet(kDemoState, ++g.nav_seq, &d);
  g.drone.send_navdata({good.begin(), good.begin() + 90});  // truncated
  g.drone.send_navdata({'h', 'i'});
  g.drone.send_navdata(fake::navdata_packet(kDemoState, g.nav_seq - 5, &d));  // old sequence
  g.step(0.01);
  EXPECT_EQ(g.r.counter("dropped_bad_navdata"), 3);
  EXPECT_EQ(g.r.counter("dropped_old_navdata"), 1);
  EXPECT_EQ(g.r.outputs<Imu>("imu").size(), before);
  g.navdata(kDemoState, &d);
  g.step(0.01);
  EXPECT_EQ(g.r.outputs<Imu>("imu").size(), before + 1);
}

TEST(ArDrone2At, NumbersStrictlyIncreaseAndCommandsComeEvery30ms) {
  Rig g({{"link_timeout_s", 10.0}, {"at_period_s", 0.03}});
  g.connect();
  const auto t0 = g.r.now();
  std::vector<std::string> all;
  std::vector<std::size_t> per_datagram;
  // one simulated second, read every 0.1 s
  for (int i = 1; i <= 10; ++i) {
    g.r.advance_to(t0 + from_seconds(0.1 * i));
    for (auto& d : g.drone.at_datagrams(20)) {
      std::size_t n = 0;
      for (std::size_t s = 0, e; (e = d.find('\r', s)) != std::string::npos; s = e + 1, ++n)
        all.push_back(d.substr(s, e - s));
      per_datagram.push_back(n);
      EXPECT_EQ(d.back(), '\r');
    }
  }
  // every 30 ms (the SDK's period, below the 50 ms bound): 33 or 34 datagrams in 1 s, each with
  // an AT*REF and an AT*PCMD
  EXPECT_GE(per_datagram.size(), 33u);
  EXPECT_LE(per_datagram.size(), 34u);
  EXPECT_EQ(Rig::only(all, "AT*REF").size(), per_datagram.size());
  EXPECT_EQ(Rig::only(all, "AT*PCMD").size(), per_datagram.size());
  long long last = 0;
  for (auto& l : all) {
    const long long s = args(l)[0];
    EXPECT_GT(s, last) << l;
    last = s;
  }
}

// at_sender: thread (the default, for flying): the AT datagrams keep coming on the thread's own
// CLOCK_MONOTONIC deadlines while the executor runs no callback at all (here the runner is not
// stepped for a second of wall time; the timer sender would send nothing), numbered strictly
// upwards; a velocity command older than cmd_timeout_s is judged by the sender itself and
// becomes a hover (zero PCMD) without any callback running.
TEST(ArDrone2At, ThreadSenderKeepsSendingWhileNoCallbackRuns) {
  Rig g({{"link_timeout_s", 30.0}, {"at_sender", "thread"}, {"cmd_timeout_s", 0.3}});
  g.r.start();
  ASSERT_GE(g.drone.wakeups(), 1);
  g.navdata(kDemoState, nullptr);
  VelocityCommand c;
  c.stamp = g.r.now();
  c.vx = 0.5;
  g.r.push("cmd", c);
  g.step(0.01);
  g.drone.at_lines(5);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> all;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(1))
    for (auto& l : g.drone.at_lines(20)) all.push_back(l);
  const auto refs = Rig::only(all, "AT*REF"), pcmds = Rig::only(all, "AT*PCMD");
  // 33 at 30 ms; the bound leaves room for a loaded (sanitizer) machine, and 0 is what the
  // executor's timer would give
  EXPECT_GE(refs.size(), 10u);
  EXPECT_EQ(pcmds.size(), refs.size());
  long long last = 0;
  for (auto& l : all) {
    const long long s = args(l)[0];
    EXPECT_GT(s, last) << l;
    last = s;
  }
  ASSERT_FALSE(pcmds.empty());
  EXPECT_EQ(args(pcmds.back())[1], 0) << "after cmd_timeout_s the sender hovers: " << pcmds.back();
  g.step(0.01);  // a callback reports what the thread counted
  EXPECT_GE(g.r.counter("at_sent"), static_cast<std::int64_t>(refs.size()));
  EXPECT_EQ(g.r.counter("hover_timeouts"), 1);
  g.r.stop();
}

TEST(ArDrone2At, WatchdogBitGetsComwdg) {
  Rig g({{"link_timeout_s", 10.0}});
  g.connect();
  fake::Demo d;
  EXPECT_FALSE(Rig::has(g.drone.at_lines(40), "AT*COMWDG"));
  g.navdata(kDemoState | state_bit::kComWatchdog, &d);
  g.step(0.035);
  EXPECT_TRUE(Rig::has(g.drone.at_lines(), "AT*COMWDG="));
  g.navdata(kDemoState, &d);  // reset by the drone
  g.step(0.035);
  g.drone.at_lines(10);
  g.step(0.035);
  EXPECT_FALSE(Rig::has(g.drone.at_lines(), "AT*COMWDG"));
  EXPECT_GE(g.r.counter("watchdog_resets"), 1);
}

TEST(ArDrone2At, VelocityCommandsThenHoverOnTimeout) {
  Rig g({{"link_timeout_s", 10.0},
         {"cmd_timeout_s", 0.3},
         {"max_speed_xy", 1.0},
         {"max_speed_z", 0.5},
         {"max_yaw_rate_deg", 100.0}});
  g.connect();
  g.r.push("cmd", cmd(0.5, -0.25, -0.25, 0.5));
  g.step(0.1);
  auto p = Rig::only(g.drone.at_lines(), "AT*PCMD");
  ASSERT_FALSE(p.empty());
  auto a = args(p.back());
  EXPECT_EQ(a[1], 1);
  EXPECT_FLOAT_EQ(as_float(a[2]), 0.25f);                  // roll right
  EXPECT_FLOAT_EQ(as_float(a[3]), -0.5f);                  // nose down: forward
  EXPECT_FLOAT_EQ(as_float(a[4]), -0.5f);                  // down, half of max_speed_z
  EXPECT_NEAR(as_float(a[5]), -0.5 / (100 * kDeg), 1e-6);  // left turn: negative yaw
  g.step(0.4);
  p = Rig::only(g.drone.at_lines(), "AT*PCMD");
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(p.back().substr(p.back().find(',')), ",0,0,0,0,0");  // hover mode
  EXPECT_EQ(g.r.counter("hover_timeouts"), 1);
  EXPECT_EQ(g.r.last<ControllerState>("status")->state, "hover_no_command");
  auto h = cmd(0.5, 0, 0, 0);
  h.hover = true;
  g.r.push("cmd", h);
  g.step(0.05);
  p = Rig::only(g.drone.at_lines(), "AT*PCMD");
  EXPECT_EQ(p.back().substr(p.back().find(',')), ",0,0,0,0,0");
  g.r.push("cmd", cmd(NAN, 0, 0, 0));
  g.step(0.01);
  EXPECT_EQ(g.r.counter("dropped_nan_command"), 1);
}

TEST(ArDrone2Actions, TakeOffLandEmergency) {
  using A = VelocityCommand::Action;
  Rig g({{"link_timeout_s", 10.0}, {"emergency_max_s", 0.5}});
  // before the drone answered: take-off dropped
  g.r.start();
  g.r.push("cmd", cmd(0, 0, 0, 0, A::kTakeOff));
  g.step(0.01);
  EXPECT_EQ(g.r.counter("dropped_not_connected"), 1);
  g.drone.wakeups();
  g.drone.at_lines(5);
  fake::Demo d;
  g.navdata(kDemoState, &d);
  g.step(0.035);
  g.drone.at_lines(5);
  g.r.push("cmd", cmd(0, 0, 0, 0, A::kTakeOff));
  g.step(0.1);
  auto lines = g.drone.at_lines();
  ASSERT_TRUE(Rig::has(lines, "AT*FTRIM="));  // flat trim on the ground first
  auto refs = Rig::only(lines, "AT*REF");
  ASSERT_GE(refs.size(), 3u);
  for (auto& r : refs) EXPECT_EQ(args(r)[1], 0x11540200) << r;  // held while flying is wanted
  g.navdata(kDemoState | state_bit::kFlying, &d);
  g.r.push("cmd", cmd(0, 0, 0, 0, A::kLand));
  g.step(0.1);
  refs = Rig::only(g.drone.at_lines(), "AT*REF");
  ASSERT_FALSE(refs.empty());
  EXPECT_EQ(args(refs.back())[1], 0x11540000);
  EXPECT_EQ(Rig::only(g.drone.at_lines(5), "AT*FTRIM").size(), 0u);
  // emergency: bit 8 until the drone reports emergency, then not again
  g.r.push("cmd", cmd(0, 0, 0, 0, A::kEmergency));
  g.step(0.1);
  refs = Rig::only(g.drone.at_lines(), "AT*REF");
  ASSERT_FALSE(refs.empty());
  for (auto& r : refs) EXPECT_EQ(args(r)[1], 0x11540100) << r;
  g.navdata(kDemoState | state_bit::kEmergency, &d);
  g.step(0.1);
  refs = Rig::only(g.drone.at_lines(), "AT*REF");
  EXPECT_EQ(args(refs.back())[1], 0x11540000);
  EXPECT_EQ(g.r.counter("emergency_confirmed"), 1);
  EXPECT_EQ(g.r.last<ControllerState>("status")->state, "drone_emergency");
  // take-off while the drone is in emergency: bit 8 (leave emergency) first, then take-off
  g.r.push("cmd", cmd(0, 0, 0, 0, A::kTakeOff));
  g.step(0.1);
  refs = Rig::only(g.drone.at_lines(), "AT*REF");
  EXPECT_EQ(args(refs.back())[1], 0x11540100);
  g.navdata(kDemoState, &d);
  g.step(0.1);
  refs = Rig::only(g.drone.at_lines(), "AT*REF");
  EXPECT_EQ(args(refs.back())[1], 0x11540200);
}

TEST(ArDrone2Actions, EmergencyIsReleasedWhenTheDroneNeverConfirms) {
  Rig g({{"link_timeout_s", 10.0}, {"emergency_max_s", 0.2}});
  g.connect();
  g.r.push("cmd", cmd(0, 0, 0, 0, VelocityCommand::Action::kEmergency));
  g.step(0.1);
  EXPECT_EQ(args(Rig::only(g.drone.at_lines(), "AT*REF").back())[1], 0x11540100);
  g.step(0.2);
  g.drone.at_lines(5);
  g.step(0.05);
  EXPECT_EQ(args(Rig::only(g.drone.at_lines(), "AT*REF").back())[1], 0x11540000);
  EXPECT_EQ(g.r.counter("emergency_unconfirmed"), 1);
}

TEST(ArDrone2Battery, LowBatteryLandsOnceAndRefusesTakeOff) {
  Rig g({{"link_timeout_s", 10.0}, {"battery_land_percent", 15}});
  g.connect();
  g.r.push("cmd", cmd(0, 0, 0, 0, VelocityCommand::Action::kTakeOff));
  g.step(0.05);
  fake::Demo d;
  d.battery = 16;
  g.navdata(kDemoState | state_bit::kFlying, &d);
  g.step(0.05);
  EXPECT_EQ(args(Rig::only(g.drone.at_lines(), "AT*REF").back())[1], 0x11540200);
  d.battery = 14;
  g.navdata(kDemoState | state_bit::kFlying, &d);
  g.step(0.05);
  d.battery = 13;
  g.navdata(kDemoState | state_bit::kFlying, &d);
  g.step(0.05);
  EXPECT_EQ(args(Rig::only(g.drone.at_lines(), "AT*REF").back())[1], 0x11540000);  // land
  EXPECT_EQ(g.r.counter("battery_land"), 1);
  auto st = g.r.last<ControllerState>("status");
  EXPECT_EQ(st->state, "battery_low");
  EXPECT_EQ(st->level, ControllerState::Level::kAlert);
  g.r.push("cmd", cmd(0, 0, 0, 0, VelocityCommand::Action::kTakeOff));
  g.step(0.05);
  EXPECT_EQ(args(Rig::only(g.drone.at_lines(), "AT*REF").back())[1], 0x11540000);
  EXPECT_EQ(g.r.counter("takeoff_refused_battery"), 1);
}

TEST(ArDrone2Link, LossIsReportedCommandsHoverAndNumberingRestarts) {
  Rig g({{"link_timeout_s", 0.5}, {"cmd_timeout_s", 5.0}, {"wakeup_retry_s", 0.2}});
  g.connect();
  fake::Demo d;
  for (int i = 0; i < 5; ++i) {
    g.navdata(kDemoState, &d);
    g.step(0.1);
  }
  g.r.push("cmd", cmd(0.5, 0, 0, 0));
  g.step(0.1);
  auto p = Rig::only(g.drone.at_lines(), "AT*PCMD");
  EXPECT_EQ(args(p.back())[1], 1);
  EXPECT_EQ(g.r.counter("link_lost"), 0);
  g.step(0.35);
  EXPECT_EQ(g.r.counter("link_lost"), 1);
  auto st = g.r.last<ControllerState>("status");
  EXPECT_EQ(st->state, "link_lost");
  EXPECT_EQ(st->level, ControllerState::Level::kAlert);
  EXPECT_EQ(st->reason, "no navdata for more than 0.50 s");
  // after the loss: hover mode even with a fresh command, numbers from 1 again, wake-ups resent
  g.r.push("cmd", cmd(0.5, 0, 0, 0));
  g.step(0.3);
  auto lines = g.drone.at_lines();
  bool restarted = false;
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (args(lines[i])[0] < args(lines[i - 1])[0]) {
      restarted = true;
      EXPECT_EQ(args(lines[i])[0], 1) << lines[i];
    }
  EXPECT_TRUE(restarted);
  p = Rig::only(lines, "AT*PCMD");
  EXPECT_EQ(p.back().substr(p.back().find(',')), ",0,0,0,0,0");
  EXPECT_GE(g.drone.wakeups(), 1);
  g.step(2.0);
  EXPECT_EQ(g.r.counter("link_lost"), 1);  // once per loss
  g.navdata(kDemoState, &d);
  g.step(0.02);
  EXPECT_EQ(g.r.last<ControllerState>("status")->state, "link_restored");
}

TEST(ArDrone2Sockets, BadAddressIsReportedNotThrown) {
  auto r = NodeRunner::of<ArDrone2>({{"bind_ip", "not-an-ip"}, {"video", false}});
  r.advance_to(from_seconds(0.2));
  EXPECT_EQ(r.counter("socket_failed"), 1);
  EXPECT_EQ(r.last<ControllerState>("status")->state, "socket_failed");
}

TEST(ArDrone2Stop, HoversAndLandsWhenTheGraphStops) {
  {
    Rig g({{"link_timeout_s", 10.0}});
    g.connect();
    g.r.push("cmd", cmd(0.5, 0, 0, 0, VelocityCommand::Action::kTakeOff));
    g.step(0.1);
    g.drone.at_lines(10);
    g.r.stop();
    auto d = g.drone.at_datagrams();
    ASSERT_EQ(d.size(), 3u);
    long long last = 0;
    for (auto& s : d) {
      for (std::size_t b = 0, e; (e = s.find('\r', b)) != std::string::npos; b = e + 1) {
        const long long n = args(s.substr(b, e - b))[0];
        EXPECT_GT(n, last) << s;  // in the order they are sent
        last = n;
      }
      EXPECT_NE(s.find("AT*REF="), std::string::npos);
      EXPECT_NE(s.find(",290717696\r"), std::string::npos);  // land
      EXPECT_NE(s.find(",0,0,0,0,0\r"), std::string::npos);  // hover
    }
  }
  {
    Rig g({{"link_timeout_s", 10.0}, {"land_on_stop", false}});
    g.connect();
    g.r.stop();
    auto d = g.drone.at_datagrams();
    ASSERT_EQ(d.size(), 3u);
    for (auto& s : d) EXPECT_EQ(s.find("AT*REF"), std::string::npos);
  }
}

TEST(ArDrone2Calibration, MissingFileIsAClearError) {
  try {
    NodeRunner::of<ArDrone2>({{"calibration", "/nonexistent/front.yaml"}, {"video", false}});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/front.yaml"), std::string::npos) << e.what();
  }
}

TEST(ArDrone2Video, ReconnectsAfterTheStreamEndsAndDropsOtherCodecs) {
  fake::VideoServer server;
  Rig g({{"link_timeout_s", 10.0},
         {"video", true},
         {"video_port", server.port()},
         {"video_retry_s", 0.5}});
  g.r.start();
  ASSERT_TRUE(server.accept_client());
  g.step(0.02);
  EXPECT_EQ(g.r.counter("video_connects"), 1);
  // a P264 frame (codec 2, the AR.Drone 1.0's): framed right, not decodable here
  PaveHeader h;
  h.codec = 2;
  h.payload_size = 100;
  auto f = pave_header(h);
  f.resize(f.size() + 100, 0x11);
  server.send(f);
  fake::settle();
  g.step(0.02);
  EXPECT_EQ(g.r.counter("video_frames"), 1);
  EXPECT_EQ(g.r.counter("dropped_video_codec"), 1);
  EXPECT_EQ(g.r.counter("images"), 0);
  server.drop_client();  // the drone closes the stream
  fake::settle();
  g.step(0.02);
  EXPECT_EQ(g.r.counter("video_disconnected"), 1);
  g.step(0.3);
  EXPECT_EQ(g.r.counter("video_connects"), 1);  // not before video_retry_s
  g.step(0.3);
  EXPECT_EQ(g.r.counter("video_connects"), 2);
  EXPECT_TRUE(server.accept_client());
  g.step(0.02);
  EXPECT_EQ(g.r.counter("video_connected"), 2);
  EXPECT_EQ(g.r.counter("video_connect_failed"), 0);
}

TEST(ArDrone2Video, APortThatRefusesIsAFailedConnectNotADisconnection) {
  int port = 0;
  close(fake::bound_udp(port));  // a loopback port nobody listens on (TCP)
  Rig g({{"link_timeout_s", 10.0}, {"video", true}, {"video_port", port}, {"video_retry_s", 0.2}});
  g.r.start();
  g.step(0.5);
  EXPECT_EQ(g.r.counter("video_connects"), 3);
  EXPECT_EQ(g.r.counter("video_connect_failed"), 3);
  EXPECT_EQ(g.r.counter("video_disconnected"), 0);
  EXPECT_EQ(g.r.counter("video_connected"), 0);
}

TEST(ArDrone2Calibration, FileBecomesTheImagesCameraModel) {
  const std::string path = "/tmp/dfg_ar_drone2_cal_" + std::to_string(getpid()) + ".yaml";
  dfg::drivers::CameraCalibration cal;
  cal.width = 640;
  cal.height = 360;
  cal.K = cv::Matx33d(561.5, 0, 320.25, 0, 560.75, 181.5, 0, 0, 1);
  cal.distortion = {-0.5, 0.25, 0.01, -0.005, 0.125};
  dfg::drivers::write_camera_calibration(path, cal);
  const auto c = dfg::drivers::camera_model(load_calibration(path), 640, 360);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 360);
  EXPECT_EQ(c.fx, 561.5);
  EXPECT_EQ(c.fy, 560.75);
  EXPECT_EQ(c.cx, 320.25);
  EXPECT_EQ(c.cy, 181.5);
  EXPECT_EQ(c.k1, -0.5);
  EXPECT_EQ(c.k2, 0.25);
  EXPECT_EQ(c.p1, 0.01);
  EXPECT_EQ(c.p2, -0.005);
  EXPECT_EQ(c.k3, 0.125);
  // the rational model (8 terms) does not fit dfg.msg.Image's camera: refused at start, with
  // the file named
  // a relative path is the graph folder's (NodeEnv), and the node reads it
  const std::string name = path.substr(path.rfind('/') + 1);
  EXPECT_NO_THROW(NodeRunner::of<ArDrone2>({{"calibration", name}, {"video", false}}, "under_test",
                                           dfg::NodeEnv("/tmp", "", nullptr)));
  try {  // not in the working directory: the error names the graph folder's path
    NodeRunner::of<ArDrone2>({{"calibration", name}, {"video", false}}, "under_test",
                             dfg::NodeEnv("/nonexistent-graph-dir", "", nullptr));
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-graph-dir/" + name), std::string::npos)
        << e.what();
  }
  cal.distortion = {-0.5, 0.25, 0.01, -0.005, 0.125, 0.1, 0, 0};
  dfg::drivers::write_camera_calibration(path, cal);
  try {
    NodeRunner::of<ArDrone2>({{"calibration", path}, {"video", false}});
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("k3"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}
