// tello against a scripted Tello peer on loopback (UDP sockets on ephemeral ports).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "dfg/testing.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/scalar.hpp"
#include "tello.hpp"

using dfg::from_seconds;
using dfg::msg::ControllerState;
using dfg::msg::Imu;
using dfg::msg::Scalar;
using dfg::msg::VelocityCommand;
using dfg::testing::NodeRunner;

namespace {

constexpr double kDeg = M_PI / 180.0;

/// The drone's side: a command socket (replies go to the sender) and a sender for state.
class TelloPeer {
 public:
  TelloPeer() {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
  }
  ~TelloPeer() { close(fd_); }
  int port() const { return port_; }
  /// Every datagram that arrives within `wait_ms` of the last one.
  std::vector<std::string> receive(int wait_ms = 100) {
    std::vector<std::string> out;
    pollfd p{fd_, POLLIN, 0};
    while (poll(&p, 1, wait_ms) > 0) {
      char buf[2048];
      socklen_t n = sizeof from_;
      const ssize_t k = recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from_), &n);
      if (k > 0) out.emplace_back(buf, static_cast<std::size_t>(k));
      wait_ms = 5;
    }
    return out;
  }
  void reply(const std::string& text) {
    sendto(fd_, text.data(), text.size(), 0, reinterpret_cast<sockaddr*>(&from_), sizeof from_);
    settle();
  }
  void send_state(int state_port, const std::string& text) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(state_port));
    sendto(fd_, text.data(), text.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    settle();
  }
  static void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(2)); }

 private:
  int fd_ = -1;
  int port_ = 0;
  sockaddr_in from_{};
};

int free_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  close(fd);
  return ntohs(a.sin_port);
}

std::string state_text(int pitch, int roll, int yaw, int vgx, int vgy, int vgz, int bat,
                       int h = 50) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "pitch:%d;roll:%d;yaw:%d;vgx:%d;vgy:%d;vgz:%d;templ:%d;temph:%d;tof:%d;h:%d;bat:%d;"
                "baro:%.2f;time:%d;agx:%.2f;agy:%.2f;agz:%.2f;\r\n",
                pitch, roll, yaw, vgx, vgy, vgz, 63, 66, h + 10, h, bat, 184.63, 12, -8.0, 3.0,
                -999.0);
  return buf;
}

struct Rig {
  TelloPeer peer;
  int state_port = free_udp_port();
  NodeRunner r;
  explicit Rig(dfg::Value::Map extra = {}) : r(NodeRunner::of<dfg::tello::Tello>(params(extra))) {}
  dfg::Value::Map params(const dfg::Value::Map& extra) const {
    dfg::Value::Map m{{"drone_ip", "127.0.0.1"},
                      {"bind_ip", "127.0.0.1"},
                      {"command_port", peer.port()},
                      {"state_port", state_port},
                      {"rc_rate_hz", 20.0},
                      {"poll_rate_hz", 100.0},
                      {"video", false}};  // video: tello_video_test.cpp
    for (auto& [k, v] : extra) m[k] = v;
    return m;
  }
  /// Starts the node and completes the handshake at t = 0.
  void connect() {
    r.start();
    auto got = peer.receive();
    ASSERT_EQ(got, std::vector<std::string>{"command"});
    peer.reply("ok");
    r.advance_to(r.now() + from_seconds(0.01));
  }
  std::vector<std::string> only_rc(const std::vector<std::string>& v) {
    std::vector<std::string> o;
    for (auto& s : v)
      if (s.rfind("rc ", 0) == 0) o.push_back(s);
    return o;
  }
  std::vector<std::string> not_rc(const std::vector<std::string>& v) {
    std::vector<std::string> o;
    for (auto& s : v)
      if (s.rfind("rc ", 0) != 0) o.push_back(s);
    return o;
  }
};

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

TEST(TelloHandshake, CommandIsRetriedUntilOkAndNoRcBefore) {
  Rig g({{"handshake_retry_s", 0.5}});
  g.r.start();
  EXPECT_EQ(g.peer.receive(), std::vector<std::string>{"command"});
  g.r.advance_to(from_seconds(0.45));
  EXPECT_TRUE(g.peer.receive(20).empty());  // no rc while not in SDK mode
  g.r.advance_to(from_seconds(0.55));
  EXPECT_EQ(g.peer.receive(), std::vector<std::string>{"command"});  // retried
  g.peer.reply("ok\r\n");
  g.r.advance_to(from_seconds(1.0));
  auto st = g.r.outputs<ControllerState>("status");
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st[0]->state, "connected");
  auto got = g.peer.receive();
  EXPECT_FALSE(g.only_rc(got).empty());
  EXPECT_TRUE(g.not_rc(got).empty());
  EXPECT_EQ(g.r.counter("handshakes_sent"), 2);
}

