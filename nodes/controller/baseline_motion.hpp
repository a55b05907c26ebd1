#pragma once
// BaselineMotion: the up-and-down motion that gives the key-image gate its vertical baseline
// (thesis 5.2.1 "baseline motion", 5.2.2 "automatic baseline motion"). One cycle is a
// triangle wave of the altitude: up by the amplitude, down by twice it, up by it again, at a
// fixed vertical speed, so the altitude deviates by +-amplitude (thesis 6.6: +-0.2 m at about
// 0.5 m/s) and a cycle ends where it began. Quantized to whole control ticks.
#include <cstdint>

#include "dfg/time.hpp"

namespace dfg::controller {

class BaselineMotion {
 public:
  BaselineMotion(double amplitude, double speed, Nanos control_period);

  bool enabled() const { return quarter_ticks_ > 0; }
  /// Ticks of one full cycle (4 quarters); 0 when disabled.
  int cycle_ticks() const { return 4 * quarter_ticks_; }
  /// The vertical velocity (m/s, +up) of the next tick; advances the phase by one tick.
  double next();
  /// Starts a new cycle (phase 0).
  void restart() { phase_ = 0; }
  /// True when the phase is at the start of a cycle (the altitude is back where it began).
  bool at_cycle_start() const { return phase_ == 0; }
  double speed() const { return speed_; }

 private:
  double speed_;
  int quarter_ticks_;
  int phase_ = 0;
};

}  // namespace dfg::controller
