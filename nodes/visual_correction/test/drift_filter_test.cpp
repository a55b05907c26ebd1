// The drift filter on its own, on drift processes drawn from its own model: it follows the
// drift, its covariance is consistent with its errors (NEES within chi-square bounds), a wrong
// measurement is gated and leaves the state as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "drift_filter.hpp"

using namespace dfg::visual_correction;

namespace {

Eigen::Vector3d normal3(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return {n(rng), n(rng), n(rng)};
}

/// The true drift, advanced as the filter's model says.
struct TrueDrift {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  /// The heading turns about the current centre c_imu (the path flown so far stays).
  void step(std::mt19937& rng, const DriftFilterSettings& s, double dt,
            const Eigen::Vector3d& c_imu) {
    t += v * dt + normal3(rng, s.position_walk * std::sqrt(dt));
    v += normal3(rng, s.velocity_walk * std::sqrt(dt));
    const Eigen::Vector3d u = s.up.normalized();
    const Eigen::Vector3d tilt = normal3(rng, s.tilt_walk * std::sqrt(dt));
    std::normal_distribution<double> n(0.0, s.attitude_walk * std::sqrt(dt));
    const Eigen::Matrix3d dR = exp_so3(tilt - u * u.dot(tilt) + u * n(rng));
    const Eigen::Vector3d c = R * c_imu + t;
    R = dR * R;
    t = c - R * c_imu;  // the centre at c_imu unmoved
  }
};

/// The camera's IMU pose on a slow circle of 3 m radius (so the rotation's lever arm matters).
void imu_pose(double time, Eigen::Matrix3d& R, Eigen::Vector3d& c) {
  const double a = 0.1 * time;
  c = {3 * std::cos(a), 0.2 * std::sin(time), 3 * std::sin(a)};
  R = exp_so3(Eigen::Vector3d(0, -a, 0));
}

Matrix6 measurement_cov() {
  Vector6 d;
  d << 0.02, 0.02, 0.03, 0.003, 0.003, 0.003;  // m, rad
  return d.cwiseAbs2().asDiagonal();
}

}  // namespace

TEST(DriftFilter, StartsAsTheIdentityWithOnlyTheVelocityBiasUnknown) {
  DriftFilter f;
  Eigen::Matrix3d R;
  Eigen::Vector3d c;
  f.correct(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3), R, c);
  EXPECT_TRUE(R.isIdentity());
  EXPECT_TRUE(c.isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ((f.covariance().topLeftCorner<6, 6>().norm()), 0.0);
  f.predict(10.0);
  // Ten seconds of the initial bias: 0.08 m, plus the walks.
  EXPECT_NEAR(std::sqrt(f.covariance()(0, 0)), 0.08, 0.03);
}

TEST(DriftFilter, FollowsADriftAndItsErrorsAreConsistentWithItsCovariance) {
  DriftFilterSettings s;
  s.gate_chi2 = 1e9;  // every measurement fused: the NEES is of the model, not of the gate
  constexpr int kRuns = 40, kSteps = 300;  // 30 s at 10 Hz
  constexpr double kDt = 0.1;
  std::mt19937 rng(7);
  double nees_sum = 0, nis_sum = 0;
  int nees_n = 0, nis_n = 0;
  double err_end = 0, drift_end = 0;
  for (int run = 0; run < kRuns; ++run) {
    DriftFilter f(s);
    TrueDrift truth;
    truth.v = normal3(rng, s.initial_velocity);
    const Matrix6 cov = measurement_cov();
    const Eigen::LLT<Matrix6> L(cov);
    for (int k = 1; k <= kSteps; ++k) {
      Eigen::Matrix3d R_imu, R_true;
      Eigen::Vector3d c_imu, c_true;
      imu_pose(k * kDt, R_imu, c_imu);
      truth.step(rng, s, kDt, c_imu);
      f.predict(kDt, c_imu);
      R_true = truth.R * R_imu;
      c_true = truth.R * c_imu + truth.t;
      // The measured pose: the true one perturbed by noise of the stated covariance.
      Vector6 w;
      std::normal_distribution<double> n(0.0, 1.0);
      for (int i = 0; i < 6; ++i) w(i) = n(rng);
      const Vector6 e = L.matrixL() * w;
      ASSERT_EQ(f.update(R_imu, c_imu, exp_so3(e.tail<3>()) * R_true, c_true + e.head<3>(), cov),
                DriftFilter::Update::kFused);
      nis_sum += f.last_nis();
      ++nis_n;
      // NEES over the 9 error states, from the second half on (the filter has settled).
      if (k > kSteps / 2) {
        Eigen::Matrix<double, 9, 1> err;
        err.segment<3>(0) = truth.t - f.translation();
        err.segment<3>(3) = log_so3(truth.R * f.rotation().transpose());
        err.segment<3>(6) = truth.v - f.velocity();
        nees_sum += err.dot(f.covariance().ldlt().solve(err));
        ++nees_n;
      }
      if (k == kSteps) {
        Eigen::Matrix3d R_est;
        Eigen::Vector3d c_est;
        f.correct(R_imu, c_imu, R_est, c_est);
        err_end += (c_est - c_true).norm() / kRuns;
        drift_end += (c_imu - c_true).norm() / kRuns;
      }
    }
  }
  // Mean NEES of a 9-state filter is 9; mean NIS of a 6-d measurement is 6. Over 40 x 150 (NEES)
  // and 40 x 300 (NIS) samples, correlated in time, a +-15 % band is far beyond the sampling
  // spread of a consistent filter but catches a covariance off by a factor of 1.3.
  EXPECT_NEAR(nees_sum / nees_n, 9.0, 9.0 * 0.15);
  EXPECT_NEAR(nis_sum / nis_n, 6.0, 6.0 * 0.15);
  // And it corrects: the corrected centre is far nearer the truth than the IMU's.
  EXPECT_LT(err_end, 0.35 * drift_end)
      << "corrected " << err_end << " m, IMU " << drift_end << " m";
}

