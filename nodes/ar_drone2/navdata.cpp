#include "navdata.hpp"

#include <cmath>
#include <cstring>

namespace dfg::ar_drone2 {

namespace {

// The drone is little-endian; so is every machine this runs on, but read byte by byte anyway so
// that the parser is correct on any host and never reads unaligned words.
std::uint32_t u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}
std::uint16_t u16(const std::uint8_t* p) { return std::uint16_t(p[0] | p[1] << 8); }
float f32(const std::uint8_t* p) {
  const std::uint32_t b = u32(p);
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

std::optional<Navdata> fail(std::string* error, std::string what) {
  if (error) *error = std::move(what);
  return std::nullopt;
}

}  // namespace

std::uint32_t navdata_checksum(const std::uint8_t* data, std::size_t size) {
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < size; ++i) s += data[i];
  return s;
}

std::optional<Navdata> parse_navdata(const std::uint8_t* data, std::size_t size,
                                     std::string* error) {
  if (size < kHeaderSize)
    return fail(error, "truncated: " + std::to_string(size) + " bytes, header needs 16");
  if (u32(data) != kNavdataMagic) return fail(error, "bad magic (not 0x55667788)");
  Navdata n;
  n.state = u32(data + 4);
  n.sequence = u32(data + 8);
  n.vision_defined = u32(data + 12);
  std::size_t at = kHeaderSize;
  for (;;) {
    if (at + 4 > size) return fail(error, "truncated: no checksum option");
    const std::uint16_t tag = u16(data + at);
    const std::uint16_t len = u16(data + at + 2);
    if (len < 4)
      return fail(error,
                  "option " + std::to_string(tag) + " with size " + std::to_string(len) + " (< 4)");
    if (at + len > size)
      return fail(error, "truncated: option " + std::to_string(tag) + " of " + std::to_string(len) +
                             " bytes runs past the end at " + std::to_string(size));
    const std::uint8_t* o = data + at;
    if (tag == kChecksumTag) {
      if (len != 8) return fail(error, "checksum option of size " + std::to_string(len));
      const std::uint32_t want = u32(o + 4);
      const std::uint32_t got = navdata_checksum(data, at);
      if (want != got) return fail(error, "checksum mismatch");
      return n;
    }
    if (tag == kDemoTag) {
      if (len < kDemoMinSize)
        return fail(error, "demo option of " + std::to_string(len) + " bytes (< 44)");
      NavdataDemo d;
      d.ctrl_state = u32(o + 4);
      d.battery_percent = u32(o + 8);
      d.theta_mdeg = f32(o + 12);
      d.phi_mdeg = f32(o + 16);
      d.psi_mdeg = f32(o + 20);
      d.altitude = static_cast<std::int32_t>(u32(o + 24));
      d.vx = f32(o + 28);
      d.vy = f32(o + 32);
      d.vz = f32(o + 36);
      d.num_frames = u32(o + 40);
      for (float v : {d.theta_mdeg, d.phi_mdeg, d.psi_mdeg, d.vx, d.vy, d.vz})
        if (!std::isfinite(v)) return fail(error, "demo option with a non-finite value");
      if (d.battery_percent > 100)
        return fail(error,
                    "demo option with battery " + std::to_string(d.battery_percent) + "% (> 100)");
      n.demo = d;
    }
    ++n.options;
    at += len;
  }
}

}  // namespace dfg::ar_drone2
