#include "dfg_drivers/flight_policy.hpp"

#include <cmath>

namespace dfg::drivers {

const char* FlightPolicy::counter(Outcome o) {
  switch (o) {
    case Outcome::kNone:
      return "";
    case Outcome::kTakeOff:
      return "sent_takeoff";
    case Outcome::kLand:
      return "sent_land";
    case Outcome::kEmergency:
      return "sent_emergency";
    case Outcome::kTakeOffRefusedBattery:
      return "takeoff_refused_battery";
    case Outcome::kDroppedNotConnected:
      return "dropped_not_connected";
    case Outcome::kDroppedNan:
      return "dropped_nan_command";
  }
  return "";
}

FlightPolicy::Outcome FlightPolicy::on_command(const msg::VelocityCommand& c, Nanos now,
                                               bool connected) {
  using A = msg::VelocityCommand::Action;
  if (!std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.vz) ||
      !std::isfinite(c.yaw_rate))
    return Outcome::kDroppedNan;
  Outcome o = Outcome::kNone;
  switch (c.action) {
    case A::kNone:
      break;
    case A::kTakeOff:
      o = battery_landed_ ? Outcome::kTakeOffRefusedBattery
          : !connected    ? Outcome::kDroppedNotConnected
                          : Outcome::kTakeOff;
      break;
    case A::kLand:
      o = Outcome::kLand;
      break;
    case A::kEmergency:
      o = Outcome::kEmergency;
      break;
  }
  last_cmd_ = c;
  last_cmd_time_ = now;
  have_cmd_ = true;
  stale_reported_ = false;
  return o;
}

bool FlightPolicy::became_stale(Nanos now) {
  if (fresh(now) || stale_reported_) return false;
  stale_reported_ = true;
  return true;
}

bool FlightPolicy::battery_says_land(double percent) {
  if (s_.battery_land_percent <= 0 || battery_landed_ || !(percent < s_.battery_land_percent))
    return false;
  battery_landed_ = true;
  return true;
}

}  // namespace dfg::drivers
