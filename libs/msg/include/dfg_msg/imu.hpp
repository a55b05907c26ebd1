#pragma once
#include <array>
#include <cstdint>
#include <string_view>

#include "dfg/message.hpp"
#include "dfg_msg/geometry.hpp"

namespace dfg::msg {

/// An IMU message of one of two kinds.
///
/// kNavdata, the thesis' kind (AR.Drone navdata, thesis 3.2): orientation angles rot_x/y/z (rad,
/// the drone's own attitude filter) and velocities v_x/y/z (m/s) in the quad-rotor frame Q
/// (x front, y left, z up).
///
/// kRaw: angular rate (rad/s) and specific force (m/s^2) in the IMU frame, with the
/// IMU-to-camera extrinsic (X_cam = imu_to_camera.R * X_imu + imu_to_camera.t).
struct Imu : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.Imu";
  enum class Kind : std::uint8_t { kNavdata = 0, kRaw = 1 };
  Kind kind = Kind::kNavdata;
  // kNavdata
  double rot_x = 0, rot_y = 0, rot_z = 0;
  double v_x = 0, v_y = 0, v_z = 0;
  // kRaw
  Vec3 gyro;
  Vec3 accel;
  Transform imu_to_camera;
};

}  // namespace dfg::msg
