// dfg.msg.PointCloud <-> dfg::msg::PointCloud (schemas/dfg_vision.idl). Points are not copied on
// encode.
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_msg/vision.hpp"
#include "dfg_vision.h"

namespace dfg::dds::codec {

static_assert(sizeof(msg::Point3f) == sizeof(dfg_msg_Point3f) &&
                  sizeof(msg::Vec3) == sizeof(dfg_msg_Vec3),
              "Point3f/Vec3 layout differs from the IDL");

namespace {

class PointCloudCodec final : public TypedCodec<msg::PointCloud, dfg_msg_PointCloud> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::PointCloud& m, dfg_msg_PointCloud& c, Arena&) const override {
    put_header(m, c.header);
    view(c.points, m.points);
    view(c.origins, m.origins);
    view(c.origin_index, m.origin_index);
    view(c.range_sigmas, m.range_sigmas);
    c.frame_id = cstr(m.frame_id);
  }
  void from_c(const dfg_msg_PointCloud& c, msg::PointCloud& m) const override {
    get_header(c.header, m);
    copy_out(c.points, m.points, "points");
    copy_out(c.origins, m.origins, "origins");
    for (const auto& p : m.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw DecodeError("nan", "a point is not finite");
    for (const auto& o : m.origins) {
      finite(o.x, "origin");
      finite(o.y, "origin");
      finite(o.z, "origin");
    }
    copy_out(c.origin_index, m.origin_index, "origin_index");
    copy_out(c.range_sigmas, m.range_sigmas, "range_sigmas");
    if (const char* why = m.inconsistency()) throw DecodeError("inconsistent", why);
    m.frame_id = str(c.frame_id, "cloud frame_id");
  }
  std::string text(const msg::PointCloud& m) const override {
    char buf[200];
    std::snprintf(buf, sizeof buf, "  %zu points from %zu origins%s%s in '%s'", m.points.size(),
                  m.origins.size(), m.origin_index.empty() ? "" : " (one per point)",
                  m.range_sigmas.empty() ? "" : " with range sigmas", m.frame_id.c_str());
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(PointCloudCodec, dfg_msg_PointCloud_desc, &dfg_msg_PointCloudCall_desc,
              offsetof(dfg_msg_PointCloudCall, body));

}  // namespace dfg::dds::codec
