// pose_integrator through the node harness: synthetic navdata motions with exact expected poses
// (axis convention, rotation order, eq. 3.4), synthetic raw-IMU motions with analytic truth,
// the first seconds of the real EuRoC V1_01_easy flight, and bad input.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "dfg/testing.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/pose.hpp"
#include "euroc_eval.hpp"
#include "pose_integrator.hpp"

using dfg::from_seconds;
using dfg::Nanos;
using dfg::msg::Imu;
using dfg::msg::Pose;
using dfg::pose_integrator::PoseIntegrator;
using dfg::testing::NodeRunner;

namespace {

constexpr double kExact = 1e-12;

Imu navdata(Nanos stamp, double rx, double ry, double rz, double vx = 0, double vy = 0,
            double vz = 0) {
  Imu m;
  m.kind = Imu::Kind::kNavdata;
  m.stamp = stamp;
  m.rot_x = rx;
  m.rot_y = ry;
  m.rot_z = rz;
  m.v_x = vx;
  m.v_y = vy;
  m.v_z = vz;
  return m;
}

Eigen::Matrix3d R_of(const Pose& p) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.T.R.data());
}
Eigen::Vector3d t_of(const Pose& p) { return {p.T.t.x, p.T.t.y, p.T.t.z}; }

void expect_vec(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol,
                const std::string& what = "") {
  EXPECT_NEAR(a.x(), b.x(), tol) << what;
  EXPECT_NEAR(a.y(), b.y(), tol) << what;
  EXPECT_NEAR(a.z(), b.z(), tol) << what;
}
void expect_mat(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double tol,
                const std::string& what = "") {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol) << what << "\n" << a << "\nvs\n" << b;
}

// Camera-axis rotations written out (the test's own, not the node's).
Eigen::Matrix3d Ry(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// The independent route to R_WC: build the attitude in Q with Eigen (z, then y, then x,
// intrinsic) and conjugate with the fixed axis swap Q -> C (x_C = -y_Q, y_C = -z_Q, z_C = x_Q).
Eigen::Matrix3d expected_R_wc(double rx, double ry, double rz) {
  Eigen::Matrix3d M;
  M << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  const Eigen::Matrix3d Rq = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                                 .toRotationMatrix();
  return M * Rq * M.transpose();
}

// Pushes a constant navdata message every dt from t0 (exclusive) to t1 (inclusive).
void fly(NodeRunner& r, Nanos t0, Nanos t1, Nanos dt, const Imu& m) {
  for (Nanos t = t0 + dt; t <= t1; t += dt) {
    Imu x = m;
    x.stamp = t;
    r.push("imu", x);
    r.step();
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// navdata kind (thesis 3.2)

TEST(Navdata, FirstMessageDefinesTheWorldFrame) {
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(1000, 0.1, -0.2, 2.5, 1, 2, 3));
  r.step();
  auto out = r.outputs<Pose>("pose");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]->stamp, 1000);
  expect_mat(R_of(*out[0]), Eigen::Matrix3d::Identity(), kExact);
  expect_vec(t_of(*out[0]), Eigen::Vector3d::Zero(), kExact);
  EXPECT_FALSE(out[0]->has_covariance);
}

TEST(Navdata, PureYawLeftTurnsTheOpticalAxisToMinusX) {
  // Start at yaw 3.0 rad, turn 0.5 rad to the left: the raw angle wraps through pi to
  // 3.5 - 2pi. The offset is removed, so the camera turned by 0.5 rad about its up axis (-y).
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(0, 0, 0, 3.0));
  r.push("imu", navdata(from_seconds(0.1), 0, 0, 3.5 - 2 * M_PI));
  r.step();
  auto p = r.last<Pose>("pose");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->stamp, from_seconds(0.1));
  const Eigen::Matrix3d R = R_of(*p);
  expect_vec(R * Eigen::Vector3d::UnitZ(), {-std::sin(0.5), 0, std::cos(0.5)}, kExact,
             "optical axis");
  expect_vec(R * Eigen::Vector3d::UnitY(), {0, 1, 0}, kExact, "down stays down");
  expect_mat(R, Ry(-0.5), kExact);
  expect_vec(t_of(*p), Eigen::Vector3d::Zero(), kExact);
}

