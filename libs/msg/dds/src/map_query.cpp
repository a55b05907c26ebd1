// dfg.msg.MapQuery <-> dfg::msg::MapQuery (schemas/dfg_control.idl)
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_control.h"
#include "dfg_msg/control.hpp"

namespace dfg::dds::codec {
namespace {

class MapQueryCodec final : public TypedCodec<msg::MapQuery, dfg_msg_MapQuery> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::MapQuery& m, dfg_msg_MapQuery& c, Arena&) const override {
    put_header(m, c.header);
    c.alpha = m.alpha;
    c.beta = m.beta;
    c.d_crit = m.d_crit;
    c.width = m.width;
    c.height = m.height;
    c.unknown_is_unsafe = m.unknown_is_unsafe;
    c.mode = static_cast<std::uint8_t>(m.mode);
    c.radius = m.radius;
    c.unknown_from = m.unknown_from;
    c.min_cells = m.min_cells;
  }
  void from_c(const dfg_msg_MapQuery& c, msg::MapQuery& m) const override {
    get_header(c.header, m);
    for (double v : {c.alpha, c.beta, c.d_crit, c.width, c.height, c.radius, c.unknown_from})
      finite(v, "map query");
    if (c.mode > 1) throw DecodeError("bad_enum", "map query mode " + std::to_string(c.mode));
    if (c.min_cells < 1)
      throw DecodeError("inconsistent", "map query min_cells " + std::to_string(c.min_cells));
    m.alpha = c.alpha;
    m.beta = c.beta;
    m.d_crit = c.d_crit;
    m.width = c.width;
    m.height = c.height;
    m.unknown_is_unsafe = c.unknown_is_unsafe;
    m.mode = static_cast<msg::MapQuery::Mode>(c.mode);
    m.radius = c.radius;
    m.unknown_from = c.unknown_from;
    m.min_cells = c.min_cells;
  }
  std::string text(const msg::MapQuery& m) const override {
    char buf[160];
    if (m.mode == msg::MapQuery::Mode::kCorridor)
      std::snprintf(buf, sizeof buf,
                    "  alpha %.3f beta %.3f rad, d_crit %.2f m, corridor r %.2f m%s", m.alpha,
                    m.beta, m.d_crit, m.radius, m.unknown_is_unsafe ? ", unknown unsafe" : "");
    else
      std::snprintf(buf, sizeof buf, "  alpha %.3f beta %.3f rad, d_crit %.2f m, %.2fx%.2f m%s",
                    m.alpha, m.beta, m.d_crit, m.width, m.height,
                    m.unknown_is_unsafe ? ", unknown unsafe" : "");
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(MapQueryCodec, dfg_msg_MapQuery_desc, &dfg_msg_MapQueryCall_desc,
              offsetof(dfg_msg_MapQueryCall, body));

}  // namespace dfg::dds::codec
