// dfg.msg.VelocityCommand <-> dfg::msg::VelocityCommand (schemas/dfg_control.idl)
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_control.h"
#include "dfg_msg/control.hpp"

namespace dfg::dds::codec {
namespace {

class VelocityCommandCodec final
    : public TypedCodec<msg::VelocityCommand, dfg_msg_VelocityCommand> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::VelocityCommand& m, dfg_msg_VelocityCommand& c, Arena&) const override {
    put_header(m, c.header);
    c.vx = m.vx;
    c.vy = m.vy;
    c.vz = m.vz;
    c.yaw_rate = m.yaw_rate;
    c.hover = m.hover;
    c.action = static_cast<std::uint8_t>(m.action);
  }
  void from_c(const dfg_msg_VelocityCommand& c, msg::VelocityCommand& m) const override {
    get_header(c.header, m);
    for (double v : {c.vx, c.vy, c.vz, c.yaw_rate}) finite(v, "velocity command");
    m.action =
        static_cast<msg::VelocityCommand::Action>(enum_in(c.action, 3, "velocity command action"));
    m.vx = c.vx;
    m.vy = c.vy;
    m.vz = c.vz;
    m.yaw_rate = c.yaw_rate;
    m.hover = c.hover;
  }
  std::string text(const msg::VelocityCommand& m) const override {
    static const char* kAction[] = {"", ", take off", ", land", ", EMERGENCY"};
    char buf[160];
    std::snprintf(buf, sizeof buf, "  v (%.3f %.3f %.3f) m/s  yaw rate %.3f rad/s%s%s", m.vx, m.vy,
                  m.vz, m.yaw_rate, m.hover ? ", hover" : "",
                  kAction[static_cast<int>(m.action) & 3]);
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(VelocityCommandCodec, dfg_msg_VelocityCommand_desc, &dfg_msg_VelocityCommandCall_desc,
              offsetof(dfg_msg_VelocityCommandCall, body));

}  // namespace dfg::dds::codec