TEST(TelloState, RealDatagramBecomesNavdataInQ) {
  Rig g({{"link_timeout_s", 10.0}});
  g.connect();
  g.peer.send_state(g.state_port, state_text(3, -5, 90, 12, -4, 6, 87, 120));
  g.r.advance_to(g.r.now() + from_seconds(0.011));
  auto m = g.r.last<Imu>("imu");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->kind, Imu::Kind::kNavdata);
  EXPECT_NEAR(m->rot_x, -5 * kDeg, 1e-12);   // roll right-down positive = rotation about Q's x
  EXPECT_NEAR(m->rot_y, -3 * kDeg, 1e-12);   // nose-up pitch is negative about Q's y (left)
  EXPECT_NEAR(m->rot_z, -90 * kDeg, 1e-12);  // clockwise yaw is negative about Q's z (up)
  EXPECT_NEAR(m->v_x, 1.2, 1e-12);
  EXPECT_NEAR(m->v_y, 0.4, 1e-12);
  EXPECT_NEAR(m->v_z, -0.6, 1e-12);
  EXPECT_GT(m->stamp, 0);
  EXPECT_LE(m->stamp, g.r.now());
  EXPECT_EQ(g.r.last<Scalar>("battery")->value, 87.0);
  EXPECT_NEAR(g.r.last<Scalar>("height")->value, 1.2, 1e-12);
  // malformed datagrams: counted, dropped, nothing published
  for (const char* bad : {"pitch:1;roll:2;\r\n", "pitch:x;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;bat:50;",
                          "pitch:400;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;bat:50;", "ok"})
    g.peer.send_state(g.state_port, bad);
  g.r.advance_to(g.r.now() + from_seconds(0.011));
  EXPECT_EQ(g.r.counter("dropped_malformed_state"), 4);
  EXPECT_EQ(g.r.outputs<Imu>("imu").size(), 1u);
}

TEST(TelloRc, ValuesAndSteadyRate) {
  Rig g({{"max_speed_xy", 1.0},
         {"max_speed_z", 0.5},
         {"max_yaw_rate_deg", 100.0},
         {"link_timeout_s", 10.0},
         {"cmd_timeout_s", 0.5}});
  g.connect();
  g.peer.receive(10);
  const dfg::Nanos t0 = g.r.now();
  // forward 0.5, right 0.25, down 0.25 (half of z), turn left 0.5 rad/s = 28.6 deg/s
  for (int i = 0; i < 10; ++i) {
    g.r.push("cmd", cmd(0.5, -0.25, -0.25, 0.5));
    g.r.advance_to(t0 + from_seconds(0.1 * (i + 1)));
  }
  auto rc = g.only_rc(g.peer.receive());
  EXPECT_EQ(rc.size(), 20u);  // 20 Hz over 1 s
  for (const auto& s : rc) EXPECT_EQ(s, "rc 25 50 -50 -29");
  // beyond the limits: clamped to 100
  g.r.push("cmd", cmd(3.0, 3.0, 2.0, -5.0));
  g.r.advance_to(g.r.now() + from_seconds(0.05));
  rc = g.only_rc(g.peer.receive());
  ASSERT_FALSE(rc.empty());
  EXPECT_EQ(rc.back(), "rc -100 100 100 100");
  // hover flag: all zero
  auto h = cmd(0.5, 0, 0, 0);
  h.hover = true;
  g.r.push("cmd", h);
  g.r.advance_to(g.r.now() + from_seconds(0.05));
  rc = g.only_rc(g.peer.receive());
  ASSERT_FALSE(rc.empty());
  EXPECT_EQ(rc.back(), "rc 0 0 0 0");
}

TEST(TelloRc, HoversWhenCommandsStop) {
  Rig g({{"cmd_timeout_s", 0.3}, {"link_timeout_s", 10.0}});
  g.connect();
  g.r.push("cmd", cmd(1.0, 0, 0, 0));
  g.r.advance_to(g.r.now() + from_seconds(0.2));
  auto rc = g.only_rc(g.peer.receive());
  ASSERT_FALSE(rc.empty());
  EXPECT_EQ(rc.back(), "rc 0 100 0 0");
  g.r.advance_to(g.r.now() + from_seconds(0.4));
  rc = g.only_rc(g.peer.receive());
  ASSERT_FALSE(rc.empty());
  EXPECT_EQ(rc.back(), "rc 0 0 0 0");
  EXPECT_EQ(g.r.counter("hover_timeouts"), 1);
  EXPECT_EQ(g.r.last<ControllerState>("status")->state, "hover_no_command");
}

