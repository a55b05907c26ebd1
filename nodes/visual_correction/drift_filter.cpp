#include "drift_filter.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace dfg::visual_correction {

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

DriftFilter::DriftFilter(const DriftFilterSettings& s) : s_(s) {
  P_.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() * s_.initial_velocity * s_.initial_velocity;
}

void DriftFilter::predict(double dt, const Eigen::Vector3d& c_imu) {
  if (!(dt > 0)) return;
  t_ += v_ * dt;
  Matrix9 F = Matrix9::Identity();
  F.block<3, 3>(0, 6) = Eigen::Matrix3d::Identity() * dt;
  P_ = F * P_ * F.transpose();
  const double qp = s_.position_walk * s_.position_walk * dt;
  const Eigen::Matrix3d uu = s_.up.normalized() * s_.up.normalized().transpose();
  const Eigen::Matrix3d Qw = (s_.attitude_walk * s_.attitude_walk * uu +
                              s_.tilt_walk * s_.tilt_walk * (Eigen::Matrix3d::Identity() - uu)) *
                             dt;
  // R_c <- Exp(w) R_c with t_c <- t_c + [R_c c_imu]x w: c = R_c c_imu + t_c does not move.
  Eigen::Matrix<double, 9, 3> G = Eigen::Matrix<double, 9, 3>::Zero();
  G.block<3, 3>(0, 0) = skew(R_ * c_imu);
  G.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity();
  P_ += G * Qw * G.transpose();
  const double qv = s_.velocity_walk * s_.velocity_walk * dt;
  for (int i = 0; i < 3; ++i) {
    P_(i, i) += qp;
    P_(6 + i, 6 + i) += qv;
  }
}

Eigen::Matrix<double, 6, 9> DriftFilter::pose_jacobian(const Eigen::Vector3d& c_imu) const {
  // c = Exp(dphi) R_c c_imu + t_c + dt  ~  c^ - [R_c c_imu]x dphi + dt;  phi = dphi.
  Eigen::Matrix<double, 6, 9> H = Eigen::Matrix<double, 6, 9>::Zero();
  H.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity();
  H.block<3, 3>(0, 3) = -skew(R_ * c_imu);
  H.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity();
  return H;
}

DriftFilter::Update DriftFilter::update(const Eigen::Matrix3d& R_imu, const Eigen::Vector3d& c_imu,
                                        const Eigen::Matrix3d& R_meas,
                                        const Eigen::Vector3d& c_meas, const Matrix6& cov) {
  if (!R_imu.allFinite() || !c_imu.allFinite() || !R_meas.allFinite() || !c_meas.allFinite() ||
      !cov.allFinite())
    return Update::kBadMeasurement;
  Eigen::Matrix3d R_pred;
  Eigen::Vector3d c_pred;
  correct(R_imu, c_imu, R_pred, c_pred);
  Vector6 y;
  y.head<3>() = c_meas - c_pred;
  y.tail<3>() = log_so3(R_meas * R_pred.transpose());
  const Eigen::Matrix<double, 6, 9> H = pose_jacobian(c_imu);
  const Matrix6 S = H * P_ * H.transpose() + cov;
  const Eigen::LDLT<Matrix6> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return Update::kBadMeasurement;
  nis_ = y.dot(ldlt.solve(y));
  if (!std::isfinite(nis_)) return Update::kBadMeasurement;
  if (nis_ > s_.gate_chi2) return Update::kRejected;
  const Eigen::Matrix<double, 9, 6> K = (ldlt.solve(H * P_)).transpose();  // P H^T S^-1
  const Eigen::Matrix<double, 9, 1> dx = K * y;
  t_ += dx.segment<3>(0);
  R_ = exp_so3(dx.segment<3>(3)) * R_;
  v_ += dx.segment<3>(6);
  // Joseph form: stays symmetric and positive however the gains round.
  const Matrix9 I_KH = Matrix9::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * cov * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return Update::kFused;
}

void DriftFilter::correct(const Eigen::Matrix3d& R_imu, const Eigen::Vector3d& c_imu,
                          Eigen::Matrix3d& R, Eigen::Vector3d& c) const {
  R = R_ * R_imu;
  c = R_ * c_imu + t_;
}

Matrix6 DriftFilter::pose_covariance(const Eigen::Vector3d& c_imu) const {
  const Eigen::Matrix<double, 6, 9> H = pose_jacobian(c_imu);
  return H * P_ * H.transpose();
}

}  // namespace dfg::visual_correction
