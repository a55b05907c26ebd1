// dfg.msg.Trigger <-> dfg::msg::Trigger (schemas/dfg_control.idl)
#include "codec_util.hpp"
#include "dfg_control.h"
#include "dfg_msg/control.hpp"

namespace dfg::dds::codec {
namespace {

class TriggerCodec final : public TypedCodec<msg::Trigger, dfg_msg_Trigger> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Trigger& m, dfg_msg_Trigger& c, Arena&) const override {
    put_header(m, c.header);
    c.reason = cstr(m.reason);
  }
  void from_c(const dfg_msg_Trigger& c, msg::Trigger& m) const override {
    get_header(c.header, m);
    m.reason = str(c.reason, "trigger reason");
  }
  std::string text(const msg::Trigger& m) const override {
    return stamp_text(m) + "  reason '" + m.reason + "'";
  }
};

}  // namespace

DFG_DDS_CODEC(TriggerCodec, dfg_msg_Trigger_desc, &dfg_msg_TriggerCall_desc,
              offsetof(dfg_msg_TriggerCall, body));

}  // namespace dfg::dds::codec
