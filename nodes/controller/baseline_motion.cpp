#include "baseline_motion.hpp"

#include <algorithm>
#include <cmath>

namespace dfg::controller {

BaselineMotion::BaselineMotion(double amplitude, double speed, Nanos control_period,
                               double axis_deg)
    : speed_(speed),
      axis_y_(std::sin(axis_deg * M_PI / 180.0)),
      axis_z_(std::cos(axis_deg * M_PI / 180.0)) {
  if (amplitude <= 0 || speed <= 0 || control_period <= 0) {
    quarter_ticks_ = 0;
    return;
  }
  // a quarter cycle moves the altitude by one amplitude
  const double quarter_s = amplitude / speed;
  quarter_ticks_ =
      std::max(1, static_cast<int>(std::lround(quarter_s / to_seconds(control_period))));
}

BaselineMotion::Velocity BaselineMotion::next() {
  if (!enabled()) return {};
  const int q = quarter_ticks_;
  const double v = (phase_ < q || phase_ >= 3 * q) ? speed_ : -speed_;
  phase_ = (phase_ + 1) % (4 * q);
  return {v * axis_y_, v * axis_z_};
}

}  // namespace dfg::controller
