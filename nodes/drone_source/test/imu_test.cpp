// IMU: noise-free navdata integrated with the thesis' equations (3.1-3.4, implemented in
// test_util.hpp, not the node's code) recovers the true trajectory; with noise, the measured
// statistics are the configured ones; the raw kind measures gravity and turn rates.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dfg/testing.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "drone_source.hpp"
#include "test_util.hpp"

using dfg::msg::Imu;
using dfg::msg::Pose;
using dfg::msg::VelocityCommand;
using dfg::testing::NodeRunner;
using namespace dfg::drone_source::test;

namespace {

dfg::Value::Map quiet(dfg::Value::Map extra = {}) {
  dfg::Value::Map p{{"fps", 0.0},
                    {"navdata_velocity_noise", 0.0},
                    {"navdata_velocity_bias", 0.0},
                    {"navdata_velocity_bias_walk", 0.0},
                    {"navdata_angle_noise", 0.0},
                    {"navdata_yaw_bias_walk", 0.0}};
  for (auto& [k, v] : extra) p[k] = v;
  return p;
}

VelocityCommand cmd(double vx, double vy, double vz, double yaw_rate) {
  VelocityCommand c;
  c.vx = vx, c.vy = vy, c.vz = vz, c.yaw_rate = yaw_rate;
  return c;
}

// Flies a sequence of (duration, command) segments, re-sending the command every 0.2 s.
void fly(NodeRunner& r, const std::vector<std::pair<double, VelocityCommand>>& plan) {
  for (const auto& [dur, c] : plan) {
    const dfg::Nanos end = r.now() + dfg::from_seconds(dur);
    while (r.now() < end) {
      VelocityCommand m = c;
      m.stamp = r.now();
      r.push("cmd", m);
      r.advance_to(std::min(end, r.now() + dfg::from_seconds(0.2)));
    }
  }
}

}  // namespace

TEST(Imu, NoiseFreeNavdataIntegratedByTheThesisRecoversTheTrueTrajectory) {
  // start turned and offset in S; turbulence on (it moves and turns the drone, tilts included)
  const char* scene = R"(
drone: {position: [3, -2, 1.2], yaw_deg: 130}
objects: [{name: ground, type: ground}]
)";
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
      quiet({{"scene", write_temp("imu_flight.yaml", scene)},
             {"turbulence_velocity", 0.1},
             {"turbulence_yaw_rate", 0.05}}));
  fly(r, {{2.0, cmd(0.8, 0, 0, 0)},
          {3.0, cmd(0.5, 0.3, 0.2, 0.4)},
          {2.0, cmd(0, -0.6, -0.2, -0.8)},
          {3.0, cmd(-0.4, 0, 0.3, 0.2)},
          {2.0, cmd(0, 0, 0, 0)}});
  auto imu = r.outputs<Imu>("imu");
  auto gt = r.outputs<Pose>("ground_truth");
  ASSERT_GT(imu.size(), 2000u);
  // ground truth has one pose per IMU stamp (and per image, none here)
  std::size_t j = 0;
  ThesisIntegrator integ;
  double max_pos = 0, max_rot = 0, path = 0;
  double prev[3] = {0, 0, 0};
  for (const auto& m : imu) {
    ASSERT_EQ(m->kind, Imu::Kind::kNavdata);
    integ.add(*m);
    while (j < gt.size() && gt[j]->stamp < m->stamp) ++j;
    ASSERT_LT(j, gt.size());
    ASSERT_EQ(gt[j]->stamp, m->stamp);
    const auto& T = gt[j]->T;
    double e = std::sqrt(std::pow(integ.x[0] - T.t.x, 2) + std::pow(integ.x[1] - T.t.y, 2) +
                         std::pow(integ.x[2] - T.t.z, 2));
    max_pos = std::max(max_pos, e);
    max_rot = std::max(max_rot, angle_between(T.R, integ.R.m));
    path += std::sqrt(std::pow(T.t.x - prev[0], 2) + std::pow(T.t.y - prev[1], 2) +
                      std::pow(T.t.z - prev[2], 2));
    prev[0] = T.t.x, prev[1] = T.t.y, prev[2] = T.t.z;
  }
  std::printf("flight: %.1f m path, %zu navdata; max error %.4f m, %.2e rad\n", path, imu.size(),
              max_pos, max_rot);
  EXPECT_GT(path, 4.0);
  EXPECT_LT(max_rot, 1e-7);  // the angles are exact (acos resolution): eq. 3.1 and the y-x-z order
                             // match the sim's frames
  EXPECT_LT(max_pos, 0.01);  // only the rectangle rule of eq. 3.4 at 170 Hz is left
}