TEST(Navdata, ClimbMovesAlongMinusY) {
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(0, 0, 0, 0));
  fly(r, 0, from_seconds(2.0), from_seconds(0.01), navdata(0, 0, 0, 0, 0, 0, 0.5));  // 0.5 m/s up
  auto p = r.last<Pose>("pose");
  EXPECT_EQ(r.outputs<Pose>("pose").size(), 201u);
  expect_vec(t_of(*p), {0, -1.0, 0}, 1e-12);
  expect_mat(R_of(*p), Eigen::Matrix3d::Identity(), kExact);
}

TEST(Navdata, SidewaysLeftMovesAlongMinusXForwardAlongZ) {
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(0, 0, 0, 0));
  fly(r, 0, from_seconds(1.5), from_seconds(0.005),
      navdata(0, 0, 0, 0, 0, 0.4, 0));  // 0.4 m/s left
  expect_vec(t_of(*r.last<Pose>("pose")), {-0.6, 0, 0}, 1e-12);
  fly(r, from_seconds(1.5), from_seconds(2.5), from_seconds(0.005),
      navdata(0, 0, 0, 0, 1.0, 0, 0));  // forward
  expect_vec(t_of(*r.last<Pose>("pose")), {-0.6, 0, 1.0}, 1e-12);
}

TEST(Navdata, ForwardAfterALeftQuarterTurnMovesAlongMinusX) {
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(0, 0, 0, -1.0));
  // yaw to the left by 90 degrees, then fly forward at 2 m/s for 1 s
  fly(r, 0, from_seconds(1.0), from_seconds(0.01), navdata(0, 0, 0, -1.0 + M_PI / 2, 2.0, 0, 0));
  auto p = r.last<Pose>("pose");
  expect_vec(t_of(*p), {-2.0, 0, 0}, 1e-12);
  expect_mat(R_of(*p), Ry(-M_PI / 2), kExact);
}

TEST(Navdata, RotationOrderIsYawThenPitchThenRoll) {
  const double a = 0.7, b = 0.3, c = -0.4;  // yaw left, nose down, roll left wing up
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(0, 0, 0, 0));
  r.push("imu", navdata(from_seconds(1.0), c, b, a, 1.0, 0, 0));  // 1 m/s forward for 1 s
  r.step();
  auto p = r.last<Pose>("pose");
  const Eigen::Matrix3d R = R_of(*p);
  // hand-derived: the optical axis is the body's forward axis yawed by a, then pitched by b;
  // the camera's right axis is the body's -y rotated by z(a) y(b) x(c).
  const Eigen::Vector3d fwd(-std::sin(a) * std::cos(b), std::sin(b), std::cos(a) * std::cos(b));
  const Eigen::Vector3d right(std::sin(a) * std::sin(b) * std::sin(c) + std::cos(a) * std::cos(c),
                              std::cos(b) * std::sin(c),
                              -std::cos(a) * std::sin(b) * std::sin(c) + std::sin(a) * std::cos(c));
  expect_vec(R.col(2), fwd, kExact, "optical axis");
  expect_vec(R.col(0), right, kExact, "right axis");
  expect_mat(R, expected_R_wc(c, b, a), kExact, "Q-frame construction");
  // v^W = R v^C (eq. 3.3): flying forward moves along the optical axis
  expect_vec(t_of(*p), fwd, kExact, "position");
  // the reverse order (roll, pitch, yaw) gives a different optical axis: the test can tell
  const Eigen::Vector3d fwd_xyz(-std::sin(a), std::sin(b) * std::cos(a), std::cos(a) * std::cos(b));
  EXPECT_GT((R.col(2) - fwd_xyz).norm(), 0.05);
}

TEST(Navdata, PositionIsTheSumOfCurrentVelocityTimesStampDifference) {
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(0, 0, 0, 0, 9.0, 9.0, 9.0));  // the first velocity has no dt: unused
  r.push("imu", navdata(from_seconds(0.010), 0, 0, 0, 1.0, 0, 0));
  r.push("imu", navdata(from_seconds(0.013), 0, 0, 0, 2.0, -1.0, 0));
  r.push("imu", navdata(from_seconds(0.030), 0, 0, 0, -3.0, 0, 4.0));
  r.step();
  auto p = r.last<Pose>("pose");
  // z_W = sum v_x dt, x_W = -sum v_y dt, y_W = -sum v_z dt
  const double z = 1.0 * 0.010 + 2.0 * 0.003 - 3.0 * 0.017;
  const double x = -(0 * 0.010 - 1.0 * 0.003 + 0 * 0.017);
  const double y = -(4.0 * 0.017);
  expect_vec(t_of(*p), {x, y, z}, 1e-12);
}

