#include "dfg_sim/altitude_sensor.hpp"

#include <cmath>
#include <limits>

namespace dfg::sim {

AltitudeSensor::AltitudeSensor(const AltitudeSensorSettings& s, std::uint64_t seed)
    : s_(s), rng_(seed) {}

double AltitudeSensor::range(const Scene& scene, const Vec3& p, const Vec3& d, double t,
                             double max_range) {
  // Sphere tracing: every shape's distance is exact or a lower bound, so a step of the nearest
  // distance never passes a surface. A step of at least 1 mm bounds the loop at grazing angles.
  constexpr double kHit = 1e-4, kMinStep = 1e-3;
  double s = 0;
  for (int i = 0; i < 512 && s <= max_range; ++i) {
    const double dist = scene.nearest(p + d * s, t, false).distance;
    if (dist < kHit) return s;
    s += std::max(dist, kMinStep);
  }
  return std::numeric_limits<double>::infinity();
}

std::optional<double> AltitudeSensor::measure(const Scene& scene, const Vec3& p_S, const Mat3& R_SQ,
                                              double t) {
  const Vec3 down = R_SQ * Vec3{0, 0, -1};
  const Vec3 ex = R_SQ * Vec3{1, 0, 0}, ey = R_SQ * Vec3{0, 1, 0};
  const double far = s_.max_range / std::max(std::cos(s_.beam_half_angle), 0.1);
  double nearest = range(scene, p_S, down, t, far);
  if (s_.beam_half_angle > 0) {
    const double c = std::cos(s_.beam_half_angle), sn = std::sin(s_.beam_half_angle);
    constexpr int kRing = 8;
    for (int k = 0; k < kRing; ++k) {
      const double a = 2 * kPi * k / kRing;
      const Vec3 d = down * c + (ex * std::cos(a) + ey * std::sin(a)) * sn;
      // an echo from the cone's edge travels the slant; the sensor times it as a range
      nearest = std::min(nearest, range(scene, p_S, d, t, far));
    }
  }
  // Drawn for every reading, in or out of range, so the stream of numbers does not depend on
  // the scene (a reading's noise is the same whatever came before).
  const double noise = s_.noise * rng_.normal();
  const bool dropped = rng_.uniform() < s_.dropout;
  if (!std::isfinite(nearest) || nearest < s_.min_range || nearest > s_.max_range || dropped)
    return std::nullopt;
  // tilt-compensated, as the AR.Drone reports it: the vertical component of the beam's axis
  const double cos_tilt = std::max(-down.z, 0.0);
  return nearest * cos_tilt + noise;
}

}  // namespace dfg::sim
