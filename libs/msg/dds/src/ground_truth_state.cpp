// dfg.msg.GroundTruthState <-> dfg::msg::GroundTruthState (schemas/dfg_control.idl)
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_control.h"
#include "dfg_msg/control.hpp"

namespace dfg::dds::codec {
namespace {

class GroundTruthStateCodec final
    : public TypedCodec<msg::GroundTruthState, dfg_msg_GroundTruthState> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::GroundTruthState& m, dfg_msg_GroundTruthState& c, Arena&) const override {
    put_header(m, c.header);
    c.collided = m.collided;
    c.obstacle = cstr(m.obstacle);
    c.nearest_distance = m.nearest_distance;
    c.nearest_obstacle = cstr(m.nearest_obstacle);
    put(m.position_world, c.position_world);
  }
  void from_c(const dfg_msg_GroundTruthState& c, msg::GroundTruthState& m) const override {
    get_header(c.header, m);
    m.collided = c.collided;
    m.obstacle = str(c.obstacle, "obstacle");
    not_nan(c.nearest_distance, "nearest distance");  // +inf: nothing in sight
    m.nearest_distance = c.nearest_distance;
    m.nearest_obstacle = str(c.nearest_obstacle, "nearest obstacle");
    finite(c.position_world, "true position");
    m.position_world = get(c.position_world);
  }
  std::string text(const msg::GroundTruthState& m) const override {
    char buf[200];
    std::snprintf(buf, sizeof buf, "  at (%.3f %.3f %.3f), nearest '%s' %.3f m%s%s",
                  m.position_world.x, m.position_world.y, m.position_world.z,
                  m.nearest_obstacle.c_str(), m.nearest_distance,
                  m.collided ? ", COLLIDED with " : "", m.collided ? m.obstacle.c_str() : "");
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(GroundTruthStateCodec, dfg_msg_GroundTruthState_desc,
              &dfg_msg_GroundTruthStateCall_desc, offsetof(dfg_msg_GroundTruthStateCall, body));

}  // namespace dfg::dds::codec
