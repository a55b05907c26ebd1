#pragma once
// What one control tick decides: the velocity command for the drone and the state the
// operator is told about.
#include <string>

#include "dfg_msg/control.hpp"

namespace dfg::controller {

struct StateReport {
  std::string state;  ///< e.g. "forward", "evade_left", "hold_obstacle", "hover_failsafe"
  msg::ControllerState::Level level = msg::ControllerState::Level::kInfo;
  std::string cause;   ///< short code of why (with `state` it decides whether the state changed)
  std::string reason;  ///< human-readable
  double hit_rate = 0;
};

struct ControlOutput {
  msg::VelocityCommand cmd;  ///< stamp is set by the node
  StateReport state;
};

/// Stop and hold position: all velocities zero, hover flag set.
inline msg::VelocityCommand hover_command() {
  msg::VelocityCommand c;
  c.hover = true;
  return c;
}

inline bool same_state(const StateReport& a, const StateReport& b) {
  return a.state == b.state && a.cause == b.cause && a.level == b.level;
}

}  // namespace dfg::controller
