#pragma once
// pose_integrator: IMU messages to the camera pose in the world frame W (thesis 3.2).
#include <memory>
#include <optional>
#include <string>

#include "altitude_filter.hpp"
#include "dfg/node.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/scalar.hpp"
#include "navdata_integrator.hpp"
#include "strapdown_integrator.hpp"

namespace dfg::pose_integrator {

class PoseIntegrator final : public Node {
 public:
  static void declare(Contract& c);
  explicit PoseIntegrator(const Params& p);
  void process(Context& ctx) override;

 private:
  bool accept(Context& ctx, const msg::Imu& imu);
  void on_height(Context& ctx, const msg::Scalar& h);
  /// W's up direction, once it is known (navdata: the roll and pitch that define W; raw: the
  /// static start's gravity); the altitude filter runs from then on.
  void set_up(const Eigen::Vector3d& up, const Eigen::Vector3d& t);
  void publish(Context& ctx, Nanos stamp, const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

  InitialOffset offset_;
  double static_duration_, gravity_norm_;
  bool estimate_bias_;
  double max_dt_;
  double static_gyro_std_max_, static_accel_std_max_;
  double still_angle_std_max_;

  bool have_last_ = false;
  Nanos last_stamp_ = 0;
  std::optional<msg::Imu::Kind> kind_;
  NavdataIntegrator navdata_;
  std::unique_ptr<StrapdownIntegrator> strapdown_;
  msg::Transform extrinsic_;

  // altitude fusion (the optional `height` input)
  AltitudeFilter altitude_;
  double height_max_age_;
  bool have_up_ = false;
  Eigen::Vector3d up_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_t_ = Eigen::Vector3d::Zero();  // the integrator's position, last message
  Nanos last_pose_stamp_ = 0;
  bool have_pose_stamp_ = false;
  bool have_height_ = false;
  Nanos last_height_stamp_ = 0;
};

/// W's up direction from the navdata angles that define W (Q: x front, y left, z up;
/// R_SQ = Rz(rot_z) Ry(rot_y) Rx(rot_x)), in the camera axes of that message.
Eigen::Vector3d up_in_first_camera(double rot_x, double rot_y);

/// Checks that every number of the message's kind is finite.
bool imu_finite(const msg::Imu& imu);
/// Checks that every number of the message's kind is within what any IMU can measure (see
/// kMax* in pose_integrator.cpp): beyond, it is corrupt data, and integrating a finite but huge
/// value overflows the pose to infinity for good (found by fuzz/pose_integrator_fuzzer.cpp).
bool imu_plausible(const msg::Imu& imu);

}  // namespace dfg::pose_integrator
