#pragma once
// AR.Drone 2.0 navdata (UDP 5554), as laid out in the AR.Drone SDK 2.0 developer guide (ch. 7):
// a 16-byte header (magic 0x55667788, drone state bit mask, sequence number, vision flag), then
// options, each a 16-bit tag, a 16-bit size (including the 4 bytes of tag and size) and its data;
// the last option is the checksum (tag 0xFFFF, size 8, the 32-bit sum of every byte before it).
// Everything is little-endian. The demo option (tag 0, 148 bytes) carries what the thesis' IMU
// messages carry (3.2): attitude angles and velocities, plus battery and altitude.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace dfg::ar_drone2 {

constexpr std::uint32_t kNavdataMagic = 0x55667788;
constexpr std::uint16_t kDemoTag = 0;
constexpr std::uint16_t kChecksumTag = 0xFFFF;
constexpr std::size_t kHeaderSize = 16;
constexpr std::size_t kDemoSize = 148;  ///< navdata_demo_t as the drone sends it
/// Bytes of the demo option this parser reads (tag .. num_frames); the rest is deprecated.
constexpr std::size_t kDemoMinSize = 44;

/// Bits of the drone state word (def_ardrone_state_mask_t in the SDK) that the node uses.
namespace state_bit {
constexpr std::uint32_t kFlying = 1u << 0;
constexpr std::uint32_t kVideo = 1u << 1;
constexpr std::uint32_t kCommandAck = 1u << 6;  ///< a configuration command was received
constexpr std::uint32_t kNavdataDemo = 1u << 10;
constexpr std::uint32_t kNavdataBootstrap = 1u << 11;  ///< no options: waiting for navdata_demo
constexpr std::uint32_t kVbatLow = 1u << 15;
constexpr std::uint32_t kComWatchdog = 1u << 30;  ///< the drone's AT watchdog: send AT*COMWDG
constexpr std::uint32_t kEmergency = 1u << 31;
}  // namespace state_bit

/// The demo option's fields (navdata_demo_t), in the drone's own units and axes (x front,
/// y right, z down; theta pitch positive nose up, phi roll positive right side down, psi yaw
/// positive clockwise seen from above).
struct NavdataDemo {
  std::uint32_t ctrl_state = 0;  ///< flight state in the upper 16 bits (CTRL_STATES)
  std::uint32_t battery_percent = 0;
  float theta_mdeg = 0, phi_mdeg = 0, psi_mdeg = 0;  ///< milli-degrees
  std::int32_t altitude = 0;     ///< the SDK says cm; AR.Drone 2.0 firmware sends mm (README)
  float vx = 0, vy = 0, vz = 0;  ///< mm/s
  std::uint32_t num_frames = 0;
};

struct Navdata {
  std::uint32_t state = 0;
  std::uint32_t sequence = 0;
  std::uint32_t vision_defined = 0;
  std::optional<NavdataDemo> demo;  ///< absent in bootstrap mode (header and checksum only)
  int options = 0;                  ///< options seen before the checksum
};

/// Parses one datagram. std::nullopt with `error` set when it is shorter than the header, the
/// magic is wrong, an option's size is below 4 or runs past the end (truncated), the checksum
/// option is missing, has the wrong size or does not match, the demo option is too short, a demo
/// angle/velocity is not finite, or its battery is above 100%. Unknown options are skipped.
std::optional<Navdata> parse_navdata(const std::uint8_t* data, std::size_t size,
                                     std::string* error = nullptr);

/// The checksum the drone computes: the sum of the bytes as unsigned 32-bit.
std::uint32_t navdata_checksum(const std::uint8_t* data, std::size_t size);

}  // namespace dfg::ar_drone2