TEST(Navdata, InitialOffsetAnglesVersusRotationOnATiltedStart) {
  const double r0 = 0.2, p0 = -0.15, y0 = 1.0, dy = 0.4;
  for (const char* mode : {"angles", "rotation"}) {
    auto r = NodeRunner::of<PoseIntegrator>({{"initial_offset", mode}});
    r.push("imu", navdata(0, r0, p0, y0));
    r.push("imu", navdata(1, r0, p0, y0));
    r.push("imu", navdata(2, r0, p0, y0 + dy));
    r.step();
    auto out = r.outputs<Pose>("pose");
    ASSERT_EQ(out.size(), 3u);
    expect_mat(R_of(*out[1]), Eigen::Matrix3d::Identity(), kExact, mode);
    if (std::string(mode) == "angles")  // the thesis: only the yaw difference is left
      expect_mat(R_of(*out[2]), Ry(-dy), kExact, mode);
    else  // R0^T R: the rotation between the two attitudes, seen from the first camera
      expect_mat(R_of(*out[2]),
                 expected_R_wc(r0, p0, y0).transpose() * expected_R_wc(r0, p0, y0 + dy), kExact,
                 mode);
  }
}

// The drone still at a tilted attitude, its angles with the simulated navdata's white noise
// (0.002 rad): with the thesis' first message the first sample's noise stays in every pose as
// an offset; with a still start of 0.6 s (103 samples) W's attitude is their mean.
TEST(Navdata, StillStartAveragesTheNoiseOutOfWsAttitude) {
  const double r0 = 0.05, p0 = -0.03, y0 = 3.1, sigma = 0.002;
  const Nanos dt = from_seconds(1.0 / 170);
  for (const double still : {0.0, 0.6}) {
    auto r = NodeRunner::of<PoseIntegrator>({{"still_start_s", still}});
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, sigma);
    double first_error = 0;  // the first sample's noise on roll
    for (int i = 0; i < 340; ++i) {
      const double n = noise(rng);
      if (i == 0) first_error = n;
      // yaw near pi: the noise wraps it through +-pi, which the mean must survive
      r.push("imu", navdata(i * dt, r0 + n, p0 + noise(rng),
                            dfg::pose_integrator::wrap_angle(y0 + 0.05 + noise(rng))));
    }
    r.step();
    auto out = r.outputs<Pose>("pose");
    ASSERT_EQ(out.size(), 340u);
    // The attitude error of the poses after the window, averaged over them (their own white
    // noise averages out): what is left is W's offset.
    Eigen::Vector3d mean_error = Eigen::Vector3d::Zero();
    int n_after = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (dfg::to_seconds(out[i]->stamp) <= still) {
        expect_mat(R_of(*out[i]), Eigen::Matrix3d::Identity(), kExact, "inside the window");
        continue;
      }
      const Eigen::AngleAxisd e(R_of(*out[i]));
      mean_error += e.angle() * e.axis();
      ++n_after;
    }
    ASSERT_GT(n_after, 100);
    mean_error /= n_after;
    if (still == 0.0) {
      // the first sample's roll noise, about the camera's optical axis (z_C = x_Q)
      EXPECT_NEAR(std::abs(mean_error.z()), std::abs(first_error), 0.4 * sigma);
      EXPECT_GT(mean_error.norm(), 0.5 * sigma);
    } else {
      EXPECT_LT(mean_error.norm(), 4 * sigma / std::sqrt(0.6 * 170)) << mean_error.transpose();
    }
    EXPECT_EQ(r.counter("still_start_moving"), 0);
  }
}

TEST(Navdata, MovingDuringTheStillStartIsReported) {
  auto r = NodeRunner::of<PoseIntegrator>({{"still_start_s", 0.5}});
  for (int i = 0; i <= 100; ++i)  // yawing at 1 rad/s
    r.push("imu", navdata(from_seconds(i * 0.01), 0, 0, i * 0.01));
  r.step();
  EXPECT_EQ(r.counter("still_start_moving"), 1);
  EXPECT_EQ(r.outputs<Pose>("pose").size(), 101u);
}

