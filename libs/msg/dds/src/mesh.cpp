// dfg.msg.Mesh <-> dfg::msg::Mesh (schemas/dfg_vision.idl)
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_msg/vision.hpp"
#include "dfg_vision.h"

namespace dfg::dds::codec {
namespace {

class MeshCodec final : public TypedCodec<msg::Mesh, dfg_msg_Mesh> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Mesh& m, dfg_msg_Mesh& c, Arena&) const override {
    put_header(m, c.header);
    view(c.vertices, m.vertices);
    view(c.triangles, m.triangles);
    view(c.origins, m.origins);
  }
  void from_c(const dfg_msg_Mesh& c, msg::Mesh& m) const override {
    get_header(c.header, m);
    copy_out(c.vertices, m.vertices, "vertices");
    copy_out(c.triangles, m.triangles, "triangles");
    copy_out(c.origins, m.origins, "origins");
    if (m.triangles.size() % 3)
      throw DecodeError("inconsistent", "triangle index count not a multiple of 3");
    for (auto i : m.triangles)
      if (i < 0 || static_cast<std::size_t>(i) >= m.vertices.size())
        throw DecodeError("bad_index", "triangle vertex " + std::to_string(i) + " of " +
                                           std::to_string(m.vertices.size()));
    for (const auto& p : m.vertices)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw DecodeError("nan", "a vertex is not finite");
  }
  std::string text(const msg::Mesh& m) const override {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %zu vertices, %zu triangles, %zu origins", m.vertices.size(),
                  m.triangles.size() / 3, m.origins.size());
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(MeshCodec, dfg_msg_Mesh_desc, &dfg_msg_MeshCall_desc,
              offsetof(dfg_msg_MeshCall, body));

}  // namespace dfg::dds::codec
