// ROS 2 mirror: dfg.msg.Imu <-> sensor_msgs/msg/Imu (schemas/ros2_sensor_msgs.idl).
// Raw IMU messages fill angular_velocity and linear_acceleration and mark the orientation as
// absent (orientation_covariance[0] = -1, the ROS convention). Navdata messages fill the
// orientation (the drone's angles, rotation order z, y, x as in thesis 3.2) and mark the rates
// absent; their velocities have no slot in sensor_msgs/Imu.
#include <cmath>
#include <cstdio>

#include "dfg_msg/imu.hpp"
#include "ros2_sensor_msgs.h"
#include "ros2_util.hpp"

namespace dfg::dds::codec {
namespace {

class Ros2ImuCodec final : public TypedCodec<msg::Imu, sensor_msgs_msg_dds__Imu_> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Imu& m, sensor_msgs_msg_dds__Imu_& c, Arena&) const override {
    c.header.stamp = ros_time(m.stamp);
    c.header.frame_id = const_cast<char*>("imu");
    if (m.kind == msg::Imu::Kind::kRaw) {
      c.orientation = {0, 0, 0, 1};
      c.orientation_covariance[0] = -1;
      c.angular_velocity = {m.gyro.x, m.gyro.y, m.gyro.z};
      c.linear_acceleration = {m.accel.x, m.accel.y, m.accel.z};
    } else {
      // q = qz * qy * qx (R = Rz Ry Rx)
      double cx = std::cos(m.rot_x / 2), sx = std::sin(m.rot_x / 2);
      double cy = std::cos(m.rot_y / 2), sy = std::sin(m.rot_y / 2);
      double cz = std::cos(m.rot_z / 2), sz = std::sin(m.rot_z / 2);
      c.orientation = {sx * cy * cz - cx * sy * sz, cx * sy * cz + sx * cy * sz,
                       cx * cy * sz - sx * sy * cz, cx * cy * cz + sx * sy * sz};
      c.angular_velocity_covariance[0] = -1;
      c.linear_acceleration_covariance[0] = -1;
    }
  }
  void from_c(const sensor_msgs_msg_dds__Imu_& c, msg::Imu& m) const override {
    m.stamp = from_ros_time(c.header.stamp);
    if (c.angular_velocity_covariance[0] != -1) {
      m.kind = msg::Imu::Kind::kRaw;
      m.gyro = {c.angular_velocity.x, c.angular_velocity.y, c.angular_velocity.z};
      m.accel = {c.linear_acceleration.x, c.linear_acceleration.y, c.linear_acceleration.z};
      for (double v : {m.gyro.x, m.gyro.y, m.gyro.z, m.accel.x, m.accel.y, m.accel.z})
        finite(v, "imu rates");
    } else {
      m.kind = msg::Imu::Kind::kNavdata;
      auto R = rotation_of(c.orientation);  // R = Rz Ry Rx
      m.rot_y = std::asin(std::max(-1.0, std::min(1.0, -R[6])));
      m.rot_x = std::atan2(R[7], R[8]);
      m.rot_z = std::atan2(R[3], R[0]);
    }
  }
  std::string text(const msg::Imu& m) const override {
    char buf[200];
    std::snprintf(
        buf, sizeof buf,
        "  sensor_msgs/Imu %s rot (%.4f %.4f %.4f) gyro (%.4f %.4f %.4f) accel (%.3f %.3f %.3f)",
        m.kind == msg::Imu::Kind::kRaw ? "raw" : "navdata", m.rot_x, m.rot_y, m.rot_z, m.gyro.x,
        m.gyro.y, m.gyro.z, m.accel.x, m.accel.y, m.accel.z);
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(Ros2ImuCodec, sensor_msgs_msg_dds__Imu__desc, nullptr, 0, true);

}  // namespace dfg::dds::codec
