// pose_integrator's altitude fusion (the optional `height` input, altitude_filter.cpp): a bias on
// the vertical velocity is taken out, a jump in the reading over a box moves the surface below
// and not the drone, the covariance is consistent (NEES and NIS within their chi-square bounds),
// bad readings are counted and never fused, and without readings the pose is the integrator's.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "altitude_filter.hpp"
#include "dfg/testing.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/scalar.hpp"
#include "pose_integrator.hpp"

using dfg::from_seconds;
using dfg::Nanos;
using dfg::msg::Imu;
using dfg::msg::Pose;
using dfg::msg::Scalar;
using dfg::pose_integrator::AltitudeFilter;
using dfg::pose_integrator::AltitudeFilterSettings;
using dfg::pose_integrator::PoseIntegrator;
using dfg::testing::NodeRunner;

namespace {

constexpr Nanos kImu = 5'000'000;  // 200 Hz
constexpr int kHeightEvery = 8;    // 25 Hz

Imu level_navdata(Nanos stamp, double v_z) {
  Imu m;
  m.kind = Imu::Kind::kNavdata;
  m.stamp = stamp;
  m.v_z = v_z;
  return m;
}

Scalar height(Nanos stamp, double h) {
  Scalar s;
  s.stamp = stamp;
  s.value = h;
  return s;
}

// A level drone: W's up is -y (the camera's y points down), so the altitude gain is -t.y.
double altitude_gain(const Pose& p) { return -p.T.t.y; }

// Flies `seconds` at 200 Hz: the true vertical velocity true_vz(t), navdata v_z = true + bias,
// and (when `reading` is given) a height reading every 40 ms of reading(t, true altitude gain).
template <class TrueVz, class Reading>
void fly(NodeRunner& r, std::vector<double>& error, double seconds, double bias, TrueVz true_vz,
         Reading reading, bool with_heights) {
  double alt = 0;
  r.push("imu", level_navdata(0, true_vz(0.0) + bias));
  r.step();
  const int n = static_cast<int>(seconds / 0.005);
  for (int i = 1; i <= n; ++i) {
    const Nanos t = i * kImu;
    const double ts = dfg::to_seconds(t);
    alt += true_vz(ts) * 0.005;  // eq. 3.4's rectangle rule, as the integrator sums it
    if (with_heights && i % kHeightEvery == 0) r.push("height", height(t, reading(ts, alt)));
    r.push("imu", level_navdata(t, true_vz(ts) + bias));
    r.step();
    error.push_back(altitude_gain(*r.last<Pose>("pose")) - alt);
  }
}

}  // namespace

TEST(Altitude, ReadingsTakeOutAVerticalVelocityBias) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  auto still = [](double) { return 0.0; };
  auto sonar = [&](double, double alt) { return 1.0 + alt + noise(rng); };
  NodeRunner with = NodeRunner::of<PoseIntegrator>(), without = NodeRunner::of<PoseIntegrator>();
  std::vector<double> e_with, e_without;
  fly(with, e_with, 30.0, 0.1, still, sonar, true);
  fly(without, e_without, 30.0, 0.1, still, sonar, false);
  EXPECT_NEAR(e_without.back(), 3.0, 1e-9) << "0.1 m/s over 30 s, integrated";
  double worst = 0;
  for (std::size_t i = e_with.size() / 2; i < e_with.size(); ++i)
    worst = std::max(worst, std::abs(e_with[i]));
  EXPECT_LT(worst, 0.03) << "the last 15 s";
  EXPECT_EQ(with.counter("height_fused"), 30 * 25);
  EXPECT_EQ(with.counter("height_new_surface"), 0);
}

