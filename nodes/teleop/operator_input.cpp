#include "operator_input.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace dfg::teleop {

std::optional<Action> KeyModel::key(char c, Nanos t) {
  // escape sequences (arrow and function keys: ESC [ ... final, ESC O x) are skipped whole
  if (esc_ == 1) {
    esc_ = (c == '[' || c == 'O') ? 2 : 0;
    return std::nullopt;
  }
  if (esc_ == 2) {
    if (c >= 0x40 && c <= 0x7e) esc_ = 0;
    return std::nullopt;
  }
  if (c == 0x1b) {
    esc_ = 1;
    return std::nullopt;
  }
  if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  auto set = [&](Axis& a, int dir) {
    a.dir = dir;
    a.seen = t;
    hover_ = false;
    return Action::kNone;
  };
  switch (c) {
    case 'w':
      return set(x_, +1);
    case 's':
      return set(x_, -1);
    case 'a':
      return set(y_, +1);
    case 'd':
      return set(y_, -1);
    case 'r':
      return set(z_, +1);
    case 'f':
      return set(z_, -1);
    case 'q':
      return set(yaw_, +1);
    case 'e':
      return set(yaw_, -1);
    case ' ':
      x_ = y_ = z_ = yaw_ = Axis{};
      hover_ = true;
      return Action::kNone;
    case 't':
      return Action::kTakeOff;
    case 'l':
      return Action::kLand;
    case 'x':
      x_ = y_ = z_ = yaw_ = Axis{};
      return Action::kEmergency;
    case 'c':
      return Action::kReset;
    default:
      return std::nullopt;
  }
}

Demand KeyModel::demand(Nanos now) const {
  auto held = [&](const Axis& a) -> double {
    return (a.dir != 0 && now - a.seen <= timeout_) ? a.dir : 0.0;
  };
  Demand d;
  d.vx = held(x_) * lim_.max_speed_xy;
  d.vy = held(y_) * lim_.max_speed_xy;
  d.vz = held(z_) * lim_.max_speed_z;
  d.yaw_rate = held(yaw_) * lim_.max_yaw_rate;
  d.hover = hover_ && d.vx == 0 && d.vy == 0 && d.vz == 0 && d.yaw_rate == 0;
  return d;
}

double JoystickModel::shape(std::int16_t raw, double dead_zone) {
  const double n = std::clamp(raw / 32767.0, -1.0, 1.0);
  const double m = std::abs(n);
  if (m <= dead_zone) return 0.0;
  return std::copysign((m - dead_zone) / (1.0 - dead_zone), n);
}

Action JoystickModel::event(std::uint8_t type, std::uint8_t number, std::int16_t value) {
  constexpr std::uint8_t kButton = 0x01, kAxis = 0x02;
  if (type == kAxis) {
    if (number < 32) axes_[number] = shape(value, map_.dead_zone);
    if (number == map_.axis_vx || number == map_.axis_vy || number == map_.axis_vz ||
        number == map_.axis_yaw)
      if (axes_[number] != 0) hover_ = false;
    return Action::kNone;
  }
  if (type != kButton || value == 0) return Action::kNone;  // presses only
  const int b = number;
  if (b == map_.button_takeoff) return Action::kTakeOff;
  if (b == map_.button_land) return Action::kLand;
  if (b == map_.button_emergency) return Action::kEmergency;
  if (b == map_.button_reset) return Action::kReset;
  if (b == map_.button_hover) hover_ = true;
  return Action::kNone;
}

Demand JoystickModel::demand() const {
  auto axis = [&](int i) { return (i >= 0 && i < 32) ? axes_[i] : 0.0; };
  Demand d;
  // stick forward/left give negative values; Q is x front, y left, z up, yaw positive left
  d.vx = -axis(map_.axis_vx) * lim_.max_speed_xy;
  d.vy = -axis(map_.axis_vy) * lim_.max_speed_xy;
  d.vz = -axis(map_.axis_vz) * lim_.max_speed_z;
  d.yaw_rate = -axis(map_.axis_yaw) * lim_.max_yaw_rate;
  d.vx += 0.0;  // turn -0 into +0
  d.vy += 0.0;
  d.vz += 0.0;
  d.yaw_rate += 0.0;
  d.hover = hover_ && d.vx == 0 && d.vy == 0 && d.vz == 0 && d.yaw_rate == 0;
  return d;
}

void JoystickModel::release() { std::fill(std::begin(axes_), std::end(axes_), 0.0); }

}  // namespace dfg::teleop
