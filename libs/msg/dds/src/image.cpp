// dfg.msg.Image <-> dfg::msg::Image (schemas/dfg_image.idl). The pixels are not copied on encode.
#include <cstdio>

#include "nested.hpp"

namespace dfg::dds::codec {

void image_to_c(const msg::Image& m, dfg_msg_Image& c) {
  put_header(m, c.header);
  c.frame_id = cstr(m.frame_id);
  c.width = m.width;
  c.height = m.height;
  c.step = m.step;
  c.encoding = static_cast<std::uint8_t>(m.encoding);
  view(c.data, m.data);
  const msg::CameraModel& k = m.camera;
  c.camera = {k.width, k.height, k.fx, k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2, k.k3};
}

void image_from_c(const dfg_msg_Image& c, msg::Image& m) {
  get_header(c.header, m);
  if (c.width < 0 || c.height < 0 || c.step < 0 || c.width > kMaxImageSide ||
      c.height > kMaxImageSide)
    throw DecodeError("oversize", "image " + std::to_string(c.width) + "x" +
                                      std::to_string(c.height) + " step " + std::to_string(c.step));
  auto enc = static_cast<msg::Image::Encoding>(enum_in(c.encoding, 2, "image encoding"));
  // An empty image (0x0, no data) may travel; anything else must be as large as it says.
  bool empty = c.width == 0 && c.height == 0 && c.data._length == 0;
  if (!empty) {
    std::int64_t row = std::int64_t{c.width} * msg::Image::channels(enc);
    if (c.width == 0 || c.height == 0 || c.step < row ||
        std::int64_t{c.data._length} < std::int64_t{c.step} * c.height)
      throw DecodeError("inconsistent", "image " + std::to_string(c.width) + "x" +
                                            std::to_string(c.height) + " step " +
                                            std::to_string(c.step) + " with " +
                                            std::to_string(c.data._length) + " bytes");
  }
  m.frame_id = str(c.frame_id, "image frame_id");
  m.width = c.width;
  m.height = c.height;
  m.step = c.step;
  m.encoding = enc;
  copy_out(c.data, m.data, "image data", kMaxBytes);
  const dfg_msg_CameraModel& k = c.camera;
  m.camera = {k.width, k.height, k.fx, k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2, k.k3};
}

namespace {

class ImageCodec final : public TypedCodec<msg::Image, dfg_msg_Image> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Image& m, dfg_msg_Image& c, Arena&) const override { image_to_c(m, c); }
  void from_c(const dfg_msg_Image& c, msg::Image& m) const override { image_from_c(c, m); }
  std::string text(const msg::Image& m) const override {
    static const char* kEnc[] = {"gray8", "bgr8", "depth32f"};
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %dx%d %s step %d, %zu bytes, frame '%s', fx %.1f", m.width,
                  m.height, kEnc[static_cast<int>(m.encoding) % 3], m.step, m.data.size(),
                  m.frame_id.c_str(), m.camera.fx);
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(ImageCodec, dfg_msg_Image_desc, &dfg_msg_ImageCall_desc,
              offsetof(dfg_msg_ImageCall, body));

}  // namespace dfg::dds::codec
