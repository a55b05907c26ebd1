// Dynamics: a step command reaches the commanded velocity with the configured first-order lag;
// the drone hovers when commands stop; flown into a box it raises the collision flag when its
// body sphere touches the box, at the time the lag's closed form says.
#include <gtest/gtest.h>

#include <cmath>

#include "dfg/testing.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "drone_source.hpp"
#include "test_util.hpp"

using dfg::msg::GroundTruthState;
using dfg::msg::Pose;
using dfg::msg::VelocityCommand;
using dfg::testing::NodeRunner;
using namespace dfg::drone_source::test;

namespace {

dfg::Value::Map calm(const std::string& scene, dfg::Value::Map extra = {}) {
  dfg::Value::Map p{
      {"fps", 0.0}, {"turbulence_velocity", 0.0}, {"turbulence_yaw_rate", 0.0}, {"scene", scene}};
  for (auto& [k, v] : extra) p[k] = v;
  return p;
}

void hold(NodeRunner& r, VelocityCommand c, double seconds, double every = 0.1) {
  const dfg::Nanos end = r.now() + dfg::from_seconds(seconds);
  while (r.now() < end) {
    c.stamp = r.now();
    r.push("cmd", c);
    r.advance_to(std::min(end, r.now() + dfg::from_seconds(every)));
  }
}

// Ground-truth camera position in W at stamp t (exact stamp required).
const Pose* at(const std::vector<std::shared_ptr<const Pose>>& v, double t) {
  for (const auto& p : v)
    if (std::abs(dfg::to_seconds(p->stamp) - t) < 1e-4) return p.get();
  return nullptr;
}

}  // namespace

TEST(Dynamics, StepCommandFollowsTheFirstOrderLag) {
  const double tau = 0.4, v = 1.0;
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
      calm(write_temp("open.yaml", "objects: [{name: ground, type: ground}]\n"),
           {{"velocity_tau", tau}}));
  r.advance_to(0);
  VelocityCommand c;
  c.vx = v;  // forward = W's z (the camera looks forward)
  hold(r, c, 3.0);
  auto gt = r.outputs<Pose>("ground_truth");
  // closed form of the lag from rest: z(t) = v (t - tau (1 - exp(-t/tau))), speed v (1 -
  // exp(-t/tau))
  int checked = 0;
  for (std::size_t i = 1; i + 1 < gt.size(); ++i) {
    double t = dfg::to_seconds(gt[i]->stamp);
    double z = v * (t - tau * (1 - std::exp(-t / tau)));
    ASSERT_NEAR(gt[i]->T.t.z, z, 2e-3) << "t = " << t;  // the command starts on the 1-ms grid
    double dt = dfg::to_seconds(gt[i + 1]->stamp - gt[i - 1]->stamp);
    double speed = (gt[i + 1]->T.t.z - gt[i - 1]->T.t.z) / dt;
    ASSERT_NEAR(speed, v * (1 - std::exp(-t / tau)), 0.01) << "t = " << t;
    EXPECT_NEAR(gt[i]->T.t.x, 0, 1e-9);
    EXPECT_NEAR(gt[i]->T.t.y, 0, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 400);
  // 63 % of the step after one time constant (the IMU sample nearest to tau: 68 / 170 s)
  const Pose* a = at(gt, 68 / 170.0);
  const Pose* b = at(gt, 67 / 170.0);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR((a->T.t.z - b->T.t.z) * 170.0, v * (1 - std::exp(-1.0)), 0.01);

  // commands stop: after cmd_timeout (0.5 s) the drone decelerates with the same lag and hovers
  r.clear_outputs();
  r.advance(dfg::from_seconds(4.0));
  gt = r.outputs<Pose>("ground_truth");
  double z_end = gt.back()->T.t.z, z_before = gt[gt.size() - 20]->T.t.z;
  EXPECT_NEAR(z_end, z_before, 1e-4);  // stopped
  // distance covered after the last command: 0.5 s at speed v, then the lag's tail v tau
  double t_last = 3.0 - 0.1;  // the last command was sent 0.1 s before the end of hold()
  double z_stop = v * (t_last + 0.5 - tau * (1 - std::exp(-(t_last + 0.5) / tau))) +
                  v * (1 - std::exp(-(t_last + 0.5) / tau)) * tau;
  EXPECT_NEAR(z_end, z_stop, 5e-3);
}

TEST(Dynamics, YawRateFollowsItsLag) {
  const double tau = 0.25, w = 0.6;
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
      calm(write_temp("open2.yaml", "objects: [{name: ground, type: ground}]\n"),
           {{"yaw_rate_tau", tau}}));
  r.advance_to(0);
  VelocityCommand c;
  c.yaw_rate = w;
  hold(r, c, 2.0);
  auto gt = r.outputs<Pose>("ground_truth");
  for (const auto& p : gt) {
    double t = dfg::to_seconds(p->stamp);
    double yaw = w * (t - tau * (1 - std::exp(-t / tau)));
    // turning left about Q's z (up) is turning about -y_C: R_WC = Ry(-yaw); its (0,2) = -sin(yaw)
    ASSERT_NEAR(p->T.R[2], -std::sin(yaw), 2e-3) << t;
    ASSERT_NEAR(p->T.R[0], std::cos(yaw), 2e-3) << t;
  }
}