// ---------------------------------------------------------------------------------------------
// bad input

TEST(BadInput, NanDuplicateAndOutOfOrderAreCountedAndNeverIntegrated) {
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(0, 0, 0, 0));
  r.push("imu", navdata(from_seconds(1.0), 0, 0, 0, 1.0, 0, 0));
  r.push("imu",
         navdata(from_seconds(2.0), 0, 0, 0, std::numeric_limits<double>::quiet_NaN(), 0, 0));
  r.push("imu", navdata(from_seconds(2.0), 0, 0, std::numeric_limits<double>::infinity(), 0, 0, 0));
  r.push("imu",
         navdata(from_seconds(1.0), 0, 0, 0, 100.0, 0, 0));  // duplicate of an accepted stamp
  r.push("imu", navdata(from_seconds(0.5), 0, 0, 0, 100.0, 0, 0));  // older
  r.push("imu", navdata(from_seconds(3.0), 0, 0, 0, 1.0, 0, 0));
  EXPECT_NO_THROW(r.step());
  EXPECT_EQ(r.counter("dropped_nan"), 2);
  EXPECT_EQ(r.counter("dropped_duplicate_stamp"), 1);
  EXPECT_EQ(r.counter("dropped_out_of_order"), 1);
  auto out = r.outputs<Pose>("pose");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[2]->stamp, from_seconds(3.0));
  expect_vec(t_of(*out[2]), {0, 0, 1.0 + 2.0}, 1e-12);  // dt of the last step is 2 s
}

TEST(BadInput, RawNanKindMismatchAndBrokenExtrinsic) {
  auto r = NodeRunner::of<PoseIntegrator>();
  Imu raw;
  raw.kind = Imu::Kind::kRaw;
  raw.accel = {0, 0, 9.81};
  raw.stamp = 1;
  r.push("imu", raw);
  Imu bad = raw;
  bad.stamp = 2;
  bad.gyro.y = std::numeric_limits<double>::quiet_NaN();
  r.push("imu", bad);
  Imu nav = navdata(3, 0, 0, 0);
  r.push("imu", nav);
  Imu ext = raw;
  ext.stamp = 4;
  ext.imu_to_camera.R = {1, 0, 0, 0, 2, 0, 0, 0, 1};
  r.push("imu", ext);
  Imu unknown = raw;
  unknown.stamp = 5;
  unknown.kind = static_cast<Imu::Kind>(7);
  r.push("imu", unknown);
  EXPECT_NO_THROW(r.step());
  EXPECT_EQ(r.counter("dropped_nan"), 1);
  EXPECT_EQ(r.counter("dropped_kind_mismatch"), 1);
  EXPECT_EQ(r.counter("dropped_bad_extrinsic"), 1);
  EXPECT_EQ(r.counter("dropped_unknown_kind"), 1);
  EXPECT_EQ(r.outputs<Pose>("pose").size(), 1u);
}

bool finite_pose(const Pose& p) {
  for (double v : p.T.R)
    if (!std::isfinite(v)) return false;
  return std::isfinite(p.T.t.x) && std::isfinite(p.T.t.y) && std::isfinite(p.T.t.z);
}

// Found by fuzz/pose_integrator_fuzzer.cpp: a finite but huge velocity (4e306 m/s) was
// integrated and the position overflowed to infinity, for every later pose too.
TEST(BadInput, FuzzValuesBeyondAnyImuAreDroppedNotIntegratedToInfinity) {
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(0, 0, 0, 0));
  r.push("imu", navdata(from_seconds(1.0), 0, 0, 0, 4.3575e306, 0, 0));
  r.push("imu", navdata(from_seconds(2.0), 0, 0, 0, 0, 1e305, 0));
  r.push("imu", navdata(from_seconds(3.0), 1e300, 0, 0));
  r.push("imu", navdata(from_seconds(4.0), 0, 0, 0, 1.0, 0, 0));
  EXPECT_NO_THROW(r.step());
  EXPECT_EQ(r.counter("dropped_implausible"), 3);
  auto out = r.outputs<Pose>("pose");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(finite_pose(*out[1]));
  expect_vec(t_of(*out[1]), {0, 0, 4.0}, 1e-12);  // 1 m/s forward over the 4 s since the first

  auto raw_r = NodeRunner::of<PoseIntegrator>({{"static_duration_s", 0.01}});
  Imu raw;
  raw.kind = Imu::Kind::kRaw;
  raw.accel = {0, 0, 9.81};
  for (int i = 0; i < 3; ++i) {
    raw.stamp = from_seconds(0.01 * i);
    raw_r.push("imu", raw);
  }
  Imu spin = raw;
  spin.stamp = from_seconds(0.05);
  spin.gyro.x = 1e308;
  raw_r.push("imu", spin);
  Imu shove = raw;
  shove.stamp = from_seconds(0.06);
  shove.accel.y = -1e300;
  raw_r.push("imu", shove);
  EXPECT_NO_THROW(raw_r.step());
  EXPECT_EQ(raw_r.counter("dropped_implausible"), 2);
  for (const auto& p : raw_r.outputs<Pose>("pose")) EXPECT_TRUE(finite_pose(*p));
}