TEST(Altitude, AJumpInTheReadingOverABoxIsANewSurfaceNotADescent) {
  // hovering 1 m up; from 5 to 10 s a 0.4 m high box is below
  auto still = [](double) { return 0.0; };
  auto over_box = [](double t, double alt) {
    return 1.0 + alt - (t >= 5.0 && t < 10.0 ? 0.4 : 0.0);
  };
  NodeRunner r = NodeRunner::of<PoseIntegrator>();
  std::vector<double> e;
  fly(r, e, 15.0, 0.0, still, over_box, true);
  for (double x : e) ASSERT_LT(std::abs(x), 1e-9) << "the box pulled the estimate";
  EXPECT_EQ(r.counter("height_new_surface"), 2);  // onto the box and off it
  // The same readings while the drone really climbs 0.4 m in 0.04 s would be a new surface too
  // (the step is the trade-off); a climb the integration sees is fused, however fast the jump:
  auto climb = [](double t) { return t >= 5.0 && t < 6.0 ? 0.4 : 0.0; };
  auto follows = [](double, double alt) { return 1.0 + alt; };
  NodeRunner c = NodeRunner::of<PoseIntegrator>();
  std::vector<double> ec;
  fly(c, ec, 10.0, 0.0, climb, follows, true);
  EXPECT_EQ(c.counter("height_new_surface"), 0);
  // (each reading is pushed just before its IMU message: 2 mm ahead during the climb)
  EXPECT_LT(std::abs(ec.back()), 1e-3);
}

TEST(Altitude, WithoutReadingsThePoseIsTheIntegratorsBitForBit) {
  auto climb = [](double t) { return 0.3 * std::sin(t); };
  auto none = [](double, double) { return 0.0; };
  NodeRunner a = NodeRunner::of<PoseIntegrator>();
  std::vector<double> ea;
  fly(a, ea, 5.0, 0.05, climb, none, false);
  NodeRunner b = NodeRunner::of<PoseIntegrator>();
  std::vector<double> eb;
  fly(b, eb, 5.0, 0.05, climb, none, false);
  EXPECT_EQ(ea, eb);
  EXPECT_EQ(a.counter("height_fused"), 0);
}

TEST(Altitude, CovarianceIsConsistentNeesAndNisWithinChiSquareBounds) {
  // 100 runs of 60 s with the noise the filter assumes: white velocity noise, a bias that starts
  // at initial_bias and walks, readings with height_noise. Averaged over the runs, the
  // normalised estimation error squared of z and of the height above the surface (and the
  // innovations' NIS) is chi-square with 100 degrees of freedom divided by 100: within
  // [0.62, 1.53] with 99.9 % probability, so that 12 checks hold together with 99 %. The surface
  // logic is off here (a step no noise reaches): it is the Kalman filter's covariance that is
  // checked; how often noise alone makes a new surface with the defaults is counted below.
  AltitudeFilterSettings s;
  s.step = 10.0;
  s.gate_sigma = 100.0;
  constexpr int kRuns = 100;
  constexpr double dt = 0.005;
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> nees_at(6, 0.0), nees_h_at(6, 0.0);
  double nis_sum = 0;
  long nis_count = 0;
  for (int run = 0; run < kRuns; ++run) {
    AltitudeFilter f(s);
    double z = 0, bias = s.initial_bias * n01(rng);
    for (int i = 1; i <= 12000; ++i) {
      // the integrated displacement: true motion 0 plus the bias and white noise
      const double dz = (bias)*dt + s.velocity_noise * std::sqrt(dt) * n01(rng);
      bias += s.bias_walk * std::sqrt(dt) * n01(rng);
      f.predict(dz, dt);
      if (i % kHeightEvery == 0) {
        const auto u = f.update(1.0 + z + s.height_noise * n01(rng));
        if (u == AltitudeFilter::Update::kFused) {
          nis_sum += f.last_nis();
          ++nis_count;
        }
        ASSERT_NE(u, AltitudeFilter::Update::kNewSurface) << "run " << run << ", message " << i;
      }
      if (i % 2000 == 0) {
        // z against the truth (W's origin is exact), and the height above the surface
        const double err = f.z() - z;
        nees_at[static_cast<std::size_t>(i / 2000 - 1)] += err * err / f.variance() / kRuns;
        const double err_h = (f.z() - f.surface()) - (z + 1.0);
        nees_h_at[static_cast<std::size_t>(i / 2000 - 1)] +=
            err_h * err_h / f.height_variance() / kRuns;
      }
    }
  }
  for (std::size_t k = 0; k < nees_at.size(); ++k) {
    EXPECT_GT(nees_at[k], 0.62) << "at " << (k + 1) * 10 << " s";
    EXPECT_LT(nees_at[k], 1.53) << "at " << (k + 1) * 10 << " s";
    EXPECT_GT(nees_h_at[k], 0.62) << "at " << (k + 1) * 10 << " s";
    EXPECT_LT(nees_h_at[k], 1.53) << "at " << (k + 1) * 10 << " s";
    std::printf("NEES at %d s: z %.3f, height %.3f\n", static_cast<int>(k + 1) * 10, nees_at[k],
                nees_h_at[k]);
  }
  EXPECT_NEAR(nis_sum / static_cast<double>(nis_count), 1.0, 0.05);
}