// altitude_hold_tau: the gusts' vertical drift is taken back (as the AR.Drone's ultrasonic
// altitude loop does), the horizontal drift is the same gust for gust, and commanded vertical
// motion is not changed.
TEST(Dynamics, AltitudeHoldTakesBackTheGustsVerticalDriftOnly) {
  const std::string scene = write_temp("open3.yaml", "objects: [{name: ground, type: ground}]\n");
  auto hover = [&](double hold_tau, std::uint64_t seed) {
    dfg::Value::Map p{{"fps", 0.0},
                      {"seed", static_cast<std::int64_t>(seed)},
                      {"turbulence_velocity", 0.1},
                      {"scene", scene},
                      {"altitude_hold_tau", hold_tau}};
    auto r = NodeRunner::of<dfg::drone_source::DroneSource>(p);
    r.advance_to(dfg::from_seconds(60.0));
    return r.outputs<Pose>("ground_truth");
  };
  double free_sq = 0, held_sq = 0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto drift = hover(0.0, seed), held = hover(1.0, seed);
    ASSERT_EQ(drift.size(), held.size());
    for (std::size_t i = 0; i < drift.size(); i += 17) {
      // W: y down; x and z horizontal
      ASSERT_NEAR(held[i]->T.t.x, drift[i]->T.t.x, 1e-9);
      ASSERT_NEAR(held[i]->T.t.z, drift[i]->T.t.z, 1e-9);
      free_sq += drift[i]->T.t.y * drift[i]->T.t.y;
      held_sq += held[i]->T.t.y * held[i]->T.t.y;
      ++n;
    }
  }
  const double free_rms = std::sqrt(free_sq / n), held_rms = std::sqrt(held_sq / n);
  // gusts of 0.1 m/s std, 1 s correlation: a random walk of about 0.14 m/sqrt(s) without the
  // hold; held with 1 s, a stationary spread of about 0.07 m
  EXPECT_GT(free_rms, 0.3) << free_rms;
  EXPECT_LT(held_rms, 0.12) << held_rms;

  // calm air, a commanded climb: the same path with and without the hold
  auto climb = [&](double hold_tau) {
    auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
        calm(scene, {{"altitude_hold_tau", hold_tau}}));
    r.advance_to(0);
    VelocityCommand c;
    c.vz = 0.5;
    hold(r, c, 2.0);
    return r.outputs<Pose>("ground_truth");
  };
  const auto a = climb(0.0), b = climb(1.0);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_LT(a.back()->T.t.y, -0.5);  // climbed (W y is down)
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i]->T.t.y, b[i]->T.t.y, 1e-12);
}

TEST(Dynamics, FlownIntoABoxTheCollisionFlagRisesOnContact) {
  // box face at x = 2.75 (S); the body sphere (r = 0.25) touches it when the centre is at 2.5
  const char* scene = R"(
drone: {position: [0, 0, 1.0]}
objects:
  - {name: ground, type: ground}
  - {name: crate, type: box, position: [3.0, 0, 0], size: [0.5, 1.0, 2.0]}
)";
  const double tau = 0.4, v = 1.0;
  for (const char* mode : {"continue", "stop"}) {
    auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
        calm(write_temp("crate.yaml", scene), {{"velocity_tau", tau}, {"on_collision", mode}}));
    r.advance_to(0);
    VelocityCommand c;
    c.vx = v;
    hold(r, c, 4.0);
    // contact time from the closed form: x(t) = v (t - tau (1 - e^{-t/tau})) = 2.5
    double tc = 2.5;
    for (int i = 0; i < 50; ++i) tc = 2.5 / v + tau * (1 - std::exp(-tc / tau));
    auto truth = r.outputs<GroundTruthState>("truth_state");
    const GroundTruthState* first = nullptr;
    for (const auto& g : truth) {
      double t = dfg::to_seconds(g->stamp);
      if (!g->collided && !first) {
        ASSERT_LT(t, tc + 1e-3) << mode;
        double x = v * (t - tau * (1 - std::exp(-t / tau)));
        ASSERT_NEAR(g->nearest_distance, 2.5 - x, 2e-3) << t;  // clearance from the body's surface
        EXPECT_EQ(g->nearest_obstacle, "crate");
      } else if (!first) {
        first = g.get();
      }
    }
    ASSERT_TRUE(first) << mode;
    double t1 = dfg::to_seconds(first->stamp);
    EXPECT_GE(t1, tc - 1e-3);
    EXPECT_LE(t1, tc + 1.0 / 170 + 1e-3);  // the first truth sample after contact
    EXPECT_EQ(first->obstacle, "crate");
    EXPECT_EQ(r.counter("collisions"), 1) << mode;
    auto gt = r.outputs<Pose>("ground_truth");
    if (std::string(mode) == "stop") {
      EXPECT_NEAR(gt.back()->T.t.z, gt[gt.size() - 100]->T.t.z, 1e-12);  // stuck where it hit
      EXPECT_TRUE(truth.back()->collided);
    } else {
      EXPECT_GT(gt.back()->T.t.z, 3.0);  // flew on through
    }
  }
}
