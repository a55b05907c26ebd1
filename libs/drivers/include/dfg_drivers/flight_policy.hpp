#pragma once
// The take-off / land / hover rules every real-drone node applies the same way, whatever its
// protocol: a velocity command is used only while it is fresh (older than `cmd_timeout` the
// drone hovers, and that is reported once per stale stretch); a command with NaN or inf is
// dropped; a battery below `battery_land_percent` lands the drone once and refuses every later
// take-off; a take-off without a link to the drone is dropped. Pure logic with no clock or I/O
// of its own (the node passes `now` and whether it is connected), so it is tested without a
// drone and the nodes keep only their protocol.
#include <cstdint>

#include "dfg/time.hpp"
#include "dfg_msg/control.hpp"

namespace dfg::drivers {

class FlightPolicy {
 public:
  struct Settings {
    Nanos cmd_timeout = 0;         ///< a command older than this is stale: hover
    int battery_land_percent = 0;  ///< land below this battery level (0: never)
  };

  /// What became of a command's action; counter() names it as the nodes count it.
  enum class Outcome : std::uint8_t {
    kNone,                   ///< no action (a velocity command only)
    kTakeOff,                ///< take off
    kLand,                   ///< land
    kEmergency,              ///< cut the motors
    kTakeOffRefusedBattery,  ///< a take-off after a battery landing
    kDroppedNotConnected,    ///< a take-off without a link to the drone
    kDroppedNan,             ///< a command with NaN or inf: ignored whole
  };
  static const char* counter(Outcome o);

  explicit FlightPolicy(Settings s) : s_(s) {}

  /// A new command at `now`. Every command but a NaN one becomes the current command (its
  /// velocities are flown while fresh), whatever became of its action.
  Outcome on_command(const msg::VelocityCommand& c, Nanos now, bool connected);

  /// Whether the current command is fresh at `now` (false before the first).
  bool fresh(Nanos now) const { return have_cmd_ && now - last_cmd_time_ <= s_.cmd_timeout; }
  /// True once when the command has gone stale at `now` (report "hovering" then); false again
  /// until a new command came and went stale.
  bool became_stale(Nanos now);
  const msg::VelocityCommand& command() const { return last_cmd_; }

  /// A battery reading: true once, at the first reading below the threshold (land now).
  bool battery_says_land(double percent);
  bool battery_landed() const { return battery_landed_; }
  int battery_land_percent() const { return s_.battery_land_percent; }

 private:
  Settings s_;
  msg::VelocityCommand last_cmd_;
  Nanos last_cmd_time_ = 0;
  bool have_cmd_ = false;
  bool stale_reported_ = true;  // nothing to report before the first command
  bool battery_landed_ = false;
};

}  // namespace dfg::drivers
