#include "baseline_motion.hpp"

#include <algorithm>
#include <cmath>

namespace dfg::controller {

BaselineMotion::BaselineMotion(double amplitude, double speed, Nanos control_period)
    : speed_(speed) {
  if (amplitude <= 0 || speed <= 0 || control_period <= 0) {
    quarter_ticks_ = 0;
    return;
  }
  // a quarter cycle moves the altitude by one amplitude
  const double quarter_s = amplitude / speed;
  quarter_ticks_ =
      std::max(1, static_cast<int>(std::lround(quarter_s / to_seconds(control_period))));
}

double BaselineMotion::next() {
  if (!enabled()) return 0.0;
  const int q = quarter_ticks_;
  const double vz = (phase_ < q || phase_ >= 3 * q) ? speed_ : -speed_;
  phase_ = (phase_ + 1) % (4 * q);
  return vz;
}

}  // namespace dfg::controller
