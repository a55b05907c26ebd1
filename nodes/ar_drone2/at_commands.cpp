#include "at_commands.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <limits>

namespace dfg::ar_drone2 {

std::int32_t float_bits(float f) {
  std::int32_t i;
  static_assert(sizeof i == sizeof f);
  std::memcpy(&i, &f, sizeof i);
  return i;
}

std::uint32_t AtSequence::next() {
  // Far before the wrap: the drone compares unsigned numbers, so a wrap would silence it.
  if (next_ >= std::numeric_limits<std::uint32_t>::max() - 1) next_ = 1;
  return next_++;
}

namespace {
float frac(double v, double max) { return static_cast<float>(std::clamp(v / max, -1.0, 1.0)); }
}  // namespace

Pcmd to_pcmd(const msg::VelocityCommand& c, const PcmdLimits& lim) {
  Pcmd p;
  if (c.hover || (c.vx == 0 && c.vy == 0 && c.vz == 0 && c.yaw_rate == 0)) return p;
  p.progressive = true;
  p.roll = frac(-c.vy, lim.max_speed_xy);   // Q's y is left; roll is positive to the right
  p.pitch = frac(-c.vx, lim.max_speed_xy);  // nose down (negative) flies forward
  p.gaz = frac(c.vz, lim.max_speed_z);
  p.yaw = frac(-c.yaw_rate, lim.max_yaw_rate);  // Q's yaw is positive left; AT*PCMD's clockwise
  return p;
}

std::string at_ref(AtSequence& seq, std::uint32_t bits) {
  return fmt::format("AT*REF={},{}\r", seq.next(), bits);
}

std::string at_pcmd(AtSequence& seq, const Pcmd& p) {
  return fmt::format("AT*PCMD={},{},{},{},{},{}\r", seq.next(), p.progressive ? 1 : 0,
                     float_bits(p.roll), float_bits(p.pitch), float_bits(p.gaz), float_bits(p.yaw));
}

std::string at_config(AtSequence& seq, const std::string& key, const std::string& value) {
  return fmt::format("AT*CONFIG={},\"{}\",\"{}\"\r", seq.next(), key, value);
}

std::string at_ctrl(AtSequence& seq, int mode, int arg) {
  return fmt::format("AT*CTRL={},{},{}\r", seq.next(), mode, arg);
}

std::string at_comwdg(AtSequence& seq) { return fmt::format("AT*COMWDG={}\r", seq.next()); }

std::string at_ftrim(AtSequence& seq) { return fmt::format("AT*FTRIM={}\r", seq.next()); }

}  // namespace dfg::ar_drone2
