#pragma once
// BaselineMotion: the up-and-down motion that gives the key-image gate its vertical baseline
// (thesis 5.2.1 "baseline motion", 5.2.2 "automatic baseline motion"). One cycle is a
// triangle wave along the motion's axis: by the amplitude one way, twice it back, by it again,
// at a fixed speed, so the drone deviates by +-amplitude (thesis 6.6: +-0.2 m at about
// 0.5 m/s) and a cycle ends where it began. Quantized to whole control ticks.
//
// The axis lies in the drone's y-z plane, at axis_deg from the vertical towards its left
// (0: up and down, the thesis; 90: side to side). Why not only vertical: a depth estimate from
// two views only measures along the epipolar line, and flying forward with a vertical baseline
// makes those lines vertical in the middle of the image, exactly along the edges of a pole, a
// post or a fence bar straight ahead, which then never get a depth (the depth filter counts
// such updates as search_edge_parallel). A tilted axis gives every edge orientation some
// parallax; the lateral part is at most the amplitude, inside the body margin an assisted
// flight's corridor check keeps (README "Baseline axis": what it costs in look-first flight).
#include <cstdint>

#include "dfg/time.hpp"
#include "dfg_msg/control.hpp"

namespace dfg::controller {

class BaselineMotion {
 public:
  /// The velocity of one tick in the drone's frame (m/s; y left, z up).
  struct Velocity {
    double vy = 0;
    double vz = 0;
  };

  BaselineMotion(double amplitude, double speed, Nanos control_period, double axis_deg = 0.0);

  bool enabled() const { return quarter_ticks_ > 0; }
  /// Ticks of one full cycle (4 quarters); 0 when disabled.
  int cycle_ticks() const { return 4 * quarter_ticks_; }
  /// The velocity of the next tick; advances the phase by one tick.
  Velocity next();
  /// Adds the next tick's velocity to a command (next() on it).
  void add_next_to(msg::VelocityCommand& cmd) {
    const Velocity v = next();
    cmd.vy += v.vy;
    cmd.vz += v.vz;
  }
  /// Starts a new cycle (phase 0).
  void restart() { phase_ = 0; }
  /// True when the phase is at the start of a cycle (the altitude is back where it began).
  bool at_cycle_start() const { return phase_ == 0; }
  double speed() const { return speed_; }

 private:
  double speed_;
  double axis_y_;  // the axis' unit vector in the y-z plane
  double axis_z_;
  int quarter_ticks_;
  int phase_ = 0;
};

}  // namespace dfg::controller
