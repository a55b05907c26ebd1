#pragma once
// Tello SDK 2.0 text protocol: the state datagram and the rc command.
#include <map>
#include <optional>
#include <string>

#include "dfg_msg/control.hpp"

namespace dfg::tello {

/// One state datagram, "pitch:%d;roll:%d;yaw:%d;vgx:%d;vgy:%d;vgz:%d;templ:%d;temph:%d;tof:%d;
/// h:%d;bat:%d;baro:%f;time:%d;agx:%f;agy:%f;agz:%f;\r\n", as the drone reports it.
struct TelloState {
  double pitch_deg = 0, roll_deg = 0, yaw_deg = 0;
  double vgx = 0, vgy = 0, vgz = 0;  ///< drone units (dm/s per the brief; see README)
  double height_cm = 0, tof_cm = 0, baro_m = 0;
  int battery = -1;   ///< percent
  double time_s = 0;  ///< motor time
};

/// Parses a datagram; std::nullopt with `error` set when a required field (pitch, roll, yaw,
/// vgx, vgy, vgz, bat) is missing, a value is no number, or an angle is outside +-180 deg.
std::optional<TelloState> parse_state(const std::string& text, std::string* error = nullptr);

struct RcLimits {
  double max_speed_xy = 1.0;    ///< m/s at stick 100
  double max_speed_z = 1.0;     ///< m/s at stick 100
  double max_yaw_rate = 1.745;  ///< rad/s at stick 100
};

struct Rc {
  int a = 0, b = 0, c = 0,
      d = 0;  ///< left/right (+right), forward/back (+forward), up/down (+up), yaw (+clockwise)
  std::string text() const;  ///< "rc a b c d"
};

/// Maps a command in Q (x front, y left, z up, yaw positive left) to stick values -100..100.
Rc to_rc(const msg::VelocityCommand& c, const RcLimits& lim);

}  // namespace dfg::tello