TEST(TelloActions, TakeOffLandEmergencyAndNaN) {
  Rig g({{"link_timeout_s", 10.0}});
  using A = VelocityCommand::Action;
  g.connect();
  g.peer.receive(10);
  g.r.push("cmd", cmd(0, 0, 0, 0, A::kTakeOff));
  g.r.step();
  EXPECT_EQ(g.not_rc(g.peer.receive()), std::vector<std::string>{"takeoff"});
  g.r.push("cmd", cmd(0, 0, 0, 0, A::kLand));
  g.r.step();
  EXPECT_EQ(g.not_rc(g.peer.receive()), std::vector<std::string>{"land"});
  g.r.push("cmd", cmd(0, 0, 0, 0, A::kEmergency));
  g.r.step();
  EXPECT_EQ(g.not_rc(g.peer.receive()), std::vector<std::string>{"emergency"});
  g.r.push("cmd", cmd(NAN, 0, 0, 0, A::kTakeOff));
  g.r.step();
  EXPECT_TRUE(g.not_rc(g.peer.receive(20)).empty());
  EXPECT_EQ(g.r.counter("dropped_nan_command"), 1);
}

TEST(TelloBattery, LowBatteryLandsOnceAndRefusesTakeOff) {
  Rig g({{"battery_land_percent", 15}, {"link_timeout_s", 10.0}});
  g.connect();
  g.peer.receive(10);
  g.peer.send_state(g.state_port, state_text(0, 0, 0, 0, 0, 0, 16));
  g.r.advance_to(g.r.now() + from_seconds(0.011));
  EXPECT_TRUE(g.not_rc(g.peer.receive(20)).empty());
  g.peer.send_state(g.state_port, state_text(0, 0, 0, 0, 0, 0, 14));
  g.r.advance_to(g.r.now() + from_seconds(0.011));
  g.peer.send_state(g.state_port, state_text(0, 0, 0, 0, 0, 0, 13));
  g.r.advance_to(g.r.now() + from_seconds(0.011));
  EXPECT_EQ(g.not_rc(g.peer.receive()), std::vector<std::string>{"land"});
  auto st = g.r.last<ControllerState>("status");
  EXPECT_EQ(st->state, "battery_low");
  EXPECT_EQ(st->level, ControllerState::Level::kAlert);
  g.r.push("cmd", cmd(0, 0, 0, 0, VelocityCommand::Action::kTakeOff));
  g.r.step();
  EXPECT_TRUE(g.not_rc(g.peer.receive(20)).empty());
  EXPECT_EQ(g.r.counter("takeoff_refused_battery"), 1);
}

TEST(TelloLink, LossIsReportedAndCountedAndRecoveryToo) {
  Rig g({{"link_timeout_s", 0.5}});
  g.connect();
  for (int i = 0; i < 5; ++i) {
    g.peer.send_state(g.state_port, state_text(0, 0, 0, 0, 0, 0, 80));
    g.r.advance_to(g.r.now() + from_seconds(0.1));
  }
  EXPECT_EQ(g.r.counter("link_lost"), 0);
  // the last datagram was read by the first poll after it was sent, 0.1 s before now
  g.r.advance_to(g.r.now() + from_seconds(0.35));
  EXPECT_EQ(g.r.counter("link_lost"), 0);
  g.r.advance_to(g.r.now() + from_seconds(0.1));
  EXPECT_EQ(g.r.counter("link_lost"), 1);
  auto st = g.r.last<ControllerState>("status");
  EXPECT_EQ(st->state, "link_lost");
  EXPECT_EQ(st->level, ControllerState::Level::kAlert);
  EXPECT_EQ(st->reason, "no state datagram for more than 0.50 s");
  g.r.advance_to(g.r.now() + from_seconds(2.0));
  EXPECT_EQ(g.r.counter("link_lost"), 1);  // once per loss
  g.peer.send_state(g.state_port, state_text(0, 0, 0, 0, 0, 0, 80));
  g.r.advance_to(g.r.now() + from_seconds(0.02));
  EXPECT_EQ(g.r.last<ControllerState>("status")->state, "link_restored");
}

TEST(TelloSockets, BadAddressIsReportedNotThrown) {
  auto r = NodeRunner::of<dfg::tello::Tello>({{"bind_ip", "not-an-ip"}});
  r.advance_to(from_seconds(0.2));
  EXPECT_EQ(r.counter("socket_failed"), 1);
  EXPECT_EQ(r.last<ControllerState>("status")->state, "socket_failed");
}

TEST(TelloStop, HoversAndLandsWhenTheGraphStops) {
  {
    Rig g({{"link_timeout_s", 10.0}});
    g.connect();
    g.r.push("cmd", cmd(1.0, 0, 0, 0));
    g.r.advance_to(g.r.now() + from_seconds(0.1));
    g.peer.receive(20);
    g.r.stop();
    EXPECT_EQ(g.peer.receive(), (std::vector<std::string>{"rc 0 0 0 0", "land"}));
  }
  {
    Rig g({{"link_timeout_s", 10.0}, {"land_on_stop", false}});
    g.connect();
    g.peer.receive(20);
    g.r.stop();
    EXPECT_EQ(g.peer.receive(), (std::vector<std::string>{"rc 0 0 0 0"}));
  }
}
