// The node as the executor sees it: contract, timers at the configured rates, determinism by
// seed, bad commands dropped and counted, the scene's duration, and the assisted-flight loop of
// thesis 6.6 closed through the cmd input.
#include <gtest/gtest.h>

#include "dfg/testing.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/scalar.hpp"
#include "drone_source.hpp"
#include "test_util.hpp"

using dfg::msg::GroundTruthState;
using dfg::msg::Image;
using dfg::msg::Imu;
using dfg::msg::VelocityCommand;
using dfg::testing::NodeRunner;
using namespace dfg::drone_source::test;

TEST(Node, ContractIsConsistentAndASource) {
  dfg::Contract c;
  dfg::drone_source::DroneSource::declare(c);
  EXPECT_TRUE(c.self_check().empty());
  EXPECT_TRUE(c.is_source());
  for (const char* out : {"image", "depth", "imu", "ground_truth", "truth_state", "operator_cmd"})
    EXPECT_TRUE(c.find_output(out)) << out;
  ASSERT_TRUE(c.find_input("cmd"));
  EXPECT_TRUE(c.find_input("cmd")->optional);
  EXPECT_THROW(NodeRunner::of<dfg::drone_source::DroneSource>({{"backend", "real_drone"}}),
               dfg::ValueError);
}

TEST(Node, DefaultSimulatorEmitsFramesAndNavdataAtTheirRates) {
  auto r =
      NodeRunner::of<dfg::drone_source::DroneSource>();  // built-in scene, 640x360 @ 10 fps, 170 Hz
  const dfg::Nanos imu_period = 5'882'353;               // 1/170 s
  r.advance_to(170 * imu_period);                        // just past 1 s
  auto images = r.outputs<Image>("image");
  ASSERT_EQ(images.size(), 11u);  // t = 0 and every 100 ms
  for (std::size_t i = 0; i < images.size(); ++i) {
    EXPECT_EQ(images[i]->stamp, static_cast<dfg::Nanos>(i) * 100'000'000);
    EXPECT_EQ(images[i]->encoding, Image::Encoding::kBgr8);
    EXPECT_TRUE(images[i]->consistent());
  }
  auto imu = r.outputs<Imu>("imu");
  ASSERT_EQ(imu.size(), 171u);
  EXPECT_EQ(imu[0]->stamp, 0);
  EXPECT_EQ(imu[1]->stamp, imu_period);
  EXPECT_EQ(imu[170]->stamp, 170 * imu_period);
  // ground truth and truth state at every IMU and image stamp, once each, in order
  auto gt = r.outputs<dfg::msg::Pose>("ground_truth");
  auto ts = r.outputs<GroundTruthState>("truth_state");
  EXPECT_EQ(gt.size(), ts.size());
  EXPECT_GE(gt.size(), 171u + 9u);
  for (std::size_t i = 1; i < gt.size(); ++i) EXPECT_LT(gt[i - 1]->stamp, gt[i]->stamp);
  EXPECT_FALSE(ts.back()->collided);
  EXPECT_TRUE(ts.back()->nearest_obstacle == "pylon_left" ||
              ts.back()->nearest_obstacle == "pylon_right");
  EXPECT_TRUE(r.outputs<Image>("depth").empty());  // off by default
  EXPECT_FALSE(r.finished());
}

TEST(Node, SameSeedSameRunOtherSeedOtherNoise) {
  auto run = [](int seed) {
    auto r = NodeRunner::of<dfg::drone_source::DroneSource>({{"seed", seed}, {"fps", 10.0}});
    r.advance_to(dfg::from_seconds(0.5));
    return std::make_pair(r.outputs<Image>("image"), r.outputs<Imu>("imu"));
  };
  auto a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.first.size(), b.first.size());
  for (std::size_t i = 0; i < a.first.size(); ++i) EXPECT_EQ(a.first[i]->data, b.first[i]->data);
  for (std::size_t i = 0; i < a.second.size(); ++i) {
    EXPECT_EQ(a.second[i]->v_x, b.second[i]->v_x);
    EXPECT_EQ(a.second[i]->rot_z, b.second[i]->rot_z);
  }
  EXPECT_NE(a.first.back()->data, c.first.back()->data);
  EXPECT_NE(a.second.back()->v_x, c.second.back()->v_x);
}

TEST(Node, NonFiniteCommandsAreDroppedAndCounted) {
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>({{"fps", 0.0}});
  VelocityCommand c;
  c.vx = std::nan("");
  r.push("cmd", c);
  VelocityCommand land;
  land.action = VelocityCommand::Action::kLand;
  r.push("cmd", land);
  r.advance_to(dfg::from_seconds(0.1));
  EXPECT_EQ(r.counter("dropped_nan_command"), 1);
  EXPECT_EQ(r.counter("unsupported_action"), 1);
  EXPECT_EQ(r.counter("errors"), 0);
}

TEST(Node, FinishesAfterTheDuration) {
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>({{"fps", 0.0}, {"duration", 2.0}});
  r.advance_to(dfg::from_seconds(1.99));
  EXPECT_FALSE(r.finished());
  r.advance_to(dfg::from_seconds(2.5));
  EXPECT_TRUE(r.finished());
  EXPECT_LE(r.last<Imu>("imu")->stamp, dfg::from_seconds(2.0));
}

