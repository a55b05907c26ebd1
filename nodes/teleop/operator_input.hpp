#pragma once
// The operator's input model, independent of the node: key presses (terminal) and joystick
// events (Linux joystick API) become one velocity command in Q (x front, y left, z up).
#include <cstdint>
#include <optional>

#include "dfg/time.hpp"

namespace dfg::teleop {

struct Limits {
  double max_speed_xy = 0.5;   ///< m/s
  double max_speed_z = 0.5;    ///< m/s
  double max_yaw_rate = 0.78;  ///< rad/s
};

enum class Action : std::uint8_t { kNone, kTakeOff, kLand, kEmergency, kReset };

/// What the operator wants right now.
struct Demand {
  double vx = 0, vy = 0, vz = 0, yaw_rate = 0;
  bool hover = false;
};

/// Keyboard model. A terminal sends no release events, only a key's auto-repeat while it is
/// held: a motion key is "held" from its press until no repeat came for `hold_timeout`.
/// w/s forward/back, a/d left/right, r/f up/down, q/e yaw left/right, space hover (releases
/// everything), t take-off, l land, x emergency, c reset. Upper case works as lower case;
/// escape sequences (arrow keys) are ignored whole.
class KeyModel {
 public:
  KeyModel(Limits lim, Nanos hold_timeout) : lim_(lim), timeout_(hold_timeout) {}
  /// Feeds one byte read at time t; returns an action key's action (kNone otherwise).
  /// Returns std::nullopt for a byte that is no key of the map.
  std::optional<Action> key(char c, Nanos t);
  Demand demand(Nanos now) const;

 private:
  struct Axis {
    int dir = 0;  ///< -1, 0, +1
    Nanos seen = 0;
  };
  Limits lim_;
  Nanos timeout_;
  Axis x_, y_, z_, yaw_;
  bool hover_ = false;
  int esc_ = 0;  ///< 0: none, 1: after ESC, 2: inside a CSI/SS3 sequence
};

/// Joystick model over struct js_event values (<linux/joystick.h>): axes keep their last value
/// (the device reports changes only), with a dead zone rescaled to the full range.
struct JoystickMap {
  int axis_vx = 1, axis_vy = 0, axis_vz = 3, axis_yaw = 2;  ///< stick axes; up/left are negative
  int button_takeoff = 0, button_land = 1, button_emergency = 2, button_reset = 3, button_hover = 4;
  double dead_zone = 0.1;  ///< share of the half range
};

class JoystickModel {
 public:
  JoystickModel(Limits lim, JoystickMap map) : lim_(lim), map_(map) {}
  /// Feeds one event (type with JS_EVENT_INIT masked off); returns a pressed button's action.
  Action event(std::uint8_t type, std::uint8_t number, std::int16_t value);
  Demand demand() const;
  /// Centres every axis (device lost).
  void release();
  /// Dead zone applied to a raw axis value, result in [-1, 1].
  static double shape(std::int16_t raw, double dead_zone);

 private:
  Limits lim_;
  JoystickMap map_;
  double axes_[32] = {};
  bool hover_ = false;
};

}  // namespace dfg::teleop
