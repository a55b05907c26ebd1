#pragma once
// AR.Drone 2.0 AT commands (UDP 5556), AR.Drone SDK 2.0 developer guide ch. 6: text lines
// "AT*NAME=<seq>,<args...>\r", several per datagram. Every command carries a sequence number;
// the drone ignores a command whose number is not above the last one it executed, and resets
// its counter to 1 when it receives number 1 or when no command came for 2 s. Floats travel as
// the decimal value of their IEEE-754 bit pattern read as a signed 32-bit integer.
#include <cstdint>
#include <string>

#include "dfg_msg/control.hpp"

namespace dfg::ar_drone2 {

/// AT*REF argument: bits 18, 20, 22, 24 and 28 always set; bit 9 take-off (clear: land);
/// bit 8 emergency (toggles the emergency state).
constexpr std::uint32_t kRefBase = 0x11540000;
constexpr std::uint32_t kRefTakeOff = 1u << 9;
constexpr std::uint32_t kRefEmergency = 1u << 8;

/// The float's bit pattern as the signed integer AT*PCMD wants (-0.8f -> -1085485875).
std::int32_t float_bits(float f);

/// Numbers AT commands strictly increasingly; restart() makes the next command number 1, which
/// resets the drone's counter too (used at start and after a link loss, when the drone may have
/// rebooted or dropped its counter). Also restarts before the 32-bit counter would wrap.
class AtSequence {
 public:
  std::uint32_t next();
  void restart() { next_ = 1; }
  std::uint32_t last() const { return next_ - 1; }

 private:
  std::uint32_t next_ = 1;
};

/// Progressive command fractions, each -1..1 of the drone's configured maximum.
struct Pcmd {
  bool progressive = false;  ///< false: hover mode (the drone holds position; values ignored)
  float roll = 0;            ///< left/right tilt, negative: left
  float pitch = 0;           ///< front/back tilt, negative: nose down, forward
  float gaz = 0;             ///< vertical speed, positive: up
  float yaw = 0;             ///< yaw rate, positive: clockwise seen from above
};

struct PcmdLimits {
  double max_speed_xy = 1.0;  ///< m/s that map to a full tilt (fraction 1)
  double max_speed_z = 1.0;   ///< m/s that map to gaz 1 (= control:control_vz_max)
  double max_yaw_rate = 1.7;  ///< rad/s that map to yaw 1 (= control:control_yaw)
};

/// Maps a command in Q (x front, y left, z up, yaw rate positive left) to AT*PCMD fractions,
/// clamped to -1..1. `hover` or an all-zero command gives hover mode.
Pcmd to_pcmd(const msg::VelocityCommand& c, const PcmdLimits& lim);

// One command line each, with the next sequence number of `seq`.
std::string at_ref(AtSequence& seq, std::uint32_t bits);
std::string at_pcmd(AtSequence& seq, const Pcmd& p);
std::string at_config(AtSequence& seq, const std::string& key, const std::string& value);
std::string at_ctrl(AtSequence& seq, int mode, int arg = 0);  ///< mode 5: ACK_CONTROL_MODE
std::string at_comwdg(AtSequence& seq);
std::string at_ftrim(AtSequence& seq);

}  // namespace dfg::ar_drone2
