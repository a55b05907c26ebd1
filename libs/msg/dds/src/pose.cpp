// dfg.msg.Pose <-> dfg::msg::Pose (schemas/dfg_pose.idl)
#include <cstdio>

#include "nested.hpp"

namespace dfg::dds::codec {

void pose_to_c(const msg::Pose& m, dfg_msg_Pose& c) {
  put_header(m, c.header);
  put(m.T, c.T);
  c.has_covariance = m.has_covariance;
  for (int i = 0; i < 36; ++i) c.covariance[i] = m.covariance[i];
  c.frame_id = cstr(m.frame_id);
}

void pose_from_c(const dfg_msg_Pose& c, msg::Pose& m) {
  get_header(c.header, m);
  m.T = get(c.T, "pose");
  m.has_covariance = c.has_covariance;
  if (c.has_covariance)
    for (double v : c.covariance) not_nan(v, "pose covariance");
  for (int i = 0; i < 36; ++i) m.covariance[i] = c.covariance[i];
  m.frame_id = str(c.frame_id, "pose frame_id");
}

namespace {

class PoseCodec final : public TypedCodec<msg::Pose, dfg_msg_Pose> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Pose& m, dfg_msg_Pose& c, Arena&) const override { pose_to_c(m, c); }
  void from_c(const dfg_msg_Pose& c, msg::Pose& m) const override { pose_from_c(c, m); }
  std::string text(const msg::Pose& m) const override {
    char buf[200];
    std::snprintf(
        buf, sizeof buf,
        "  t (%.3f %.3f %.3f) m  R [%.3f %.3f %.3f; %.3f %.3f %.3f; %.3f %.3f %.3f] in '%s'",
        m.T.t.x, m.T.t.y, m.T.t.z, m.T.R[0], m.T.R[1], m.T.R[2], m.T.R[3], m.T.R[4], m.T.R[5],
        m.T.R[6], m.T.R[7], m.T.R[8], m.frame_id.c_str());
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(PoseCodec, dfg_msg_Pose_desc, &dfg_msg_PoseCall_desc,
              offsetof(dfg_msg_PoseCall, body));

}  // namespace dfg::dds::codec
