// dfg.msg.MapQueryResult <-> dfg::msg::MapQueryResult (schemas/dfg_control.idl)
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_control.h"
#include "dfg_msg/control.hpp"

namespace dfg::dds::codec {
namespace {

void put3(const msg::Vec3& v, double (&a)[3]) {
  a[0] = v.x;
  a[1] = v.y;
  a[2] = v.z;
}
msg::Vec3 get3(const double (&a)[3]) { return {a[0], a[1], a[2]}; }

class MapQueryResultCodec final : public TypedCodec<msg::MapQueryResult, dfg_msg_MapQueryResult> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::MapQueryResult& m, dfg_msg_MapQueryResult& c, Arena&) const override {
    put_header(m, c.header);
    c.hit_rate = m.hit_rate;
    c.median_distance = m.median_distance;
    c.unknown_rate = m.unknown_rate;
    c.rays = m.rays;
    c.hits = m.hits;
    c.unknown = m.unknown;
    c.query_stamp = m.query_stamp;
    c.map_stamp = m.map_stamp;
    c.map_age = m.map_age;
    c.map_empty = m.map_empty;
    c.cells = m.cells;
    c.occupied = m.occupied;
    c.nearest_distance = m.nearest_distance;
    c.nearest_probability = m.nearest_probability;
    c.nearest_observations = m.nearest_observations;
    c.free_distance = m.free_distance;
    c.block_distance = m.block_distance;
    const auto& v = m.volume;
    put3(v.origin, c.volume_origin);
    put3(v.direction, c.volume_direction);
    put3(v.width_axis, c.volume_width_axis);
    c.volume_length = v.length;
    c.volume_width = v.width;
    c.volume_height = v.height;
    c.volume_radius = v.radius;
    c.volume_corridor = v.corridor;
  }
  void from_c(const dfg_msg_MapQueryResult& c, msg::MapQueryResult& m) const override {
    get_header(c.header, m);
    for (double v : {c.hit_rate, c.median_distance, c.unknown_rate, c.nearest_distance,
                     c.nearest_probability, c.free_distance, c.block_distance, c.volume_length,
                     c.volume_width, c.volume_height, c.volume_radius})
      finite(v, "map query result");
    for (const double* a : {c.volume_origin, c.volume_direction, c.volume_width_axis})
      for (int k = 0; k < 3; ++k) finite(a[k], "map query result volume");
    if (c.volume_length < 0 || c.volume_width < 0 || c.volume_height < 0 || c.volume_radius < 0)
      throw DecodeError("inconsistent", "negative size of the checked volume");
    if (c.rays < 0 || c.hits < 0 || c.unknown < 0 || c.hits > c.rays)
      throw DecodeError("inconsistent",
                        std::to_string(c.hits) + " hits of " + std::to_string(c.rays) + " rays");
    if (c.cells < 0 || c.occupied < 0 || c.occupied > c.cells || c.nearest_observations < 0)
      throw DecodeError("inconsistent", std::to_string(c.occupied) + " occupied of " +
                                            std::to_string(c.cells) + " corridor cells");
    m.hit_rate = c.hit_rate;
    m.median_distance = c.median_distance;
    m.unknown_rate = c.unknown_rate;
    m.rays = c.rays;
    m.hits = c.hits;
    m.unknown = c.unknown;
    m.query_stamp = c.query_stamp;
    m.map_stamp = c.map_stamp;
    m.map_age = c.map_age;
    m.map_empty = c.map_empty;
    m.cells = c.cells;
    m.occupied = c.occupied;
    m.nearest_distance = c.nearest_distance;
    m.nearest_probability = c.nearest_probability;
    m.nearest_observations = c.nearest_observations;
    m.free_distance = c.free_distance;
    m.block_distance = c.block_distance;
    auto& v = m.volume;
    v.origin = get3(c.volume_origin);
    v.direction = get3(c.volume_direction);
    v.width_axis = get3(c.volume_width_axis);
    v.length = c.volume_length;
    v.width = c.volume_width;
    v.height = c.volume_height;
    v.radius = c.volume_radius;
    v.corridor = c.volume_corridor;
  }
  std::string text(const msg::MapQueryResult& m) const override {
    char buf[260];
    if (m.cells > 0)
      std::snprintf(buf, sizeof buf,
                    "  corridor: %d occupied of %d cells, nearest %.2f m (p %.2f, %d hits), free "
                    "to %.2f m, unknown %.3f, map age %.3f s%s",
                    m.occupied, m.cells, m.nearest_distance, m.nearest_probability,
                    m.nearest_observations, m.free_distance, m.unknown_rate, to_seconds(m.map_age),
                    m.map_empty ? ", map empty" : "");
    else
      std::snprintf(
          buf, sizeof buf,
          "  hit rate %.3f (%d of %d rays), median %.2f m, unknown %.3f, map age %.3f s%s",
          m.hit_rate, m.hits, m.rays, m.median_distance, m.unknown_rate, to_seconds(m.map_age),
          m.map_empty ? ", map empty" : "");
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(MapQueryResultCodec, dfg_msg_MapQueryResult_desc, &dfg_msg_MapQueryResultCall_desc,
              offsetof(dfg_msg_MapQueryResultCall, body));

}  // namespace dfg::dds::codec
