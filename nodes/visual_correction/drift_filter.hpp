#pragma once
// The drift of the IMU pose, estimated as a rigid correction of W and fused with visual
// measurements of the camera pose: an error-state Kalman filter.
//
// The integrated pose drifts (the navdata's velocity bias, the heading's random walk) but is
// smooth and accurate over short spans. So the filter does not re-estimate the pose itself; it
// estimates the correction C = (R_c, t_c) that takes the IMU's pose to the true one:
//
//   R = R_c R_imu,   c = R_c c_imu + t_c          (camera orientation and centre in W)
//
// as ROS' map -> odom transform does for odometry. Nominal state (R_c, t_c, v_c), error state
// (dt, dphi, dv) in W, 9 numbers: t_c' = v_c (the velocity bias, integrated), v_c a random walk
// (the bias walk), R_c a random walk about the current centre (the heading drift; roll and pitch
// from gravity hardly drift, but the filter does not assume it), t_c a random walk too (the
// velocity's white noise, integrated). At the start C is the identity with no uncertainty in t_c
// and R_c (W is the first IMU pose by definition); only the initial velocity bias is unknown.
//
// A measurement is a camera pose in W with its 6x6 covariance over (c, phi) (the PnP of the
// current frame against the landmarks, see landmark_tracker.hpp). One whose normalised
// innovation squared exceeds the gate (chi-square, 6 degrees of freedom) is not fused.
#include <Eigen/Core>

namespace dfg::visual_correction {

struct DriftFilterSettings {
  double position_walk = 0.0015;    ///< m/sqrt(s): t_c's random walk
  double velocity_walk = 0.0025;    ///< m/s/sqrt(s): v_c's random walk (the bias walk)
  double initial_velocity = 0.008;  ///< m/s: std of v_c per axis at the start
  double attitude_walk = 0.002;     ///< rad/sqrt(s): R_c's random walk about `up` (heading)
  double tilt_walk = 0.0002;        ///< rad/sqrt(s): about the horizontal axes (roll, pitch)
  /// W's up direction: the navdata's roll and pitch are measured against gravity and hardly
  /// drift, the heading does. The default: the camera was level at the start (y down).
  Eigen::Vector3d up = Eigen::Vector3d(0, -1, 0);
  double gate_chi2 = 22.46;  ///< NIS bound: chi-square, 6 dof, 0.999
};

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

class DriftFilter {
 public:
  explicit DriftFilter(const DriftFilterSettings& s = {});

  /// Time moved on by dt seconds (>= 0), the IMU's camera centre at c_imu. A change of R_c is
  /// a change of the heading from now on, not of the path flown: it turns W about the
  /// current centre, so its noise enters t_c with the lever R_c c_imu (the centre stays put).
  void predict(double dt, const Eigen::Vector3d& c_imu = Eigen::Vector3d::Zero());

  enum class Update { kFused, kRejected, kBadMeasurement };
  /// A measured camera pose (R_meas, c_meas) in W, covariance `cov` over (c, phi), taken when
  /// the IMU's pose was (R_imu, c_imu).
  Update update(const Eigen::Matrix3d& R_imu, const Eigen::Vector3d& c_imu,
                const Eigen::Matrix3d& R_meas, const Eigen::Vector3d& c_meas, const Matrix6& cov);

  /// The corrected camera pose for an IMU pose.
  void correct(const Eigen::Matrix3d& R_imu, const Eigen::Vector3d& c_imu, Eigen::Matrix3d& R,
               Eigen::Vector3d& c) const;
  /// The covariance of the corrected camera pose over (c, phi) for an IMU pose at c_imu.
  Matrix6 pose_covariance(const Eigen::Vector3d& c_imu) const;

  const Eigen::Matrix3d& rotation() const { return R_; }
  const Eigen::Vector3d& translation() const { return t_; }
  const Eigen::Vector3d& velocity() const { return v_; }
  const Matrix9& covariance() const { return P_; }
  /// The last update's normalised innovation squared (fused or not).
  double last_nis() const { return nis_; }

 private:
  /// d(c, phi) / d(dt, dphi, dv) at an IMU centre.
  Eigen::Matrix<double, 6, 9> pose_jacobian(const Eigen::Vector3d& c_imu) const;

  DriftFilterSettings s_;
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
  Matrix9 P_ = Matrix9::Zero();
  double nis_ = 0;
};

/// The rotation vector of R (angle-axis, |.| <= pi) and its inverse.
Eigen::Vector3d log_so3(const Eigen::Matrix3d& R);
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w);
/// [w]x: the matrix of w x (.).
Eigen::Matrix3d skew(const Eigen::Vector3d& w);

}  // namespace dfg::visual_correction
