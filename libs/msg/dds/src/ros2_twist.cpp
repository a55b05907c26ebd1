// ROS 2 mirror: dfg.msg.VelocityCommand <-> geometry_msgs/msg/Twist
// (schemas/ros2_geometry_msgs.idl). Q (x front, y left, z up) is ROS's base_link convention, so
// linear = (vx, vy, vz) and angular.z = yaw rate; hover sends zeros. Twist has no stamp, hover flag
// or action.
#include <cstdio>

#include "dfg_msg/control.hpp"
#include "ros2_util.hpp"

namespace dfg::dds::codec {
namespace {

class Ros2TwistCodec final
    : public TypedCodec<msg::VelocityCommand, geometry_msgs_msg_dds__Twist_> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::VelocityCommand& m, geometry_msgs_msg_dds__Twist_& c,
            Arena&) const override {
    if (m.hover) return;  // zeros
    c.linear = {m.vx, m.vy, m.vz};
    c.angular = {0, 0, m.yaw_rate};
  }
  void from_c(const geometry_msgs_msg_dds__Twist_& c, msg::VelocityCommand& m) const override {
    for (double v : {c.linear.x, c.linear.y, c.linear.z, c.angular.z}) finite(v, "twist");
    m.vx = c.linear.x;
    m.vy = c.linear.y;
    m.vz = c.linear.z;
    m.yaw_rate = c.angular.z;
  }
  std::string text(const msg::VelocityCommand& m) const override {
    char buf[160];
    std::snprintf(buf, sizeof buf, "geometry_msgs/Twist linear (%.3f %.3f %.3f) angular.z %.3f",
                  m.vx, m.vy, m.vz, m.yaw_rate);
    return buf;
  }
};

}  // namespace

DFG_DDS_CODEC(Ros2TwistCodec, geometry_msgs_msg_dds__Twist__desc, nullptr, 0, true);

}  // namespace dfg::dds::codec
