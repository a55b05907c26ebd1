#include "altitude_filter.hpp"

#include <cmath>

namespace dfg::pose_integrator {

AltitudeFilter::AltitudeFilter(const AltitudeFilterSettings& s) : s_(s) {
  // z starts known (the camera is at W's origin), the bias does not; s is set by the first
  // reading
  P_(1, 1) = s_.initial_bias * s_.initial_bias;
}

void AltitudeFilter::predict(double dz, double dt) {
  if (!(dt > 0)) {
    x_(0) += dz;
    return;
  }
  x_(0) += dz - x_(1) * dt;
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 1) = -dt;
  P_ = F * P_ * F.transpose();
  P_(0, 0) += s_.velocity_noise * s_.velocity_noise * dt;
  P_(1, 1) += s_.bias_walk * s_.bias_walk * dt;
}

// s := value, with the given variance, correlated with z as `z - h` is (the reading that set
// it is independent of everything before).
void AltitudeFilter::set_surface(double value, double variance) {
  x_(2) = value;
  P_.row(2) = P_.row(0);
  P_.col(2) = P_.col(0);
  P_(2, 2) = P_(0, 0) + variance;
}

AltitudeFilter::Update AltitudeFilter::update(double h) {
  const double r = s_.height_noise * s_.height_noise;
  if (!has_reading_) {
    has_reading_ = true;
    set_surface(x_(0) - h, r);
    nis_ = 0;
    last_h_ = h;
    z_at_last_h_ = x_(0);
    return Update::kFirst;
  }
  // How much the reading changed beyond what the drone's own motion explains: the integrated
  // motion over the few tens of ms since the last reading is good to millimetres, so a jump
  // is the surface below (a box's edge, a beam seen at its side), not a climb or a descent.
  // A jump must also be one from the estimate: two noisy readings in a row are not a surface.
  const double jump = (h - last_h_) - (x_(0) - z_at_last_h_);
  const double nu_before = h - (x_(0) - x_(2));
  last_h_ = h;
  Update result = Update::kFused;
  if (std::abs(jump) > s_.step && std::abs(nu_before) > s_.step) {
    // the reading agrees with z again; the new surface holds the two readings' noise
    x_(2) -= jump;
    P_(2, 2) += 2 * r;
    result = Update::kNewSurface;
  }
  const double nu = h - (x_(0) - x_(2));  // innovation
  const Eigen::RowVector3d H(1, 0, -1);
  const double S = (H * P_ * H.transpose())(0, 0) + r;
  nis_ = nu * nu / S;
  if (nis_ > s_.gate_sigma * s_.gate_sigma) {
    // Far from the estimate, yet not a jump from the last reading: the surface changed over
    // several readings (the beam climbing a box's side, a ramp), or one echo was wrong. Not
    // fused; when the next readings agree among themselves but not with the estimate, the
    // surface moved: it is anchored at them, since the covariance (consistent, see the tests)
    // says that the estimate itself cannot be that far off.
    z_at_last_h_ = x_(0);
    if (++rejected_run_ < s_.reanchor_after) return Update::kRejected;
    rejected_run_ = 0;
    set_surface(x_(0) - h, r);
    return Update::kNewSurface;
  }
  rejected_run_ = 0;
  const Eigen::Vector3d K = P_ * H.transpose() / S;
  x_ += K * nu;
  // Joseph form: stays symmetric and positive over hours of 25 Hz updates
  const Eigen::Matrix3d I_KH = Eigen::Matrix3d::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * r * K.transpose();
  z_at_last_h_ = x_(0);
  return result;
}

}  // namespace dfg::pose_integrator
