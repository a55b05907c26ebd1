// Writes an MCAP file with two messages of each of several types, as `dfg record` writes them
// (schemas from schemas/*.idl, CDR from the DDS codecs), and a JSON file with the values, for
// a reader no one here wrote (interop_test.js) to compare with.
//   record_sample_writer OUT.mcap OUT.json [zstd|none]
#include <cstdio>
#include <map>
#include <string>

#include "dfg/record/cdr.hpp"
#include "dfg/record/mcap.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/scalar.hpp"
#include "dfg_msg/vision.hpp"

using namespace dfg;

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  record::McapWriterOptions o;
  o.compression = argc > 3 && std::string(argv[3]) == "none" ? "" : "zstd";
  o.chunk_size = 4096;  // several chunks
  record::McapWriter w(argv[1], o);
  std::map<std::string, std::uint16_t> schemas;
  std::string json = "{\n";
  std::vector<std::uint8_t> buf;
  auto add = [&](const std::string& topic, const Message& m, std::string_view type,
                 const std::string& fields, std::int64_t log_time) {
    const dds::Codec* c = dds::find_codec(type);
    if (!c) {
      std::fprintf(stderr, "no codec for %s\n", std::string(type).c_str());
      std::exit(1);
    }
    const std::string wire = c->descriptor()->m_typename;
    if (!schemas.count(wire)) schemas[wire] = w.add_schema(wire, "omgidl", record::idl_schema(*c));
    static std::map<std::string, std::uint16_t> channels;
    if (!channels.count(topic)) {
      channels[topic] =
          w.add_channel(schemas[wire], topic, "cdr", {{"dfg_type", std::string(type)}});
      json += std::string(json.size() > 2 ? ",\n" : "") + "\"" + topic + "\": {\"schema\": \"" +
              wire + "\", \"messages\": [";
    } else {
      json += ", ";
    }
    json += "{\"stamp\": " + std::to_string(m.stamp) + ", \"seq\": " + std::to_string(m.seq) +
            fields + "}";
    buf.clear();
    record::to_cdr(*c, m, buf);
    w.write(channels[topic], static_cast<std::uint32_t>(m.seq), log_time, m.stamp, buf.data(),
            buf.size());
  };
  auto close_topic = [&] { json += "]}"; };
  for (int k = 1; k <= 2; ++k) {
    msg::Scalar s;
    s.stamp = k * 1'000'000'000LL;
    s.seq = k;
    s.value = 2.5 * k;
    add("src/scalar", s, msg::Scalar::kTypeName, ", \"value\": " + std::to_string(s.value),
        s.stamp);
  }
  close_topic();
  for (int k = 1; k <= 2; ++k) {
    msg::Image im;
    im.stamp = k * 1'000'000'000LL + 1;
    im.seq = k;
    im.frame_id = "cam";
    im.width = 64;
    im.height = 36;
    im.step = 64 * 3;
    im.encoding = msg::Image::Encoding::kBgr8;
    im.data.resize(static_cast<std::size_t>(im.step) * im.height);
    long sum = 0;
    for (std::size_t i = 0; i < im.data.size(); ++i)
      sum += im.data[i] = static_cast<std::uint8_t>((i * 7 + k) % 251);
    im.camera.width = 64;
    im.camera.height = 36;
    im.camera.fx = 500.5;
    im.camera.k1 = -0.125;
    add("src/image", im, msg::Image::kTypeName,
        ", \"width\": 64, \"height\": 36, \"step\": 192, \"encoding\": 1, \"frame_id\": \"cam\", "
        "\"data_size\": " +
            std::to_string(im.data.size()) + ", \"data_sum\": " + std::to_string(sum) +
            ", \"fx\": 500.5, \"k1\": -0.125",
        im.stamp);
  }
  close_topic();
  for (int k = 1; k <= 2; ++k) {
    msg::Pose p;
    p.stamp = k * 1'000'000'000LL + 2;
    p.seq = k;
    p.T.R = {0, -1, 0, 1, 0, 0, 0, 0, 1};
    p.T.t = {1.5 * k, -2.0, 3.25};
    p.has_covariance = true;
    p.covariance[0] = 0.5;
    p.covariance[35] = 0.75;
    add("src/pose", p, msg::Pose::kTypeName,
        ", \"R\": [0,-1,0,1,0,0,0,0,1], \"t\": [" + std::to_string(1.5 * k) +
            ", -2.0, 3.25], \"has_covariance\": true, \"cov0\": 0.5, \"cov35\": 0.75, "
            "\"frame_id\": \"world\"",
        p.stamp);
  }
  close_topic();
  for (int k = 1; k <= 2; ++k) {
    msg::VelocityCommand v;
    v.stamp = k * 1'000'000'000LL + 3;
    v.seq = k;
    v.vx = 0.5 * k;
    v.vy = -0.25;
    v.vz = 0.125;
    v.yaw_rate = -0.0625;
    v.hover = k == 2;
    v.action = msg::VelocityCommand::Action::kLand;
    add("src/cmd", v, msg::VelocityCommand::kTypeName,
        ", \"vx\": " + std::to_string(v.vx) +
            ", \"vy\": -0.25, \"vz\": 0.125, \"yaw_rate\": -0.0625, \"hover\": " +
            (v.hover ? "true" : "false") + ", \"action\": 2",
        v.stamp);
  }
  close_topic();
  for (int k = 1; k <= 2; ++k) {
    msg::PointCloud pc;
    pc.stamp = k * 1'000'000'000LL + 4;
    pc.seq = k;
    pc.points = {{1.0f, 2.0f, 3.0f}, {-1.5f, 0.25f, 8.0f * k}, {0.0f, 0.0f, 1.0f}};
    pc.origins = {{0.5, 0.5, -0.5}, {0.0, 1.0, 0.0}};
    pc.origin_index = {0, 1, static_cast<std::uint32_t>(k - 1)};
    pc.range_sigmas = {0.25f, 0.5f, 0.125f * static_cast<float>(k)};
    add("src/cloud", pc, msg::PointCloud::kTypeName,
        ", \"points\": [[1,2,3],[-1.5,0.25," + std::to_string(8 * k) +
            "],[0,0,1]], \"origins\": [[0.5,0.5,-0.5],[0,1,0]], \"origin_index\": [0,1," +
            std::to_string(k - 1) + "], \"range_sigmas\": [0.25,0.5," + std::to_string(0.125 * k) +
            "]",
        pc.stamp);
  }
  close_topic();
  for (int k = 1; k <= 2; ++k) {
    msg::Imu u;
    u.stamp = k * 1'000'000'000LL + 5;
    u.seq = k;
    u.kind = msg::Imu::Kind::kRaw;
    u.gyro = {0.01, -0.02, 0.03 * k};
    u.accel = {0.0, 0.0, 9.81};
    add("src/imu", u, msg::Imu::kTypeName,
        ", \"gyro\": [0.01, -0.02, " + std::to_string(0.03 * k) + "], \"accel\": [0, 0, 9.81]",
        u.stamp);
  }
  close_topic();
  json += "\n}\n";
  w.close();
  std::FILE* f = std::fopen(argv[2], "w");
  if (!f) return 1;
  std::fputs(json.c_str(), f);
  std::fclose(f);
  return 0;
}