TEST(Altitude, NoiseAloneRarelyMakesANewSurface) {
  // the defaults over 100 flights of 60 s (100 minutes of 25 Hz readings) over a flat floor,
  // with the noise the filter assumes: a false new surface moves the surface by about the
  // noise, so a few are harmless; measured 8 in 150 000 readings
  const AltitudeFilterSettings s;
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  int new_surfaces = 0, rejected = 0, readings = 0;
  double worst = 0;
  for (int run = 0; run < 100; ++run) {
    AltitudeFilter f(s);
    double z = 0, bias = s.initial_bias * n01(rng);
    for (int i = 1; i <= 12000; ++i) {
      z += 0.0;  // hovering; the integration carries bias and noise
      f.predict(bias * 0.005 + s.velocity_noise * std::sqrt(0.005) * n01(rng), 0.005);
      bias += s.bias_walk * std::sqrt(0.005) * n01(rng);
      if (i % kHeightEvery) continue;
      ++readings;
      const auto u = f.update(1.0 + z + s.height_noise * n01(rng));
      new_surfaces += u == AltitudeFilter::Update::kNewSurface;
      rejected += u == AltitudeFilter::Update::kRejected;
    }
    worst = std::max(worst, std::abs((f.z() - f.surface()) - 1.0));
  }
  std::printf("over %d readings: %d new surfaces, %d rejected, worst final error %.3f m\n",
              readings, new_surfaces, rejected, worst);
  EXPECT_LE(new_surfaces, 20);  // at most one per 5 minutes
  EXPECT_LT(rejected, readings / 1000);
  EXPECT_LT(worst, 0.1);
}

TEST(Altitude, BadReadingsAreCountedAndNeverFused) {
  NodeRunner r = NodeRunner::of<PoseIntegrator>();
  r.push("height", height(0, 1.0));  // before any IMU message
  r.step();
  EXPECT_EQ(r.counter("height_before_pose"), 1);
  r.push("imu", level_navdata(0, 0.0));
  r.step();
  r.push("height", height(kImu, 1.0));
  r.step();
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -0.5, 2000.0}) {
    r.push("height", height(2 * kImu, bad));
    r.step();
  }
  r.push("height", height(kImu, 0.2));  // not newer than the last one
  r.step();
  for (int i = 1; i <= 300; ++i) {
    r.push("imu", level_navdata(i * kImu, 0.0));
    r.step();
  }
  r.push("height", height(kImu * 100, 0.5));  // 1 s behind the IMU
  r.step();
  EXPECT_EQ(r.counter("dropped_height_nan"), 2);
  EXPECT_EQ(r.counter("dropped_height_implausible"), 2);
  EXPECT_EQ(r.counter("dropped_height_out_of_order"), 1);
  EXPECT_EQ(r.counter("dropped_height_stale"), 1);
  EXPECT_EQ(r.counter("height_fused"), 1);
  EXPECT_EQ(altitude_gain(*r.last<Pose>("pose")), 0.0);
  EXPECT_EQ(r.counter("errors"), 0);
}

TEST(Altitude, UpInTheFirstCameraFollowsTheStartAttitude) {
  // against the simulator's convention: R_SQ = Rz(yaw) Ry(pitch) Rx(roll), x_C = -y_Q,
  // y_C = -z_Q, z_C = x_Q; up is S's z
  Eigen::Matrix3d R_QC;
  R_QC << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  for (double roll : {0.0, 0.2, -0.35})
    for (double pitch : {0.0, 0.15, -0.3}) {
      const Eigen::Matrix3d R_SQ = (Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
      const Eigen::Vector3d want = (R_SQ * R_QC).transpose() * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d got = dfg::pose_integrator::up_in_first_camera(roll, pitch);
      EXPECT_LT((got - want).norm(), 1e-12) << "roll " << roll << ", pitch " << pitch;
    }
}
