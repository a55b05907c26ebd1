#pragma once
// Thesis 3.2: camera pose from the AR.Drone's navdata (orientation angles and body velocities
// in the quad-rotor frame Q), exactly as the thesis does it:
//   1. subtract the initial angles (the world frame W is the camera frame at start-up),
//   2. swap axes to the camera frame C (eq. 3.1): rot_x^C = -rot_y^Q, rot_y^C = -rot_z^Q,
//      rot_z^C = rot_x^Q,
//   3. compose the rotation in the order the thesis found empirically: rot_z^Q, then rot_y^Q,
//      then rot_x^Q (intrinsic yaw-pitch-roll), which in camera axes is y -> x -> z:
//      R_WC = R_y(rot_y^C) * R_x(rot_x^C) * R_z(rot_z^C),
//   4. velocity to the camera frame (eq. 3.2): v^C = (-v_y^Q, -v_z^Q, v_x^Q),
//   5. velocity to the world frame (eq. 3.3): v^W = R_WC * v^C,
//   6. position as the sum of v_i^W * dt_i, dt_i = t_i - t_{i-1} (eq. 3.4).
#include <Eigen/Core>

#include "dfg/time.hpp"

namespace dfg::pose_integrator {

/// How the start-up orientation is removed.
enum class InitialOffset {
  kAngles,    ///< the thesis: subtract the initial angles, then build R (exact for yaw only)
  kRotation,  ///< R_WC = R(angles_0)^T * R(angles): exact for any start attitude
};

struct NavdataSample {
  Nanos stamp = 0;
  double rot_x = 0, rot_y = 0, rot_z = 0;  ///< rad, quad-rotor frame Q
  double v_x = 0, v_y = 0, v_z = 0;        ///< m/s, quad-rotor frame Q
};

/// Rotation of the camera frame C from the Q-frame angles as eq. 3.1 and the z,y,x order give
/// it (no offset removed): R_y(-rot_z) * R_x(-rot_y) * R_z(rot_x).
Eigen::Matrix3d camera_rotation_from_q_angles(double rot_x, double rot_y, double rot_z);

/// Eq. 3.2: the velocity vector in camera axes.
inline Eigen::Vector3d camera_velocity_from_q(double v_x, double v_y, double v_z) {
  return {-v_y, -v_z, v_x};
}

class NavdataIntegrator {
 public:
  /// `still_window` > 0: the drone is still for that long from the first sample (on the ground
  /// before take-off, or hovering), and W's attitude is the mean of the angles over it rather
  /// than the first sample's alone, whose white noise would otherwise stay in every pose as an
  /// offset (0.002 rad per axis for the simulated navdata). Until the window ends the pose is
  /// the identity (the drone by assumption at W's origin), as the raw kind's static start.
  explicit NavdataIntegrator(InitialOffset offset = InitialOffset::kAngles, Nanos still_window = 0)
      : offset_(offset), still_window_(still_window) {}

  /// Integrates one sample (stamps strictly increasing: the caller checks). The first sample
  /// (or the still window's mean) defines W and the angle offset; its pose is the identity.
  void add(const NavdataSample& s);

  bool initialized() const { return initialized_; }
  /// The still window: samples averaged, and the largest standard deviation of an angle over
  /// them (rad): a drone that moved in the window shows it here. Valid once initialized().
  int still_samples() const { return still_n_; }
  double still_angle_std() const;
  /// The angles that define W (the first sample's, or the still window's mean).
  double rot_x0() const { return rx0_; }
  double rot_y0() const { return ry0_; }
  const Eigen::Matrix3d& R() const { return R_; }  ///< R_WC
  const Eigen::Vector3d& t() const { return x_; }  ///< camera centre in W

 private:
  void start(const NavdataSample& s);

  InitialOffset offset_;
  Nanos still_window_ = 0;
  bool initialized_ = false;
  // still window: the first sample, and sums of the other samples' angles less its own
  NavdataSample first_;
  int still_n_ = 0;
  Eigen::Vector3d still_sum_ = Eigen::Vector3d::Zero(), still_sum_sq_ = Eigen::Vector3d::Zero();
  Nanos last_stamp_ = 0;
  double rx0_ = 0, ry0_ = 0, rz0_ = 0;
  Eigen::Matrix3d R0t_ = Eigen::Matrix3d::Identity();  // kRotation: R(angles_0)^T
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
};

/// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

}  // namespace dfg::pose_integrator
