// dfg.msg.OccupancyMap <-> dfg::msg::OccupancyMap (schemas/dfg_map.idl). The tree bytes are not
// copied on encode.
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_map.h"
#include "dfg_msg/map.hpp"

namespace dfg::dds::codec {
namespace {

class OccupancyMapCodec final : public TypedCodec<msg::OccupancyMap, dfg_msg_OccupancyMap> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::OccupancyMap& m, dfg_msg_OccupancyMap& c, Arena&) const override {
    put_header(m, c.header);
    c.resolution = m.resolution;
    view(c.data, m.data);
    c.occupied_cells = m.occupied_cells;
    c.free_cells = m.free_cells;
    put(m.voi_center, c.voi_center);
    put(m.voi_size, c.voi_size);
    c.clouds = m.clouds;
    c.frame_id = cstr(m.frame_id);
  }
  void from_c(const dfg_msg_OccupancyMap& c, msg::OccupancyMap& m) const override {
    get_header(c.header, m);
    finite(c.resolution, "map resolution");
    if (c.resolution <= 0)
      throw DecodeError("inconsistent", "map resolution " + std::to_string(c.resolution));
    if (c.occupied_cells < 0 || c.free_cells < 0)
      throw DecodeError("inconsistent", "negative cell count");
    finite(c.voi_center, "volume of interest");
    finite(c.voi_size, "volume of interest");
    m.resolution = c.resolution;
    copy_out(c.data, m.data, "map data", kMaxBytes);
    m.occupied_cells = c.occupied_cells;
    m.free_cells = c.free_cells;
    m.voi_center = get(c.voi_center);
    m.voi_size = get(c.voi_size);
    m.clouds = c.clouds;
    m.frame_id = str(c.frame_id, "map frame_id");
  }
  std::string text(const msg::OccupancyMap& m) const override {
    char buf[300];
    std::snprintf(
        buf, sizeof buf,
        "  %zu bytes, res %.3f m, %lld occupied / %lld free cells, %llu clouds, volume of interest "
        "%.2f x %.2f x %.2f m at (%.3f %.3f %.3f)",
        m.data.size(), m.resolution, static_cast<long long>(m.occupied_cells),
        static_cast<long long>(m.free_cells), static_cast<unsigned long long>(m.clouds),
        m.voi_size.x, m.voi_size.y, m.voi_size.z, m.voi_center.x, m.voi_center.y, m.voi_center.z);
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(OccupancyMapCodec, dfg_msg_OccupancyMap_desc, &dfg_msg_OccupancyMapCall_desc,
              offsetof(dfg_msg_OccupancyMapCall, body));

}  // namespace dfg::dds::codec
