#pragma once
// Scoring the pose integrator's raw kind on the EuRoC V1_01_easy IMU log against ground truth
// (shared by the fast test, the slow test and the pose_integrator_euroc_eval tool).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dfg/time.hpp"
#include "dfg/value.hpp"
#include "dfg_msg/imu.hpp"

namespace dfg::pose_integrator::eval {

/// ../shared/data relative to the repo root: env DFG_DATA, else DFG_SOURCE_DIR/../shared/data.
std::string data_dir();
/// The EuRoC excerpt's folder, or "" when it is absent.
std::string euroc_dir();

struct StampedPose {
  Nanos stamp = 0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

struct ImuRow {
  Nanos stamp = 0;
  Eigen::Vector3d gyro, accel;
};

/// mav0/imu0/data.csv
std::vector<ImuRow> load_imu(const std::string& path);
/// groundtruth/V1_01_easy.csv: world_T_body (body = IMU) at the camera stamps.
std::vector<StampedPose> load_groundtruth(const std::string& path);
/// The gyro and accelerometer biases the re-estimated ground truth gives (columns 14-19).
struct BiasRow {
  Nanos stamp = 0;
  Eigen::Vector3d gyro, accel;
};
std::vector<BiasRow> load_groundtruth_biases(const std::string& path);
/// Subtracts the ground-truth biases (nearest row) from the IMU rows: an oracle, only to show
/// how much of the drift the unobservable biases cause.
std::vector<ImuRow> subtract_biases(std::vector<ImuRow> rows, const std::vector<BiasRow>& biases);

/// T_BS of a sensor.yaml (4x4 row-major: camera to body).
Eigen::Matrix4d load_T_BS(const std::string& sensor_yaml);

/// The Imu message of one row, with imu_to_camera = inverse(T_BS of cam0).
msg::Imu to_message(const ImuRow& row, const Eigen::Matrix4d& T_B_C);

/// Runs the node through the harness on the rows with stamp <= t_end (all when t_end == 0).
std::vector<StampedPose> run_node(const std::vector<ImuRow>& rows, const Eigen::Matrix4d& T_B_C,
                                  Value::Map params, Nanos t_end = 0);

/// Ground-truth camera poses in W (the camera frame at gt[0]'s stamp):
/// T_WC(t) = (T_RB(t0) T_BC)^-1 T_RB(t) T_BC.
std::vector<StampedPose> groundtruth_in_w(const std::vector<StampedPose>& gt_body,
                                          const Eigen::Matrix4d& T_B_C);

/// Pose of `track` (sorted by stamp) at `t`: linear in position, slerp in rotation; false when
/// t is outside the track.
bool interpolate(const std::vector<StampedPose>& track, Nanos t, StampedPose& out);

/// Angle of R_a^T R_b (rad): the thesis' eq. 6.2 in matrix form.
double rotation_angle(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb);

struct Rms {
  int n = 0;
  double trans = 0;  ///< m, eq. 6.1 + 6.3
  double rot = 0;    ///< rad, eq. 6.2 + 6.3
  double max_trans = 0, final_trans = 0;
};
/// RMS over the ground-truth stamps in [t_from, t_to].
Rms rms_error(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt_w,
              Nanos t_from, Nanos t_to);

/// First ground-truth stamp whose camera centre is more than `dist` from the start.
Nanos motion_start(const std::vector<StampedPose>& gt_w, double dist = 0.02);

/// Relative motion between consecutive key images, thesis 6.3 / figure 6.5: key images are
/// selected on the ground truth by eq. 4.1 with B_min = `baseline` among the ground-truth
/// stamps in [t_from, t_to]; the errors compare T_{i-1}^-1 T_i of the estimate and the truth.
struct RelativeError {
  double baseline = 0;
  int pairs = 0;
  double rms_trans = 0, rms_rot = 0;  ///< m, rad
  double median_trans = 0, median_rot = 0;
  double mean_length = 0;  ///< m, mean true distance between the key images
};
RelativeError relative_error(const std::vector<StampedPose>& est,
                             const std::vector<StampedPose>& gt_w, double baseline, Nanos t_from,
                             Nanos t_to);

}  // namespace dfg::pose_integrator::eval