TEST(DriftFilter, GatesAWrongMeasurementAndKeepsItsState) {
  DriftFilter f;
  const Matrix6 cov = measurement_cov();
  Eigen::Matrix3d R_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d c_imu(1, 0, 2);
  for (int k = 0; k < 50; ++k) {
    f.predict(0.1);
    ASSERT_EQ(f.update(R_imu, c_imu, R_imu, c_imu, cov), DriftFilter::Update::kFused);
  }
  const Eigen::Vector3d t = f.translation();
  const Matrix9 P = f.covariance();
  // A PnP that converged on the wrong surface: half a metre off.
  EXPECT_EQ(f.update(R_imu, c_imu, R_imu, c_imu + Eigen::Vector3d(0.5, 0, 0), cov),
            DriftFilter::Update::kRejected);
  EXPECT_GT(f.last_nis(), 22.46);
  EXPECT_TRUE(f.translation().isApprox(t));
  EXPECT_TRUE(f.covariance().isApprox(P));
  // Rotated by 3 degrees.
  EXPECT_EQ(f.update(R_imu, c_imu, exp_so3(Eigen::Vector3d(0, 0.05, 0)) * R_imu, c_imu, cov),
            DriftFilter::Update::kRejected);
  // NaN anywhere, or a covariance that is no covariance: no update.
  Matrix6 nan_cov = cov;
  nan_cov(0, 0) = NAN;
  EXPECT_EQ(f.update(R_imu, c_imu, R_imu, c_imu, nan_cov), DriftFilter::Update::kBadMeasurement);
  EXPECT_EQ(f.update(R_imu, c_imu, R_imu, Eigen::Vector3d(NAN, 0, 0), cov),
            DriftFilter::Update::kBadMeasurement);
  EXPECT_EQ(f.update(R_imu, c_imu, R_imu, c_imu, -Matrix6::Identity()),
            DriftFilter::Update::kBadMeasurement);
  EXPECT_TRUE(f.translation().isApprox(t));
}

TEST(DriftFilter, AHeadingDriftMovesFarCentresMoreThanNearOnes) {
  // The correction turns about W's origin: a heading error of the integration displaces the
  // centre by its distance from the origin times the angle. Measured so, the filter puts it in R_c.
  DriftFilter f;
  const Eigen::Matrix3d Rz = exp_so3(Eigen::Vector3d(0, 0.01, 0));  // about W's y (vertical)
  Matrix6 cov = measurement_cov();
  for (int k = 0; k < 200; ++k) {
    f.predict(0.1);
    const Eigen::Vector3d c_imu(0.05 * k, 0, 0.1 * k);  // 2 m out ... 22 m out
    f.update(Eigen::Matrix3d::Identity(), c_imu, Rz, Rz * c_imu, cov);
  }
  EXPECT_NEAR(log_so3(f.rotation()).y(), 0.01, 0.001);
  EXPECT_LT(f.translation().norm(), 0.05);
}
