// dfg.msg.Scalar <-> dfg::msg::Scalar (schemas/dfg_scalar.idl)
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_msg/scalar.hpp"
#include "dfg_scalar.h"

namespace dfg::dds::codec {

std::string stamp_text(const Message& m) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "stamp %.6f s  seq %llu", to_seconds(m.stamp),
                static_cast<unsigned long long>(m.seq));
  return buf;
}

namespace {

class ScalarCodec final : public TypedCodec<msg::Scalar, dfg_msg_Scalar> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Scalar& m, dfg_msg_Scalar& c, Arena&) const override {
    put_header(m, c.header);
    c.value = m.value;
  }
  void from_c(const dfg_msg_Scalar& c, msg::Scalar& m) const override {
    get_header(c.header, m);
    m.value = c.value;  // any double, NaN included: a Scalar is a generic probe
  }
  std::string text(const msg::Scalar& m) const override {
    char buf[64];
    std::snprintf(buf, sizeof buf, "  value %.17g", m.value);
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(ScalarCodec, dfg_msg_Scalar_desc, &dfg_msg_ScalarCall_desc,
              offsetof(dfg_msg_ScalarCall, body));

}  // namespace dfg::dds::codec