// Found by fuzz/pose_integrator_fuzzer.cpp: the difference of stamps at the two ends of int64
// overflowed (undefined behaviour) in the gap check and in dt.
TEST(BadInput, FuzzStampsAtTheEndsOfInt64GiveAFiniteGapNotAnOverflow) {
  auto r = NodeRunner::of<PoseIntegrator>();
  r.push("imu", navdata(std::numeric_limits<Nanos>::min(), 0, 0, 0, 1.0, 0, 0));
  r.push("imu", navdata(std::numeric_limits<Nanos>::max(), 0, 0, 0, 1.0, 0, 0));
  EXPECT_NO_THROW(r.step());
  EXPECT_EQ(r.counter("large_gap"), 1);
  auto out = r.outputs<Pose>("pose");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(finite_pose(*out[1]));
  EXPECT_NEAR(out[1]->T.t.z, dfg::to_seconds(std::numeric_limits<Nanos>::max()),
              1.0);  // saturated dt
}

TEST(BadInput, LargeGapIsCountedButIntegrated) {
  auto r = NodeRunner::of<PoseIntegrator>({{"max_dt_s", 0.5}});
  r.push("imu", navdata(0, 0, 0, 0));
  r.push("imu", navdata(from_seconds(2.0), 0, 0, 0, 1.0, 0, 0));
  r.step();
  EXPECT_EQ(r.counter("large_gap"), 1);
  expect_vec(t_of(*r.last<Pose>("pose")), {0, 0, 2.0}, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// raw kind: synthetic IMU from an analytic trajectory

namespace {

struct Truth {
  Eigen::Matrix3d R_wi;  // IMU attitude in W
  Eigen::Vector3d p_wi;  // IMU origin in W
  Eigen::Vector3d a_w;   // IMU acceleration in W
  Eigen::Vector3d w_i;   // angular rate in the IMU frame
};

struct RawScenario {
  Eigen::Matrix3d R_ci;
  Eigen::Vector3d t_ci;
  Eigen::Vector3d g_w;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  double accel_bias_along_g = 0;  // along the static specific force (the part a static start sees)
  double static_s = 2.0, motion_s = 3.0, rate_hz = 200;
  std::function<Truth(double /*s since motion start, may be <0*/)> truth;
};

// IMU axes as Q (x front, y left, z up) at a small mounting tilt, 10 cm behind and 5 cm above the
// camera.
RawScenario base_scenario() {
  RawScenario s;
  Eigen::Matrix3d M;
  M << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  s.R_ci = Eigen::AngleAxisd(0.03, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * M;
  s.t_ci = {0.0, 0.05, -0.10};                                   // IMU origin in camera coordinates
  s.g_w = 9.81 * Eigen::Vector3d(0.05, 1.0, -0.1).normalized();  // W is not level
  s.gyro_bias = {0.01, -0.02, 0.005};
  s.accel_bias_along_g = 0.12;
  return s;
}

// The camera pose that the node should output for a truth sample.
void camera_of(const RawScenario& s, const Truth& tr, Eigen::Matrix3d& R_wc, Eigen::Vector3d& c) {
  R_wc = tr.R_wi * s.R_ci.transpose();
  c = tr.p_wi - R_wc * s.t_ci;
}

// Runs the scenario; returns the largest position and rotation errors over all messages.
void run_raw(const RawScenario& s, double& max_pos_err, double& max_rot_err,
             Eigen::Vector3d& final_c) {
  auto r =
      NodeRunner::of<PoseIntegrator>({{"static_duration_s", s.static_s}, {"gravity_norm", 9.81}});
  const Truth at_rest = s.truth(-1.0);
  const Eigen::Vector3d f0 = at_rest.R_wi.transpose() * (-s.g_w);
  const Eigen::Vector3d accel_bias = s.accel_bias_along_g * f0.normalized();
  std::vector<Truth> truths;
  const int n = static_cast<int>(std::lround((s.static_s + s.motion_s) * s.rate_hz));
  for (int i = 0; i <= n; ++i) {
    const double t = i / s.rate_hz;
    const Truth tr = s.truth(t - s.static_s);
    Imu m;
    m.kind = Imu::Kind::kRaw;
    m.stamp = from_seconds(10.0 + t);
    const Eigen::Vector3d f = tr.R_wi.transpose() * (tr.a_w - s.g_w) + accel_bias;
    const Eigen::Vector3d w = tr.w_i + s.gyro_bias;
    m.gyro = {w.x(), w.y(), w.z()};
    m.accel = {f.x(), f.y(), f.z()};
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.imu_to_camera.R.data()) = s.R_ci;
    m.imu_to_camera.t = {s.t_ci.x(), s.t_ci.y(), s.t_ci.z()};
    r.push("imu", m);
    truths.push_back(tr);
    if (i % 100 == 0) r.step();
  }
  r.step();
  auto out = r.outputs<Pose>("pose");
  ASSERT_EQ(out.size(), truths.size());
  EXPECT_EQ(r.counter("static_start_moving"), 0);
  max_pos_err = 0;
  max_rot_err = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    Eigen::Matrix3d R_wc;
    Eigen::Vector3d c;
    camera_of(s, truths[i], R_wc, c);
    max_pos_err = std::max(max_pos_err, (t_of(*out[i]) - c).norm());
    max_rot_err =
        std::max(max_rot_err, Eigen::AngleAxisd(R_of(*out[i]).transpose() * R_wc).angle());
    final_c = t_of(*out[i]);
  }
  std::printf("%s: max position error %.3g m, max rotation error %.3g rad\n",
              ::testing::UnitTest::GetInstance()->current_test_info()->name(), max_pos_err,
              max_rot_err);
}

}  // namespace

TEST(Raw, StaticStartGivesTheIdentityAndStaysPut) {
  RawScenario s = base_scenario();
  s.truth = [&](double) {
    return Truth{s.R_ci, s.t_ci, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  };
  double ep, er;
  Eigen::Vector3d c;
  run_raw(s, ep, er, c);
  EXPECT_LT(ep, 1e-9);
  EXPECT_LT(er, 1e-9);
}

// Smooth motion profiles (the IMU samples a continuous signal; a step in acceleration or rate
// at a sample stamp would be ambiguous for any sampled integrator).
//   bump: a(t) = A sin^2(pi t / T) on [0, T], 0 elsewhere; v and p in closed form.
struct Bump {
  double A, T;
  double a(double t) const {
    return t <= 0 || t >= T ? 0.0 : A * std::pow(std::sin(M_PI * t / T), 2);
  }
  double v(double t) const {
    if (t <= 0) return 0;
    if (t >= T) return A * T / 2;
    return A * (t / 2 - T / (4 * M_PI) * std::sin(2 * M_PI * t / T));
  }
  double p(double t) const {
    if (t <= 0) return 0;
    if (t >= T) return A * T * T / 4 + A * T / 2 * (t - T);
    return A * (t * t / 4 + T * T / (8 * M_PI * M_PI) * (std::cos(2 * M_PI * t / T) - 1));
  }
};
//   ramp: rate(t) = W sin^2(pi t / (2 Tr)) on [0, Tr], W after; angle in closed form.
struct Ramp {
  double W, Tr;
  double rate(double t) const {
    if (t <= 0) return 0;
    return t >= Tr ? W : W * std::pow(std::sin(M_PI * t / (2 * Tr)), 2);
  }
  double angle(double t) const {
    if (t <= 0) return 0;
    if (t >= Tr) return W * (Tr / 2 + (t - Tr));
    return W * (t / 2 - Tr / (2 * M_PI) * std::sin(M_PI * t / Tr));
  }
};

// Second-order integration at 200 Hz of these profiles: the errors are of order
// A * dt^2 * T ~ 1e-5 m; the bounds leave a margin of about 10 over what was measured.
TEST(Raw, SidewaysFlightToTheRight) {
  RawScenario s = base_scenario();
  const Bump bump{1.0, 1.0};  // 1 m/s^2 peak, ends at 0.5 m/s
  s.truth = [&](double t) {
    Truth tr{s.R_ci, s.t_ci, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    tr.a_w = {bump.a(t), 0, 0};
    tr.p_wi += Eigen::Vector3d(bump.p(t), 0, 0);
    return tr;
  };
  double ep, er;
  Eigen::Vector3d c;
  run_raw(s, ep, er, c);
  EXPECT_LT(ep, 1e-4);
  EXPECT_LT(er, 1e-9);  // no rotation at all
  EXPECT_NEAR(c.x(), bump.p(3.0), 1e-4);
  EXPECT_NEAR(c.x(), 0.25 + 0.5 * 2.0, 1e-4);
  EXPECT_NEAR(c.y(), 0, 1e-6);
  EXPECT_NEAR(c.z(), 0, 1e-6);
}

TEST(Raw, ClimbAlongMinusY) {
  RawScenario s = base_scenario();
  const Bump bump{-0.8, 2.0};
  s.truth = [&](double t) {
    Truth tr{s.R_ci, s.t_ci, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    tr.a_w = {0, bump.a(t), 0};
    tr.p_wi += Eigen::Vector3d(0, bump.p(t), 0);
    return tr;
  };
  double ep, er;
  Eigen::Vector3d c;
  run_raw(s, ep, er, c);
  EXPECT_LT(ep, 1e-4);
  EXPECT_NEAR(c.y(), bump.p(3.0), 1e-4);
  EXPECT_LT(c.y(), -1.5);
}

TEST(Raw, PureYawAboutTheImuSwingsTheCameraOnACircle) {
  // The IMU origin stays still and turns left about W's up axis (ramping to 0.8 rad/s); the
  // camera, 10 cm in front of it, swings around it.
  RawScenario s = base_scenario();
  const Eigen::Vector3d up_i = s.R_ci.transpose() * Eigen::Vector3d(0, -1, 0);  // W's up in I
  const Ramp yaw{0.8, 0.5};
  s.truth = [&, up_i](double t) {
    Truth tr;
    tr.R_wi =
        Eigen::AngleAxisd(yaw.angle(t), Eigen::Vector3d(0, -1, 0)).toRotationMatrix() * s.R_ci;
    tr.p_wi = s.t_ci;
    tr.a_w.setZero();
    tr.w_i = yaw.rate(t) * up_i;  // a fixed axis: body rate = world rate
    return tr;
  };
  double ep, er;
  Eigen::Vector3d c;
  run_raw(s, ep, er, c);
  EXPECT_LT(er, 5e-5);
  EXPECT_LT(ep, 5e-5);
  // the camera moved on the circle: an estimate that ignored the lever arm would fail ep
  EXPECT_GT(c.norm(), 0.1);
}

TEST(Raw, CombinationYawClimbAndSideways) {
  // At once: a left yaw ramping to 0.6 rad/s, a sideways bump to the left and a climb, with
  // the accelerometer seeing the translation in a turning frame plus the lever arm.
  RawScenario s = base_scenario();
  s.motion_s = 4.0;
  const Eigen::Vector3d up_i = s.R_ci.transpose() * Eigen::Vector3d(0, -1, 0);
  const Ramp yaw{0.6, 1.0};
  const Bump side{-1.2, 1.5}, climb{-0.6, 2.5};
  s.truth = [&, up_i](double t) {
    Truth tr;
    tr.R_wi =
        Eigen::AngleAxisd(yaw.angle(t), Eigen::Vector3d(0, -1, 0)).toRotationMatrix() * s.R_ci;
    tr.p_wi = s.t_ci + Eigen::Vector3d(side.p(t), climb.p(t), 0);
    tr.a_w = {side.a(t), climb.a(t), 0};
    tr.w_i = yaw.rate(t) * up_i;
    return tr;
  };
  double ep, er;
  Eigen::Vector3d c;
  run_raw(s, ep, er, c);
  EXPECT_LT(er, 5e-5);
  EXPECT_LT(ep, 2e-4);
  EXPECT_LT(c.x(), -2.0);  // went left
  EXPECT_LT(c.y(), -1.0);  // and up
}

TEST(Raw, MovingDuringTheStaticWindowIsReported) {
  auto r = NodeRunner::of<PoseIntegrator>({{"static_duration_s", 0.5}});
  for (int i = 0; i <= 150; ++i) {
    Imu m;
    m.kind = Imu::Kind::kRaw;
    m.stamp = from_seconds(i * 0.005);
    m.gyro = {0, 0, (i % 2) ? 0.5 : -0.5};
    m.accel = {0, 0, 9.81};
    r.push("imu", m);
  }
  r.step();
  EXPECT_EQ(r.counter("static_start_moving"), 1);
  EXPECT_EQ(r.outputs<Pose>("pose").size(), 151u);
}

// ---------------------------------------------------------------------------------------------
// raw kind on the real EuRoC flight: static start, then the first seconds of motion

TEST(EuRoC, FirstSecondsOfFlightAgainstGroundTruth) {
  namespace ev = dfg::pose_integrator::eval;
  const std::string dir = ev::euroc_dir();
  if (dir.empty()) GTEST_SKIP() << "EuRoC excerpt not found under " << ev::data_dir();
  const auto imu = ev::load_imu(dir + "/mav0/imu0/data.csv");
  const auto gt = ev::load_groundtruth(dir + "/groundtruth/V1_01_easy.csv");
  const Eigen::Matrix4d T_B_C = ev::load_T_BS(dir + "/mav0/cam0/sensor.yaml");
  const auto gt_w = ev::groundtruth_in_w(gt, T_B_C);
  ASSERT_EQ(imu.front().stamp, gt.front().stamp);
  const Nanos t0 = gt_w.front().stamp, tm = ev::motion_start(gt_w);
  EXPECT_NEAR(dfg::to_seconds(tm - t0), 5.3, 0.5);  // README: starts to move at ~1403715278.6
  const Nanos t_end = tm + from_seconds(5.0);
  const auto est = ev::run_node(imu, T_B_C, {{"static_duration_s", 4.0}}, t_end);
  ASSERT_GT(est.size(), 1500u);
  const ev::Rms still = ev::rms_error(est, gt_w, t0, tm);
  const ev::Rms r = ev::rms_error(est, gt_w, t0, t_end);
  const ev::RelativeError rel = ev::relative_error(est, gt_w, 0.1, tm - from_seconds(0.5), t_end);
  std::printf(
      "EuRoC until motion start + 5 s: RMS %.4f m, %.4f rad (max %.4f m); static part %.5f m; "
      "relative @0.1 m: %d pairs, RMS %.4f m, %.4f rad\n",
      r.trans, r.rot, r.max_trans, still.trans, rel.pairs, rel.rms_trans, rel.rms_rot);
  EXPECT_LT(still.trans, 0.01);
  EXPECT_LT(still.rot, 0.01);
  // measured 0.130 m, 0.0070 rad, relative 0.056 m (8 pairs): bounds with a margin of 2
  EXPECT_LT(r.trans, 0.26);
  EXPECT_LT(r.rot, 0.014);
  EXPECT_GT(rel.pairs, 5);
  EXPECT_LT(rel.rms_trans, 0.11);
  EXPECT_LT(rel.rms_rot, 0.005);
}

// ---------------------------------------------------------------------------------------------
// the plugin (libdfg_pose_integrator.so) as the executor loads it

TEST(Plugin, LoadsThroughTheCatalogAndRuns) {
  const char* dir = std::getenv("DFG_PLUGIN_PATH");
  if (!dir || !*dir) GTEST_SKIP() << "DFG_PLUGIN_PATH not set (ctest sets it)";
  const std::string path = std::string(dir) + "/libdfg_pose_integrator.so";
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) GTEST_SKIP() << path << " not built";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(path))
      << (catalog.failures().empty() ? "" : catalog.failures()[0].reason);
  const dfg::NodeType* t = catalog.find("pose_integrator");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
  auto r = dfg::testing::NodeRunner::create(catalog, "pose_integrator");
  r.push("imu", navdata(7, 0, 0, 0));
  r.step();
  ASSERT_EQ(r.outputs<Pose>("pose").size(), 1u);
  EXPECT_EQ(r.outputs<Pose>("pose")[0]->stamp, 7);
}
