// dfg.msg.Imu <-> dfg::msg::Imu (schemas/dfg_imu.idl)
#include <cstdio>

#include "codec_util.hpp"
#include "dfg_imu.h"
#include "dfg_msg/imu.hpp"

namespace dfg::dds::codec {
namespace {

class ImuCodec final : public TypedCodec<msg::Imu, dfg_msg_Imu> {
 public:
  using TypedCodec::TypedCodec;
  void to_c(const msg::Imu& m, dfg_msg_Imu& c, Arena&) const override {
    put_header(m, c.header);
    c.kind = static_cast<std::uint8_t>(m.kind);
    c.rot_x = m.rot_x;
    c.rot_y = m.rot_y;
    c.rot_z = m.rot_z;
    c.v_x = m.v_x;
    c.v_y = m.v_y;
    c.v_z = m.v_z;
    put(m.gyro, c.gyro);
    put(m.accel, c.accel);
    put(m.imu_to_camera, c.imu_to_camera);
  }
  void from_c(const dfg_msg_Imu& c, msg::Imu& m) const override {
    get_header(c.header, m);
    m.kind = static_cast<msg::Imu::Kind>(enum_in(c.kind, 1, "imu kind"));
    for (double v : {c.rot_x, c.rot_y, c.rot_z, c.v_x, c.v_y, c.v_z})
      finite(v, "imu angles/velocities");
    finite(c.gyro, "imu gyro");
    finite(c.accel, "imu accel");
    m.rot_x = c.rot_x;
    m.rot_y = c.rot_y;
    m.rot_z = c.rot_z;
    m.v_x = c.v_x;
    m.v_y = c.v_y;
    m.v_z = c.v_z;
    m.gyro = get(c.gyro);
    m.accel = get(c.accel);
    m.imu_to_camera = get(c.imu_to_camera, "imu_to_camera");
  }
  std::string text(const msg::Imu& m) const override {
    char buf[200];
    if (m.kind == msg::Imu::Kind::kNavdata)
      std::snprintf(buf, sizeof buf, "  navdata rot (%.4f %.4f %.4f) rad  v (%.3f %.3f %.3f) m/s",
                    m.rot_x, m.rot_y, m.rot_z, m.v_x, m.v_y, m.v_z);
    else
      std::snprintf(buf, sizeof buf,
                    "  raw gyro (%.4f %.4f %.4f) rad/s  accel (%.3f %.3f %.3f) m/s^2", m.gyro.x,
                    m.gyro.y, m.gyro.z, m.accel.x, m.accel.y, m.accel.z);
    return stamp_text(m) + buf;
  }
};

}  // namespace

DFG_DDS_CODEC(ImuCodec, dfg_msg_Imu_desc, &dfg_msg_ImuCall_desc, offsetof(dfg_msg_ImuCall, body));

}  // namespace dfg::dds::codec