TEST(Node, AssistedFlightWithoutAStopHitsThePylonAfterTheApproach) {
  // thesis 6.6 with a "controller" that forwards every operator command unchanged: the drone
  // flies 5 m at 0.5 m/s into the pylon; a real controller must stop it before this time
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
      {{"scene", repo_dir() + "/graphs/scenes/assisted_textured_pylon.yaml"},
       {"fps", 0.0},
       {"turbulence_velocity", 0.0},
       {"turbulence_yaw_rate", 0.0}});
  std::size_t forwarded = 0;
  double hit = -1;
  while (r.now() < dfg::from_seconds(15.0) && hit < 0) {
    r.advance(dfg::from_seconds(0.05));
    auto ops = r.outputs<VelocityCommand>("operator_cmd");
    for (; forwarded < ops.size(); ++forwarded) r.push("cmd", ops[forwarded]);
    for (const auto& g : r.outputs<GroundTruthState>("truth_state"))
      if (g->collided) {
        hit = dfg::to_seconds(g->stamp);
        EXPECT_EQ(g->obstacle, "pylon");
        break;
      }
  }
  ASSERT_GT(forwarded, 100u);  // 10 Hz from t = 0
  // the operator starts at 2 s; at the drone's height (1 m) the pylon's surface is 5.08 m ahead
  // (radius 0.217 m there), the body touches it 0.25 m earlier; the lag adds tau = 0.4 s
  const double expected = 2.0 + (5.3 - (0.3 - 0.15 / 1.8) - 0.25) / 0.5 + 0.4;
  std::printf("assisted approach without a stop: contact at %.2f s\n", hit);
  EXPECT_NEAR(hit, expected, 0.15);
  // without cmd the drone does not move by itself in assisted mode
  auto idle = NodeRunner::of<dfg::drone_source::DroneSource>(
      {{"scene", repo_dir() + "/graphs/scenes/assisted_textured_pylon.yaml"},
       {"fps", 0.0},
       {"turbulence_velocity", 0.0},
       {"turbulence_yaw_rate", 0.0}});
  idle.advance_to(dfg::from_seconds(6.0));
  EXPECT_NEAR(idle.last<dfg::msg::Pose>("ground_truth")->T.t.z, 0.0, 1e-9);
  EXPECT_EQ(idle.outputs<VelocityCommand>("operator_cmd").size(), 60u);
}

TEST(Node, TheAltimeterMeasuresTheFloorThenTheBoxTheDroneFliesOver) {
  // 1 m up, flown forward at 0.5 m/s over a 0.4 m high box from x = 2 to 3 (S)
  const std::string scene = write_temp("over_box.yaml", R"(
scene: over_box
drone: {position: [0, 0, 1.0]}
objects:
  - {name: floor, type: ground, texture: {kind: noise}}
  - {name: box, type: box, position: [2.5, 0, 0], size: [1.0, 1.0, 0.4], texture: {kind: noise}}
operator:
  mode: direct
  start: 0.5
  commands:
    - {t: 0.0, vx: 0.5}
)");
  auto run = [&](double rate) {
    auto r = NodeRunner::of<dfg::drone_source::DroneSource>({{"scene", scene},
                                                             {"fps", 0.0},
                                                             {"sonar_rate_hz", rate},
                                                             {"sonar_noise", 0.005},
                                                             {"sonar_beam_half_angle_deg", 0.0}});
    r.advance_to(dfg::from_seconds(9.0));
    return r;
  };
  auto r = run(25.0);
  auto h = r.outputs<dfg::msg::Scalar>("height");
  const auto missing = r.counter("height_missing");
  EXPECT_EQ(static_cast<std::int64_t>(h.size()) + missing, 9 * 25 + 1);  // t = 0 and 25 Hz
  EXPECT_GT(missing, 0);                                                 // 2 % dropouts
  EXPECT_LT(missing, 20);
  // the truth's x at each height stamp (W: the start camera, z forward = S's x)
  auto truth = r.outputs<dfg::msg::Pose>("ground_truth");
  int over_floor = 0, over_box = 0;
  for (const auto& m : h) {
    const dfg::msg::Pose* at = nullptr;
    for (const auto& g : truth)
      if (g->stamp <= m->stamp) at = g.get();
    ASSERT_NE(at, nullptr);
    // W is the start camera (level): z forward = S's x, y down = -S's z
    const double x = at->T.t.z, altitude = 1.0 - at->T.t.y;
    const bool box = x > 2.05 && x < 2.95;
    if (!box && !(x < 1.95 || x > 3.05)) continue;  // at an edge
    const double want = altitude - (box ? 0.4 : 0.0);
    EXPECT_NEAR(m->value, want, 0.05) << "at x = " << x;
    (box ? over_box : over_floor)++;
  }
  EXPECT_GT(over_box, 30);
  EXPECT_GT(over_floor, 80);
  // the altimeter draws from a stream of its own: the other outputs do not change with it
  auto off = run(0.0);
  EXPECT_TRUE(off.outputs<dfg::msg::Scalar>("height").empty());
  auto a = r.outputs<Imu>("imu"), b = off.outputs<Imu>("imu");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i]->v_x, b[i]->v_x);
  ASSERT_EQ(truth.size(), off.outputs<dfg::msg::Pose>("ground_truth").size());
}
