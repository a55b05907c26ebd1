// ROS 2 mirror: dfg.msg.Image <-> sensor_msgs/msg/Image (schemas/ros2_sensor_msgs.idl).
// Encodings gray8 / bgr8 / depth32f are "mono8" / "bgr8" / "32FC1". The camera model has no slot
// in sensor_msgs/Image (it is sensor_msgs/CameraInfo): decoded images have an empty model.
#include <cstdio>
#include <cstring>

#include "dfg_msg/image.hpp"
#include "ros2_sensor_msgs.h"
#include "ros2_util.hpp"

namespace dfg::dds::codec {
namespace {

const char* kEncodings[] = {"mono8", "bgr8", "32FC1"};

class Ros2ImageCodec final : public TypedCodec<msg::Image, sensor_msgs_msg_dds__Image_> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Image& m, sensor_msgs_msg_dds__Image_& c, Arena&) const override {
    c.header.stamp = ros_time(m.stamp);
    c.header.frame_id = cstr(m.frame_id);
    c.height = static_cast<std::uint32_t>(std::max(m.height, 0));
    c.width = static_cast<std::uint32_t>(std::max(m.width, 0));
    c.encoding = const_cast<char*>(kEncodings[static_cast<int>(m.encoding) % 3]);
    c.is_bigendian = 0;
    c.step = static_cast<std::uint32_t>(std::max(m.step, 0));
    view(c.data, m.data);
  }
  void from_c(const sensor_msgs_msg_dds__Image_& c, msg::Image& m) const override {
    m.stamp = from_ros_time(c.header.stamp);
    std::string enc = str(c.encoding, "encoding");
    if (enc == "mono8" || enc == "8UC1")
      m.encoding = msg::Image::Encoding::kGray8;
    else if (enc == "bgr8" || enc == "8UC3")
      m.encoding = msg::Image::Encoding::kBgr8;
    else if (enc == "32FC1")
      m.encoding = msg::Image::Encoding::kDepth32F;
    else
      throw DecodeError("unsupported", "image encoding '" + enc + "'");
    if (c.width > kMaxImageSide || c.height > kMaxImageSide || c.step > (1u << 20))
      throw DecodeError("oversize",
                        "image " + std::to_string(c.width) + "x" + std::to_string(c.height));
    m.width = static_cast<std::int32_t>(c.width);
    m.height = static_cast<std::int32_t>(c.height);
    m.step = static_cast<std::int32_t>(c.step);
    if (!(m.width == 0 && m.height == 0 && c.data._length == 0)) {
      if (!m.width || !m.height || m.step < m.width * msg::Image::channels(m.encoding) ||
          std::uint64_t{c.data._length} < std::uint64_t{c.step} * c.height)
        throw DecodeError("inconsistent", "image " + std::to_string(c.width) + "x" +
                                              std::to_string(c.height) + " step " +
                                              std::to_string(c.step) + " with " +
                                              std::to_string(c.data._length) + " bytes");
    }
    if (c.is_bigendian && m.encoding == msg::Image::Encoding::kDepth32F)
      throw DecodeError("unsupported", "big-endian float image");
    m.frame_id = str(c.header.frame_id, "frame_id");
    copy_out(c.data, m.data, "image data", kMaxBytes);
  }
  std::string text(const msg::Image& m) const override {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  sensor_msgs/Image %dx%d %s step %d, %zu bytes, frame '%s'",
                  m.width, m.height, kEncodings[static_cast<int>(m.encoding) % 3], m.step,
                  m.data.size(), m.frame_id.c_str());
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(Ros2ImageCodec, sensor_msgs_msg_dds__Image__desc, nullptr, 0, true);

}  // namespace dfg::dds::codec
