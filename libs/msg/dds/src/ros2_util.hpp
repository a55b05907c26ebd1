#pragma once
// Helpers of the ROS 2 mirror codecs: stamps as builtin_interfaces/Time, rotations as quaternions.
#include <array>
#include <cmath>

#include "codec_util.hpp"
#include "ros2_builtin_interfaces.h"
#include "ros2_geometry_msgs.h"

namespace dfg::dds::codec {

inline builtin_interfaces_msg_dds__Time_ ros_time(Nanos stamp) {
  Nanos sec =
      stamp >= 0 ? stamp / kNanosPerSecond : -((-stamp + kNanosPerSecond - 1) / kNanosPerSecond);
  return {static_cast<std::int32_t>(sec),
          static_cast<std::uint32_t>(stamp - sec * kNanosPerSecond)};
}
inline Nanos from_ros_time(const builtin_interfaces_msg_dds__Time_& t) {
  if (t.nanosec >= kNanosPerSecond)
    throw DecodeError("inconsistent", "nanosec " + std::to_string(t.nanosec));
  return Nanos{t.sec} * kNanosPerSecond + t.nanosec;
}

/// Unit quaternion (x y z w) of a row-major rotation matrix.
inline geometry_msgs_msg_dds__Quaternion_ quaternion_of(const std::array<double, 9>& R) {
  double tr = R[0] + R[4] + R[8];
  double x, y, z, w;
  if (tr > 0) {
    double s = std::sqrt(tr + 1.0) * 2;
    w = 0.25 * s;
    x = (R[7] - R[5]) / s;
    y = (R[2] - R[6]) / s;
    z = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    double s = std::sqrt(1.0 + R[0] - R[4] - R[8]) * 2;
    w = (R[7] - R[5]) / s;
    x = 0.25 * s;
    y = (R[1] + R[3]) / s;
    z = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    double s = std::sqrt(1.0 + R[4] - R[0] - R[8]) * 2;
    w = (R[2] - R[6]) / s;
    x = (R[1] + R[3]) / s;
    y = 0.25 * s;
    z = (R[5] + R[7]) / s;
  } else {
    double s = std::sqrt(1.0 + R[8] - R[0] - R[4]) * 2;
    w = (R[3] - R[1]) / s;
    x = (R[2] + R[6]) / s;
    y = (R[5] + R[7]) / s;
    z = 0.25 * s;
  }
  if (w < 0) {
    x = -x;
    y = -y;
    z = -z;
    w = -w;
  }
  return {x, y, z, w};
}

/// Row-major rotation matrix of a quaternion (normalized first).
inline std::array<double, 9> rotation_of(const geometry_msgs_msg_dds__Quaternion_& q) {
  double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(n)) throw DecodeError("nan", "quaternion is not finite");
  if (n < 1e-9) throw DecodeError("inconsistent", "zero quaternion");
  double x = q.x / n, y = q.y / n, z = q.z / n, w = q.w / n;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
          2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
          2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
}

}  // namespace dfg::dds::codec
