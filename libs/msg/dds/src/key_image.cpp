// dfg.msg.KeyImage <-> dfg::msg::KeyImage (schemas/dfg_vision.idl): the image and pose inline.
#include <cstdio>

#include "nested.hpp"

namespace dfg::dds::codec {

void key_image_to_c(const msg::KeyImage& m, dfg_msg_KeyImage& c) {
  put_header(m, c.header);
  c.index = m.index;
  image_to_c(m.image, c.image);
  pose_to_c(m.pose, c.pose);
}

void key_image_from_c(const dfg_msg_KeyImage& c, msg::KeyImage& m) {
  get_header(c.header, m);
  m.index = c.index;
  image_from_c(c.image, m.image);
  pose_from_c(c.pose, m.pose);
}

namespace {

class KeyImageCodec final : public TypedCodec<msg::KeyImage, dfg_msg_KeyImage> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::KeyImage& m, dfg_msg_KeyImage& c, Arena&) const override {
    key_image_to_c(m, c);
  }
  void from_c(const dfg_msg_KeyImage& c, msg::KeyImage& m) const override {
    key_image_from_c(c, m);
  }
  std::string text(const msg::KeyImage& m) const override {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  index %llu  image %dx%d  camera at (%.3f %.3f %.3f)",
                  static_cast<unsigned long long>(m.index), m.image.width, m.image.height,
                  m.pose.T.t.x, m.pose.T.t.y, m.pose.T.t.z);
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(KeyImageCodec, dfg_msg_KeyImage_desc, &dfg_msg_KeyImageCall_desc,
              offsetof(dfg_msg_KeyImageCall, body));

}  // namespace dfg::dds::codec
