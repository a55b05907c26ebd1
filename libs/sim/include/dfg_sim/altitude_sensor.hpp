#pragma once
// The AR.Drone's ultrasonic altimeter, simulated: the distance from the drone straight down to
// whatever is below it (the floor, or the top of a box it flies over), as the altitude above that
// surface (the drone reports it tilt-compensated), with white noise, a range it works in and
// dropouts (a soft or slanted surface that returns no echo).
//
// The beam is a cone (the AR.Drone 2's transducer: about 25 deg wide): the nearest echo within it
// wins, so an edge is seen a little before the drone is above it. Sampled as the beam's axis and
// a ring of rays at its half-angle, each found by sphere tracing the scene's distance function.
#include <optional>

#include "dfg_sim/geometry.hpp"
#include "dfg_sim/rng.hpp"
#include "dfg_sim/scene.hpp"

namespace dfg::sim {

struct AltitudeSensorSettings {
  double noise = 0.02;           ///< m, white, on every reading
  double min_range = 0.25;       ///< m: nearer, no echo is told from the transmit pulse
  double max_range = 6.0;        ///< m: beyond, no echo comes back
  double dropout = 0.02;         ///< probability that a reading in range is missing
  double beam_half_angle = 0.2;  ///< rad (about 11.5 deg); 0: a single ray
};

class AltitudeSensor {
 public:
  AltitudeSensor(const AltitudeSensorSettings& s, std::uint64_t seed);

  /// The altitude reading of a drone at p_S with attitude R_SQ (Q's z up) at scene time t, or
  /// nothing (out of range, dropout). The reading is the slant range to the nearest surface in
  /// the beam times the cosine of the drone's tilt, plus noise.
  std::optional<double> measure(const Scene& scene, const Vec3& p_S, const Mat3& R_SQ, double t);

  /// The noise-free slant range from p along the unit direction d to the first surface of an
  /// active object (the ground included) within max_range; infinity when nothing is hit.
  static double range(const Scene& scene, const Vec3& p, const Vec3& d, double t, double max_range);

  const AltitudeSensorSettings& settings() const { return s_; }

 private:
  AltitudeSensorSettings s_;
  Rng rng_;
};

}  // namespace dfg::sim