TEST(Imu, NavdataNoiseAndDriftHaveTheConfiguredStatistics) {
  // hovering without turbulence: the true velocity is zero, so navdata shows noise + bias alone
  const double sn = 0.02, s0 = 0.008, sw = 0.0025, syaw = 0.002, T = 60.0;
  const int seeds = 24;
  double diff2 = 0, nd = 0;  // white noise from first differences
  double b0_2 = 0, nb0 = 0;  // initial bias from the first 0.5 s
  double walk2 = 0, nw = 0;  // bias walk: change of the 2-s mean between start and end
  double yaw2 = 0, ny = 0;   // yaw drift at the end
  double pos2 = 0, np = 0;   // thesis integration: 3-D position error over the flight
  for (int seed = 1; seed <= seeds; ++seed) {
    auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
        {{"fps", 0.0},
         {"seed", seed},
         {"turbulence_velocity", 0.0},
         {"turbulence_yaw_rate", 0.0},
         {"scene", write_temp("hover.yaml", "objects: [{name: ground, type: ground}]\n")}});
    r.advance_to(dfg::from_seconds(T));
    auto imu = r.outputs<Imu>("imu");
    ASSERT_GT(imu.size(), 10000u);
    ThesisIntegrator integ;
    double first[3] = {0, 0, 0}, last[3] = {0, 0, 0};
    int nf = 0, nl = 0;
    for (std::size_t i = 0; i < imu.size(); ++i) {
      const Imu& m = *imu[i];
      const double v[3] = {m.v_x, m.v_y, m.v_z};
      double t = dfg::to_seconds(m.stamp);
      if (i > 0) {
        const Imu& p = *imu[i - 1];
        const double pv[3] = {p.v_x, p.v_y, p.v_z};
        for (int k = 0; k < 3; ++k) diff2 += (v[k] - pv[k]) * (v[k] - pv[k]), nd += 1;
      }
      if (t < 0.5) {
        // one sample per seed and axis is enough for the initial bias: average the 0.5 s
        for (int k = 0; k < 3; ++k) first[k] += v[k];
        ++nf;
      }
      if (t < 2.0) {
      } else if (t > T - 2.0) {
        for (int k = 0; k < 3; ++k) last[k] += v[k];
        ++nl;
      }
      integ.add(m);
      pos2 += integ.x[0] * integ.x[0] + integ.x[1] * integ.x[1] + integ.x[2] * integ.x[2];
      np += 1;
    }
    // first 2 s mean for the walk estimate
    double first2[3] = {0, 0, 0};
    int n2 = 0;
    for (const auto& m : imu)
      if (dfg::to_seconds(m->stamp) < 2.0)
        first2[0] += m->v_x, first2[1] += m->v_y, first2[2] += m->v_z, ++n2;
    for (int k = 0; k < 3; ++k) {
      double b0 = first[k] / nf;
      b0_2 += b0 * b0, nb0 += 1;
      double d = last[k] / nl - first2[k] / n2;
      walk2 += d * d, nw += 1;
    }
    double yaw_err = imu.back()->rot_z - imu.front()->rot_z;
    yaw2 += yaw_err * yaw_err, ny += 1;
  }
  const double white = std::sqrt(diff2 / nd / 2);
  const double bias0 = std::sqrt(b0_2 / nb0);
  const double walk = std::sqrt(walk2 / nw / (T - 2.0));  // the 2-s means are 58 s apart
  const double yaw = std::sqrt(yaw2 / ny / T);
  const double rms = std::sqrt(pos2 / np);
  const double rms_expected = std::sqrt(s0 * s0 * T * T + sw * sw * T * T * T / 4);
  std::printf(
      "white %.4f (cfg %.4f), initial bias %.4f (%.4f), walk %.5f (%.5f), yaw walk %.5f (%.5f), "
      "integrated RMS over %.0f s %.3f m (expected %.3f m)\n",
      white, sn, bias0, s0, walk, sw, yaw, syaw, T, rms, rms_expected);
  EXPECT_NEAR(white, sn, 0.02 * sn);
  EXPECT_NEAR(bias0, s0, 0.25 * s0);
  EXPECT_NEAR(walk, sw, 0.25 * sw);
  EXPECT_NEAR(yaw, syaw, 0.35 * syaw);
  EXPECT_NEAR(rms, rms_expected, 0.3 * rms_expected);
  // the defaults are chosen so that IMU-only drift is like the thesis' table 6.1 (0.79 m RMS)
  EXPECT_GT(rms_expected, 0.6);
  EXPECT_LT(rms_expected, 1.0);
}

TEST(Imu, RawKindMeasuresGravityAndTurnRate) {
  auto r = NodeRunner::of<dfg::drone_source::DroneSource>(
      {{"fps", 0.0},
       {"imu_kind", "raw"},
       {"turbulence_velocity", 0.0},
       {"turbulence_yaw_rate", 0.0},
       {"raw_gyro_noise", 0.0},
       {"raw_gyro_bias", 0.0},
       {"raw_accel_noise", 0.0},
       {"raw_accel_bias", 0.0},
       {"scene", write_temp("raw.yaml", "objects: [{name: ground, type: ground}]\n")}});
  r.advance_to(dfg::from_seconds(1.0));
  auto hover = r.last<Imu>("imu");
  ASSERT_EQ(hover->kind, Imu::Kind::kRaw);
  EXPECT_NEAR(hover->accel.x, 0, 1e-9);
  EXPECT_NEAR(hover->accel.y, 0, 1e-9);
  EXPECT_NEAR(hover->accel.z, 9.81, 1e-9);  // specific force, Q's z up
  EXPECT_NEAR(hover->gyro.z, 0, 1e-12);
  // IMU (= Q) to camera: X_C = R X_Q with x_C = -y_Q, y_C = -z_Q, z_C = x_Q
  const std::array<double, 9> R_CQ{0, -1, 0, 0, 0, -1, 1, 0, 0};
  EXPECT_EQ(hover->imu_to_camera.R, R_CQ);
  fly(r, {{3.0, cmd(0, 0, 0, 0.5)}});  // turn left at 0.5 rad/s (tau 0.25 s)
  auto turning = r.last<Imu>("imu");
  EXPECT_NEAR(turning->gyro.z, 0.5, 1e-3);
  EXPECT_NEAR(turning->accel.z, 9.81, 1e-6);
}
