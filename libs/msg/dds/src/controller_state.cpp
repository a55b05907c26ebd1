// dfg.msg.ControllerState <-> dfg::msg::ControllerState (schemas/dfg_control.idl)
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_control.h"
#include "dfg_msg/control.hpp"

namespace dfg::dds::codec {
namespace {

class ControllerStateCodec final
    : public TypedCodec<msg::ControllerState, dfg_msg_ControllerState> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::ControllerState& m, dfg_msg_ControllerState& c, Arena&) const override {
    put_header(m, c.header);
    c.level = static_cast<std::uint8_t>(m.level);
    c.state = cstr(m.state);
    c.reason = cstr(m.reason);
    c.hit_rate = m.hit_rate;
  }
  void from_c(const dfg_msg_ControllerState& c, msg::ControllerState& m) const override {
    get_header(c.header, m);
    m.level =
        static_cast<msg::ControllerState::Level>(enum_in(c.level, 2, "controller state level"));
    m.state = str(c.state, "controller state");
    m.reason = str(c.reason, "controller reason");
    not_nan(c.hit_rate, "controller hit rate");
    m.hit_rate = c.hit_rate;
  }
  std::string text(const msg::ControllerState& m) const override {
    static const char* kLevel[] = {"info", "warning", "ALERT"};
    return stamp_text(m) + "  " + kLevel[static_cast<int>(m.level) % 3] + " " + m.state + ": " +
           m.reason + "  (hit rate " + std::to_string(m.hit_rate) + ")";
  }
};

}  // namespace

DFG_DDS_CODEC(ControllerStateCodec, dfg_msg_ControllerState_desc, &dfg_msg_ControllerStateCall_desc,
              offsetof(dfg_msg_ControllerStateCall, body));

}  // namespace dfg::dds::codec
