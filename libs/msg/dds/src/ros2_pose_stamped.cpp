// ROS 2 mirror: dfg.msg.Pose <-> geometry_msgs/msg/PoseStamped (schemas/ros2_geometry_msgs.idl).
// The pose is the camera's in W as dfg has it (no frame change); the covariance has no slot.
#include <cstdio>

#include "dfg_msg/pose.hpp"
#include "ros2_util.hpp"

namespace dfg::dds::codec {
namespace {

class Ros2PoseCodec final : public TypedCodec<msg::Pose, geometry_msgs_msg_dds__PoseStamped_> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Pose& m, geometry_msgs_msg_dds__PoseStamped_& c, Arena&) const override {
    c.header.stamp = ros_time(m.stamp);
    c.header.frame_id = cstr(m.frame_id);
    c.pose.position = {m.T.t.x, m.T.t.y, m.T.t.z};
    c.pose.orientation = quaternion_of(m.T.R);
  }
  void from_c(const geometry_msgs_msg_dds__PoseStamped_& c, msg::Pose& m) const override {
    m.stamp = from_ros_time(c.header.stamp);
    m.frame_id = str(c.header.frame_id, "frame_id");
    for (double v : {c.pose.position.x, c.pose.position.y, c.pose.position.z})
      finite(v, "position");
    m.T.t = {c.pose.position.x, c.pose.position.y, c.pose.position.z};
    m.T.R = rotation_of(c.pose.orientation);
  }
  std::string text(const msg::Pose& m) const override {
    char buf[160];
    auto q = quaternion_of(m.T.R);
    std::snprintf(buf, sizeof buf,
                  "  geometry_msgs/PoseStamped p (%.3f %.3f %.3f) q (%.4f %.4f %.4f %.4f) in '%s'",
                  m.T.t.x, m.T.t.y, m.T.t.z, q.x, q.y, q.z, q.w, m.frame_id.c_str());
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(Ros2PoseCodec, geometry_msgs_msg_dds__PoseStamped__desc, nullptr, 0, true);

}  // namespace dfg::dds::codec
