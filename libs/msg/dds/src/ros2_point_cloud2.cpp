// ROS 2 mirror: dfg.msg.PointCloud <-> sensor_msgs/msg/PointCloud2 (schemas/ros2_sensor_msgs.idl).
// An unordered cloud (height 1) of FLOAT32 x, y, z at offsets 0, 4, 8, point_step 12: the bytes
// of the dfg points as they are (no copy on encode). The origins, the per-point origin indices
// and range sigmas have no slot (decoded: every point seen from no known centre, sigma unknown).
#include <cstdio>
#include <cstring>

#include "dfg_msg/vision.hpp"
#include "ros2_sensor_msgs.h"
#include "ros2_util.hpp"

namespace dfg::dds::codec {
namespace {

constexpr std::uint8_t kFloat32 = 7;  // sensor_msgs/PointField FLOAT32

class Ros2PointCloudCodec final
    : public TypedCodec<msg::PointCloud, sensor_msgs_msg_dds__PointCloud2_> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::PointCloud& m, sensor_msgs_msg_dds__PointCloud2_& c,
            Arena& arena) const override {
    c.header.stamp = ros_time(m.stamp);
    c.header.frame_id = cstr(m.frame_id);
    c.height = 1;
    c.width = static_cast<std::uint32_t>(m.points.size());
    auto* f = arena.make<sensor_msgs_msg_dds__PointField_>(3);
    static const char* kNames[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i)
      f[i] = {const_cast<char*>(kNames[i]), static_cast<std::uint32_t>(4 * i), kFloat32, 1};
    c.fields = {3, 3, f, false};
    c.is_bigendian = false;
    c.point_step = 12;
    c.row_step = 12 * c.width;
    c.data._maximum = c.data._length = 12 * c.width;
    c.data._buffer =
        m.points.empty()
            ? nullptr
            : reinterpret_cast<std::uint8_t*>(const_cast<msg::Point3f*>(m.points.data()));
    c.data._release = false;
    c.is_dense = true;
  }
  void from_c(const sensor_msgs_msg_dds__PointCloud2_& c, msg::PointCloud& m) const override {
    m.stamp = from_ros_time(c.header.stamp);
    m.frame_id = str(c.header.frame_id, "frame_id");
    int off[3] = {-1, -1, -1};
    for (std::uint32_t i = 0; i < c.fields._length; ++i) {
      const auto& f = c.fields._buffer[i];
      std::string name = str(f.name, "field name");
      for (int k = 0; k < 3; ++k)
        if (name == std::string(1, static_cast<char>('x' + k)) && f.datatype == kFloat32 &&
            f.count >= 1)
          off[k] = static_cast<int>(f.offset);
    }
    if (off[0] < 0 || off[1] < 0 || off[2] < 0)
      throw DecodeError("unsupported", "no FLOAT32 x, y, z fields");
    if (c.is_bigendian) throw DecodeError("unsupported", "big-endian cloud");
    std::uint64_t n = std::uint64_t{c.width} * c.height;
    if (n > kMaxElements) throw DecodeError("oversize", std::to_string(n) + " points");
    for (int k = 0; k < 3; ++k)
      if (static_cast<std::uint32_t>(off[k]) + 4 > c.point_step)
        throw DecodeError("inconsistent", "field beyond point_step");
    if (std::uint64_t{c.row_step} < std::uint64_t{c.width} * c.point_step ||
        std::uint64_t{c.data._length} < std::uint64_t{c.row_step} * c.height)
      throw DecodeError("inconsistent", "cloud data of " + std::to_string(c.data._length) +
                                            " bytes for " + std::to_string(n) + " points");
    m.points.resize(n);
    std::size_t i = 0;
    // n == 0 (width 0): no rows to walk, however many the height says (2^32 empty rows took
    // seconds; found by fuzz/dds_decode_fuzzer.cpp as a timeout).
    for (std::uint32_t r = 0; n > 0 && r < c.height; ++r)
      for (std::uint32_t col = 0; col < c.width; ++col, ++i) {
        const std::uint8_t* p =
            c.data._buffer + std::size_t{r} * c.row_step + std::size_t{col} * c.point_step;
        float xyz[3];
        for (int k = 0; k < 3; ++k) std::memcpy(&xyz[k], p + off[k], 4);
        m.points[i] = {xyz[0], xyz[1], xyz[2]};
      }
    if (!c.is_dense) {  // drop the invalid points a non-dense cloud may hold
      std::size_t w = 0;
      for (const auto& p : m.points)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) m.points[w++] = p;
      m.points.resize(w);
    }
    for (const auto& p : m.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw DecodeError("nan", "a point is not finite");
  }
  std::string text(const msg::PointCloud& m) const override {
    char buf[120];
    std::snprintf(buf, sizeof buf, "  sensor_msgs/PointCloud2 %zu points in '%s'", m.points.size(),
                  m.frame_id.c_str());
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(Ros2PointCloudCodec, sensor_msgs_msg_dds__PointCloud2__desc, nullptr, 0, true);

}  // namespace dfg::dds::codec
