#pragma once
// Fuses altitude readings (the AR.Drone's or the simulator's ultrasonic altimeter, the Tello's
// height) into the vertical component of the integrated position.
//
// A three-state Kalman filter along W's up direction: x = (z, b, s), z the camera's height above
// W's origin, b the bias of the integrated vertical velocity (the navdata's v_z bias, or what a
// raw IMU's accelerometer bias makes of it), s the height of the surface below. The integrator's
// vertical displacement drives it (z += dz - b dt); a reading h measures z - s. s is in the state
// (not a constant) so that the uncertainty of where the surface is, from the reading that set
// it, is in the covariance: only z - s is observed, z itself through the integration.
//
// The surface is not the floor everywhere: flying over a box, the reading drops by the box's
// height, within one reading or over a few as the beam climbs the box's side. A change of the
// reading since the last one that the drone's integrated vertical motion does not explain, by
// more than `step`, is taken as the surface below moving (s moves by it) and never pulls z: the
// estimate does not sink into the box, nor climb out of a hole. A reading still more than
// `gate_sigma` innovation standard deviations away is not fused (a surface that changed by
// less than `step` per reading, a ramp, or a wrong echo), and `reanchor_after` of them in a row
// move s to them; a surface that changes by less than the gate is fused like a climb, which it
// cannot be told from. The first reading defines s (z is known there: the integrator's own).
#include <Eigen/Core>

namespace dfg::pose_integrator {

struct AltitudeFilterSettings {
  double height_noise = 0.02;    ///< m, std of a reading (sensor noise and surface roughness)
  double velocity_noise = 0.05;  ///< m/sqrt(s): the integrated motion's white noise
  double bias_walk = 0.005;      ///< m/s/sqrt(s): how fast the vertical velocity bias wanders
  double initial_bias = 0.05;    ///< m/s, std of the bias before any reading
  double step = 0.1;             ///< m: a larger unexplained change between readings: a new surface
  double gate_sigma = 4.0;       ///< innovations beyond this many std are not fused
  int reanchor_after = 3;        ///< ... and so many in a row are a new surface
};

class AltitudeFilter {
 public:
  explicit AltitudeFilter(const AltitudeFilterSettings& s = {});

  /// The integrator moved the camera by dz along up over dt seconds.
  void predict(double dz, double dt);

  enum class Update { kFirst, kFused, kNewSurface, kRejected };
  /// A reading of the height above the surface below (m).
  Update update(double h);

  bool has_reading() const { return has_reading_; }
  double z() const { return x_(0); }            ///< height above W's origin along up (m)
  double bias() const { return x_(1); }         ///< vertical velocity bias (m/s)
  double variance() const { return P_(0, 0); }  ///< of z (m^2)
  /// Of z - s, the height above the surface below (m^2).
  double height_variance() const { return P_(0, 0) - 2 * P_(0, 2) + P_(2, 2); }
  double surface() const { return x_(2); }  ///< height of the surface below along up (m)
  /// The last update's normalised innovation squared (chi-square, 1 degree of freedom).
  double last_nis() const { return nis_; }

 private:
  AltitudeFilterSettings s_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
  void set_surface(double s, double variance);
  double last_h_ = 0, z_at_last_h_ = 0;  // the last reading, and z when it came
  int rejected_run_ = 0;                 // readings not fused in a row
  double nis_ = 0;
  bool has_reading_ = false;
};

}  // namespace dfg::pose_integrator
