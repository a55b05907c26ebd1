// dfg.msg.Features <-> dfg::msg::Features (schemas/dfg_vision.idl). key_image travels inline as a
// sequence of 0 or 1 KeyImage.
#include <cstddef>
#include <cstdio>

#include "nested.hpp"

namespace dfg::dds::codec {

static_assert(sizeof(msg::Keypoint) == sizeof(dfg_msg_Keypoint) &&
                  offsetof(msg::Keypoint, octave) == offsetof(dfg_msg_Keypoint, octave),
              "Keypoint layout differs from the IDL");

void features_to_c(const msg::Features& m, dfg_msg_Features& c, Arena& arena) {
  put_header(m, c.header);
  c.descriptor_type = static_cast<std::uint8_t>(m.descriptor_type);
  c.descriptor_size = m.descriptor_size;
  view(c.keypoints, m.keypoints);
  view(c.descriptors_f32, m.descriptors_f32);
  view(c.descriptors_u8, m.descriptors_u8);
  if (m.key_image) key_image_to_c(*m.key_image, *one_of(c.key_image, arena));
}

void features_from_c(const dfg_msg_Features& c, msg::Features& m) {
  get_header(c.header, m);
  m.descriptor_type =
      static_cast<msg::Features::DescriptorType>(enum_in(c.descriptor_type, 1, "descriptor type"));
  if (c.descriptor_size < 0 || c.descriptor_size > 1 << 16)
    throw DecodeError("oversize", "descriptor size " + std::to_string(c.descriptor_size));
  m.descriptor_size = c.descriptor_size;
  copy_out(c.keypoints, m.keypoints, "keypoints");
  copy_out(c.descriptors_f32, m.descriptors_f32, "descriptors_f32", kMaxBytes / 4);
  copy_out(c.descriptors_u8, m.descriptors_u8, "descriptors_u8", kMaxBytes);
  std::size_t rows = m.descriptor_type == msg::Features::DescriptorType::kFloat32
                         ? m.descriptors_f32.size()
                         : m.descriptors_u8.size();
  if (rows != m.keypoints.size() * static_cast<std::size_t>(m.descriptor_size))
    throw DecodeError("inconsistent", std::to_string(m.keypoints.size()) +
                                          " keypoints of descriptor size " +
                                          std::to_string(m.descriptor_size) + " but " +
                                          std::to_string(rows) + " descriptor values");
  for (const auto& k : m.keypoints)
    if (!std::isfinite(k.x) || !std::isfinite(k.y))
      throw DecodeError("nan", "keypoint position is not finite");
  if (c.key_image._length > 1) throw DecodeError("inconsistent", "more than one key image");
  if (c.key_image._length == 1) {
    auto ki = std::make_shared<msg::KeyImage>();
    key_image_from_c(c.key_image._buffer[0], *ki);
    m.key_image = std::move(ki);
  }
}

namespace {

class FeaturesCodec final : public TypedCodec<msg::Features, dfg_msg_Features> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Features& m, dfg_msg_Features& c, Arena& a) const override {
    features_to_c(m, c, a);
  }
  void from_c(const dfg_msg_Features& c, msg::Features& m) const override { features_from_c(c, m); }
  std::string text(const msg::Features& m) const override {
    char buf[160];
    std::snprintf(
        buf, sizeof buf, "  %zu keypoints, %s descriptors of %d, key image %s", m.keypoints.size(),
        m.descriptor_type == msg::Features::DescriptorType::kFloat32 ? "float" : "binary",
        m.descriptor_size, m.key_image ? std::to_string(m.key_image->index).c_str() : "none");
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(FeaturesCodec, dfg_msg_Features_desc, &dfg_msg_FeaturesCall_desc,
              offsetof(dfg_msg_FeaturesCall, body));

}  // namespace dfg::dds::codec
