// Codecs: every message type round trip (through the C type, and through DDS serialization on
// a local participant), empty and large sequences, bad samples rejected with a reason, the
// ROS 2 mirror types' names and serialized layout against the ROS 2 message definitions, and
// the generated Cyclone configuration.
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

#include "dfg/dds/codec.hpp"
#include "dfg/dds/endpoint.hpp"
#include "dfg/dds/participant.hpp"
#include "dfg/dds/settings.hpp"
#include "dfg_control.h"
#include "dfg_image.h"
#include "dfg_pose.h"
#include "dfg_scalar.h"
#include "dfg_vision.h"
#include "messages.hpp"
#include "ros2_sensor_msgs.h"

using namespace dfg;
using namespace dfg::testmsg;

namespace {

/// A private domain for this test binary (ctest may run other DDS tests at the same time).
dds::HostSettings local_settings() {
  dds::HostSettings s = dds::parse_host_settings("test", Value());
  s.domain = 201;
  return s;
}

template <class T>
std::shared_ptr<const T> c_round_trip(const T& m) {
  const dds::Codec* c = dds::find_codec(T::kTypeName);
  if (!c) return nullptr;
  dds::Arena arena;
  void* sample = arena.alloc(c->descriptor()->m_size);
  c->encode(m, sample, arena);
  return std::static_pointer_cast<const T>(c->decode(sample));
}

/// Writes `m` with a Publisher and takes it with a Subscriber of one participant: the sample
/// goes through CDR serialization and deserialization.
template <class T>
std::shared_ptr<const T> dds_round_trip(dds::Participant& p, const T& m, const std::string& topic) {
  const dds::Codec* c = dds::find_codec(T::kTypeName);
  std::mutex mu;
  std::condition_variable cv;
  MessagePtr got;
  dds::Stats stats;
  dds::Subscriber sub(
      p, topic, *c, {},
      [&](MessagePtr x) {
        std::lock_guard<std::mutex> lock(mu);
        got = std::move(x);
        cv.notify_all();
      },
      &stats);
  dds::Publisher pub(p, topic, *c, {}, &stats);
  EXPECT_TRUE(pub.publish(m));
  std::unique_lock<std::mutex> lock(mu);
  cv.wait_for(lock, std::chrono::seconds(5), [&] { return got != nullptr; });
  EXPECT_TRUE(stats.snapshot().empty());
  return std::static_pointer_cast<const T>(got);
}

struct RoundTripAll {
  dds::Participant* p;
  int* types;
  template <class T, class Make>
  void operator()(const char* name, Make make) {
    ++*types;
    const dds::Codec* c = dds::find_codec(T::kTypeName);
    ASSERT_NE(c, nullptr) << "no codec for " << T::kTypeName;
    EXPECT_EQ(c->type_name(), T::kTypeName);
    ASSERT_NE(c->call_descriptor(), nullptr) << name;
    for (std::uint64_t i : {3u, 4u, 5u}) {  // empty, small, large sequences
      T m = make(i, true);
      auto back = c_round_trip(m);
      ASSERT_TRUE(back) << name;
      EXPECT_EQ(diff(m, *back), "") << name << " sample " << i << " through the C type";
      if (p) {
        auto wire = dds_round_trip(*p, m, std::string("test/codec/") + name);
        ASSERT_TRUE(wire) << name << " sample " << i << " did not come back through DDS";
        EXPECT_EQ(diff(m, *wire), "") << name << " sample " << i << " through DDS";
      }
    }
  }
};

}  // namespace

TEST(Codec, EveryMessageTypeRoundTripsThroughItsCType) {
  int types = 0;
  for_each_type(RoundTripAll{nullptr, &types});
  EXPECT_EQ(types, 17);
}

TEST(Codec, EveryMessageTypeRoundTripsThroughDdsSerialization) {
  dds::Participant p(local_settings(), "dfg:test:codec");
  int types = 0;
  for_each_type(RoundTripAll{&p, &types});
}

TEST(Codec, TheMessageStructsAreTheSizeTheCodecsWereWrittenFor) {
  // A field added to a message header must be added to its IDL (schemas/) and codec too; these
  // sizes fail first when that was forgotten.
  EXPECT_EQ(sizeof(msg::Scalar), 24u);
  EXPECT_EQ(sizeof(msg::Image), 168u);
  EXPECT_EQ(sizeof(msg::Imu), 216u);
  EXPECT_EQ(sizeof(msg::Pose), 440u);
  EXPECT_EQ(sizeof(msg::KeyImage), 632u);
  EXPECT_EQ(sizeof(msg::Features), 112u);
  EXPECT_EQ(sizeof(msg::Matches), 72u);
  EXPECT_EQ(sizeof(msg::RelativePose), 1384u);
  EXPECT_EQ(sizeof(msg::PointCloud), 144u);
  EXPECT_EQ(sizeof(msg::Mesh), 88u);
  EXPECT_EQ(sizeof(msg::MapQuery), 88u);
  EXPECT_EQ(sizeof(msg::MapQueryResult), 248u);
  EXPECT_EQ(sizeof(msg::VelocityCommand), 56u);
  EXPECT_EQ(sizeof(msg::ControllerState), 96u);
  EXPECT_EQ(sizeof(msg::Trigger), 48u);
  EXPECT_EQ(sizeof(msg::GroundTruthState), 120u);
  EXPECT_EQ(sizeof(msg::OccupancyMap), 152u);
}

TEST(Codec, RegistryFindsByDfgAndWireTypeName) {
  const dds::Codec* c = dds::find_codec("dfg.msg.Image");
  ASSERT_NE(c, nullptr);
  EXPECT_STREQ(c->descriptor()->m_typename, "dfg::msg::Image");
  EXPECT_EQ(dds::find_codec_by_wire_type("dfg::msg::Image"), c);
  EXPECT_EQ(dds::find_codec("dfg.msg.NoSuchType"), nullptr);
  EXPECT_EQ(dds::find_ros2_codec("dfg.msg.Scalar"), nullptr);
  EXPECT_EQ(dds::all_codecs().size(), 17u + 5u);
}

// ---------------------------------------------------------------------------------------------
// Bad samples

namespace {

template <class C>
std::string decode_reason(const char* type, const C& sample) {
  try {
    dds::find_codec(type)->decode(&sample);
  } catch (const dds::DecodeError& e) {
    return e.reason();
  }
  return "accepted";
}

}  // namespace

TEST(Codec, BadImagesAreRejectedWithAReason) {
  std::vector<std::uint8_t> px(100 * 10);
  dfg_msg_Image c{};
  c.width = 100;
  c.height = 20;  // 20 rows of 100 bytes do not fit in 1000 bytes
  c.step = 100;
  c.data = {static_cast<std::uint32_t>(px.size()), static_cast<std::uint32_t>(px.size()), px.data(),
            false};
  EXPECT_EQ(decode_reason("dfg.msg.Image", c), "inconsistent");
  c.height = 10;
  EXPECT_EQ(decode_reason("dfg.msg.Image", c), "accepted");
  c.step = 50;  // shorter than a row
  EXPECT_EQ(decode_reason("dfg.msg.Image", c), "inconsistent");
  c.step = 100;
  c.encoding = 7;
  EXPECT_EQ(decode_reason("dfg.msg.Image", c), "bad_enum");
  c.encoding = 0;
  c.width = 1 << 20;
  EXPECT_EQ(decode_reason("dfg.msg.Image", c), "oversize");
}

TEST(Codec, NaNWhereItIsNotAllowedIsRejected) {
  dfg_msg_Pose pose{};
  pose.T.R[0] = pose.T.R[4] = pose.T.R[8] = 1;
  EXPECT_EQ(decode_reason("dfg.msg.Pose", pose), "accepted");
  pose.T.t[1] = std::nan("");
  EXPECT_EQ(decode_reason("dfg.msg.Pose", pose), "nan");

  dfg_msg_VelocityCommand v{};
  v.yaw_rate = INFINITY;
  EXPECT_EQ(decode_reason("dfg.msg.VelocityCommand", v), "nan");

  dfg_msg_Point3f pts[2] = {{1, 2, 3}, {0, std::nanf(""), 0}};
  dfg_msg_PointCloud cloud{};
  cloud.points = {2, 2, pts, false};
  EXPECT_EQ(decode_reason("dfg.msg.PointCloud", cloud), "nan");
  cloud.points._length = 1;
  EXPECT_EQ(decode_reason("dfg.msg.PointCloud", cloud), "accepted");

  dfg_msg_Scalar s{};  // a Scalar may be NaN: it is a generic probe
  s.value = std::nan("");
  EXPECT_EQ(decode_reason("dfg.msg.Scalar", s), "accepted");
}

TEST(Codec, InconsistentVisionSamplesAreRejected) {
  dfg_msg_Keypoint kp[2] = {};
  float desc[3] = {};
  dfg_msg_Features f{};
  f.descriptor_size = 2;  // 2 keypoints x 2 floats = 4 values, 3 given
  f.keypoints = {2, 2, kp, false};
  f.descriptors_f32 = {3, 3, desc, false};
  EXPECT_EQ(decode_reason("dfg.msg.Features", f), "inconsistent");

  dfg_msg_Point3f v[3] = {};
  int32_t tri[3] = {0, 1, 3};  // vertex 3 of 3
  dfg_msg_Mesh mesh{};
  mesh.vertices = {3, 3, v, false};
  mesh.triangles = {3, 3, tri, false};
  EXPECT_EQ(decode_reason("dfg.msg.Mesh", mesh), "bad_index");

  dfg_msg_Match mt = {0, 5, 1.0f};
  dfg_msg_Features f2{};
  f2.keypoints = {2, 2, kp, false};
  dfg_msg_Matches m{};
  m.matches = {1, 1, &mt, false};
  m.second = {1, 1, &f2, false};
  EXPECT_EQ(decode_reason("dfg.msg.Matches", m), "bad_index");

  // per-point origins and sigmas: one per point, indices within the origins, sigmas >= 0
  dfg_msg_Point3f cp[2] = {{1, 2, 3}, {4, 5, 6}};
  dfg_msg_Vec3 co[1] = {{0, 0, 0}};
  uint32_t idx[2] = {0, 0};
  float sig[2] = {0.1f, 0.2f};
  dfg_msg_PointCloud pc{};
  pc.points = {2, 2, cp, false};
  pc.origins = {1, 1, co, false};
  pc.origin_index = {2, 2, idx, false};
  pc.range_sigmas = {2, 2, sig, false};
  EXPECT_EQ(decode_reason("dfg.msg.PointCloud", pc), "accepted");
  idx[1] = 1;  // origin 1 of 1
  EXPECT_EQ(decode_reason("dfg.msg.PointCloud", pc), "inconsistent");
  idx[1] = 0;
  pc.origin_index._length = 1;  // one index for two points
  EXPECT_EQ(decode_reason("dfg.msg.PointCloud", pc), "inconsistent");
  pc.origin_index._length = 2;
  sig[0] = -0.1f;
  EXPECT_EQ(decode_reason("dfg.msg.PointCloud", pc), "inconsistent");
  sig[0] = std::nanf("");
  EXPECT_EQ(decode_reason("dfg.msg.PointCloud", pc), "inconsistent");
  pc.range_sigmas._length = 0;  // not known: fine
  EXPECT_EQ(decode_reason("dfg.msg.PointCloud", pc), "accepted");
}

// ---------------------------------------------------------------------------------------------
// ROS 2 mirror types

namespace {

/// XCDR1 little endian, as ROS 2 (rmw_cyclonedds) puts a message on the wire, written from the
/// ROS 2 message definitions field by field (independent of the IDL files under test).
struct Cdr {
  std::vector<std::uint8_t> b;
  void align(std::size_t n) {
    while (b.size() % n) b.push_back(0);
  }
  template <class T>
  void put(T v) {
    align(sizeof(T));
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
  void str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
  void bytes(const std::vector<std::uint8_t>& v) {
    put<std::uint32_t>(static_cast<std::uint32_t>(v.size()));
    b.insert(b.end(), v.begin(), v.end());
  }
  void header(Nanos stamp, const std::string& frame) {  // std_msgs/Header
    put<std::int32_t>(static_cast<std::int32_t>(stamp / kNanosPerSecond));
    put<std::uint32_t>(static_cast<std::uint32_t>(stamp % kNanosPerSecond));
    str(frame);
  }
};

/// The serialized form (payload after the 4-byte encapsulation header) of `m` as the ROS 2
/// mirror codec of its type writes it.
template <class T>
std::vector<std::uint8_t> ros2_wire(dds::Participant& p, const T& m, const std::string& topic,
                                    std::string* type) {
  const dds::Codec* c = dds::find_ros2_codec(T::kTypeName);
  if (!c) return {};
  *type = c->descriptor()->m_typename;
  dds_entity_t t = p.topic(topic, c->descriptor());
  dds_entity_t rd = dds_create_reader(p.handle(), t, nullptr, nullptr);
  dds_entity_t wr = dds_create_writer(p.handle(), t, nullptr, nullptr);
  dds::Arena arena;
  void* sample = arena.alloc(c->descriptor()->m_size);
  c->encode(m, sample, arena);
  EXPECT_EQ(dds_write(wr, sample), DDS_RETCODE_OK);
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  int n = 0;
  for (int k = 0; k < 500 && n <= 0; ++k) {
    n = dds_takecdr(rd, &sd, 1, &info, 0);
    if (n <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::vector<std::uint8_t> out;
  if (n == 1) {
    std::vector<std::uint8_t> all(ddsi_serdata_size(sd));
    ddsi_serdata_to_ser(sd, 0, all.size(), all.data());
    ddsi_serdata_unref(sd);
    EXPECT_GE(all.size(), 4u);
    EXPECT_EQ(all[0], 0x00);  // CDR_LE: XCDR1, little endian
    EXPECT_EQ(all[1], 0x01);
    out.assign(all.begin() + 4, all.end());
  }
  dds_delete(wr);
  dds_delete(rd);
  return out;
}

/// Equal up to the final padding Cyclone may add to reach a multiple of 4.
void expect_layout(const std::vector<std::uint8_t>& got, const Cdr& want, const std::string& what) {
  ASSERT_GE(got.size(), want.b.size()) << what;
  EXPECT_LT(got.size() - want.b.size(), 4u) << what;
  EXPECT_TRUE(std::equal(want.b.begin(), want.b.end(), got.begin())) << what << ": bytes differ";
  for (std::size_t k = want.b.size(); k < got.size(); ++k)
    EXPECT_EQ(got[k], 0) << what << " padding";
}

}  // namespace

TEST(Ros2, MirrorTypesHaveTheRos2Names) {
  struct {
    const char* dfg;
    const char* ros;
  } want[] = {{"dfg.msg.Image", "sensor_msgs::msg::dds_::Image_"},
              {"dfg.msg.Imu", "sensor_msgs::msg::dds_::Imu_"},
              {"dfg.msg.Pose", "geometry_msgs::msg::dds_::PoseStamped_"},
              {"dfg.msg.VelocityCommand", "geometry_msgs::msg::dds_::Twist_"},
              {"dfg.msg.PointCloud", "sensor_msgs::msg::dds_::PointCloud2_"}};
  for (const auto& w : want) {
    const dds::Codec* c = dds::find_ros2_codec(w.dfg);
    ASSERT_NE(c, nullptr) << w.dfg;
    EXPECT_STREQ(c->descriptor()->m_typename, w.ros);
    EXPECT_TRUE(c->ros2());
    EXPECT_EQ(c->descriptor()->m_nkeys, 0u) << "ROS 2 messages have no keys";
  }
  EXPECT_EQ(dds::topic_name("source", "image", true), "rt/dfg/source/image");
  EXPECT_EQ(dds::topic_name("nav.pose", "pose"), "dfg/nav_pose/pose");
}

TEST(Ros2, ImageLayoutIsSensorMsgsImage) {
  dds::Participant p(local_settings(), "dfg:test:ros2");
  msg::Image m = make_image(4, false);  // 64x36 gray, padded rows
  m.stamp = 12 * kNanosPerSecond + 345;
  std::string type;
  auto got = ros2_wire(p, m, "rt/test/image", &type);
  Cdr w;
  w.header(m.stamp, m.frame_id);
  w.put<std::uint32_t>(36);  // height
  w.put<std::uint32_t>(64);  // width
  w.str("mono8");            // encoding
  w.put<std::uint8_t>(0);    // is_bigendian
  w.put<std::uint32_t>(72);  // step
  w.bytes(m.data);           // data
  expect_layout(got, w, type);
  // and back
  const dds::Codec* c = dds::find_ros2_codec("dfg.msg.Image");
  dds::Arena a;
  void* s = a.alloc(c->descriptor()->m_size);
  c->encode(m, s, a);
  auto back = std::static_pointer_cast<const msg::Image>(c->decode(s));
  EXPECT_EQ(back->stamp, m.stamp);
  EXPECT_EQ(back->data, m.data);
  EXPECT_EQ(back->step, m.step);
  EXPECT_EQ(back->encoding, m.encoding);
}

TEST(Ros2, ImuLayoutIsSensorMsgsImu) {
  dds::Participant p(local_settings(), "dfg:test:ros2");
  msg::Imu m;
  m.stamp = 3 * kNanosPerSecond + 7;
  m.kind = msg::Imu::Kind::kRaw;
  m.gyro = {0.1, -0.2, 0.3};
  m.accel = {0.5, 0.25, 9.81};
  std::string type;
  auto got = ros2_wire(p, m, "rt/test/imu", &type);
  Cdr w;
  w.header(m.stamp, "imu");
  for (double v : {0.0, 0.0, 0.0, 1.0}) w.put(v);  // orientation: none
  w.put(-1.0);                                     // orientation_covariance[0] = -1: not provided
  for (int k = 1; k < 9; ++k) w.put(0.0);
  for (double v : {0.1, -0.2, 0.3}) w.put(v);  // angular_velocity
  for (int k = 0; k < 9; ++k) w.put(0.0);
  for (double v : {0.5, 0.25, 9.81}) w.put(v);  // linear_acceleration
  for (int k = 0; k < 9; ++k) w.put(0.0);
  expect_layout(got, w, type);
}

TEST(Ros2, PoseLayoutIsPoseStampedAndTheQuaternionIsTheRotation) {
  dds::Participant p(local_settings(), "dfg:test:ros2");
  msg::Pose m;
  m.stamp = kNanosPerSecond / 2;
  double a = 0.7;  // about z
  m.T.R = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  m.T.t = {1, 2, 3};
  std::string type;
  auto got = ros2_wire(p, m, "rt/test/pose", &type);
  Cdr w;
  w.header(m.stamp, "world");
  for (double v : {1.0, 2.0, 3.0}) w.put(v);
  for (double v : {0.0, 0.0, std::sin(a / 2), std::cos(a / 2)}) w.put(v);
  ASSERT_EQ(got.size() >= w.b.size(), true);
  // the quaternion is computed: compare its doubles with a tolerance, the rest byte for byte
  std::size_t qoff = w.b.size() - 32;
  EXPECT_TRUE(std::equal(w.b.begin(), w.b.begin() + static_cast<long>(qoff), got.begin())) << type;
  for (int k = 0; k < 4; ++k) {
    double g, e;
    std::memcpy(&g, got.data() + qoff + 8 * k, 8);
    std::memcpy(&e, w.b.data() + qoff + 8 * k, 8);
    EXPECT_NEAR(g, e, 1e-12) << "quaternion " << k;
  }
}

TEST(Ros2, VelocityCommandLayoutIsTwist) {
  dds::Participant p(local_settings(), "dfg:test:ros2");
  msg::VelocityCommand m;
  m.vx = 0.5;
  m.vy = -0.25;
  m.vz = 0.125;
  m.yaw_rate = 0.3;
  std::string type;
  auto got = ros2_wire(p, m, "rt/test/twist", &type);
  Cdr w;
  for (double v : {0.5, -0.25, 0.125, 0.0, 0.0, 0.3}) w.put(v);
  expect_layout(got, w, type);
  m.hover = true;  // hover is zero velocity
  got = ros2_wire(p, m, "rt/test/twist", &type);
  Cdr z;
  for (int k = 0; k < 6; ++k) z.put(0.0);
  expect_layout(got, z, type + " (hover)");
}

TEST(Ros2, PointCloudLayoutIsPointCloud2OfFloatXyz) {
  dds::Participant p(local_settings(), "dfg:test:ros2");
  msg::PointCloud m;
  m.stamp = 5 * kNanosPerSecond;
  m.points = {{1, 2, 3}, {-1, 0.5f, 4}};
  std::string type;
  auto got = ros2_wire(p, m, "rt/test/cloud", &type);
  Cdr w;
  w.header(m.stamp, "world");
  w.put<std::uint32_t>(1);  // height
  w.put<std::uint32_t>(2);  // width
  w.put<std::uint32_t>(3);  // fields
  const char* names[] = {"x", "y", "z"};
  for (std::uint32_t k = 0; k < 3; ++k) {
    w.str(names[k]);
    w.put<std::uint32_t>(4 * k);  // offset
    w.put<std::uint8_t>(7);       // FLOAT32
    w.put<std::uint32_t>(1);      // count
  }
  w.put<std::uint8_t>(0);    // is_bigendian
  w.put<std::uint32_t>(12);  // point_step
  w.put<std::uint32_t>(24);  // row_step
  std::vector<std::uint8_t> data(24);
  std::memcpy(data.data(), m.points.data(), 24);
  w.bytes(data);
  w.put<std::uint8_t>(1);  // is_dense
  expect_layout(got, w, type);
  // and back
  const dds::Codec* c = dds::find_ros2_codec("dfg.msg.PointCloud");
  dds::Arena a;
  void* s = a.alloc(c->descriptor()->m_size);
  c->encode(m, s, a);
  auto back = std::static_pointer_cast<const msg::PointCloud>(c->decode(s));
  EXPECT_EQ(back->points, m.points);
  EXPECT_EQ(back->stamp, m.stamp);
}

// Found by fuzz/dds_decode_fuzzer.cpp (a timeout): a PointCloud2 of width 0 and height 2^32-1
// walked four billion empty rows. It is an empty cloud.
TEST(Ros2, FuzzAZeroWidthCloudOfHugeHeightIsEmptyAtOnce) {
  const dds::Codec* c = dds::find_ros2_codec("dfg.msg.PointCloud");
  ASSERT_NE(c, nullptr);
  msg::PointCloud m;
  dds::Arena a;
  void* s = a.alloc(c->descriptor()->m_size);
  c->encode(m, s, a);
  auto& cloud = *static_cast<sensor_msgs_msg_dds__PointCloud2_*>(s);
  cloud.width = 0;
  cloud.height = 0xFFFFFFFFu;
  cloud.row_step = 0;
  auto back = std::static_pointer_cast<const msg::PointCloud>(c->decode(s));
  EXPECT_TRUE(back->points.empty());
}

TEST(Ros2, NavdataOrientationRoundTripsThroughTheQuaternion) {
  const dds::Codec* c = dds::find_ros2_codec("dfg.msg.Imu");
  msg::Imu m;
  m.kind = msg::Imu::Kind::kNavdata;
  m.rot_x = 0.1;
  m.rot_y = -0.2;
  m.rot_z = 1.3;
  dds::Arena a;
  void* s = a.alloc(c->descriptor()->m_size);
  c->encode(m, s, a);
  auto back = std::static_pointer_cast<const msg::Imu>(c->decode(s));
  EXPECT_EQ(back->kind, msg::Imu::Kind::kNavdata);
  EXPECT_NEAR(back->rot_x, 0.1, 1e-12);
  EXPECT_NEAR(back->rot_y, -0.2, 1e-12);
  EXPECT_NEAR(back->rot_z, 1.3, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Settings

TEST(Settings, DefaultsAreLoopbackWithoutMulticast) {
  dds::HostSettings s = dds::parse_host_settings("drone", Value());
  std::string x = dds::cyclone_config(s);
  EXPECT_NE(x.find("<NetworkInterface name=\"lo\"/>"), std::string::npos) << x;
  EXPECT_NE(x.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(x.find("<Peer Address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(x.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_NE(x.find("<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"), std::string::npos);
  EXPECT_NE(x.find("<MaxMessageSize>65500B</MaxMessageSize>"), std::string::npos);
  EXPECT_NE(x.find("<FragmentSize>65000B</FragmentSize>"), std::string::npos);
  EXPECT_NE(x.find("<WhcHigh>8MB</WhcHigh>"), std::string::npos);
}

TEST(Settings, GraphValuesAreUsedAndUnknownKeysNamed) {
  Value::Map m{{"domain", 7},
               {"interface", "192.168.1.20"},
               {"peers", Value::List{"192.168.1.10", "192.168.1.20"}},
               {"max_message_size", 1472},
               {"ros2_compatible", true}};
  dds::HostSettings s = dds::parse_host_settings("ground", Value(m));
  EXPECT_EQ(s.domain, 7);
  EXPECT_TRUE(s.ros2_compatible);
  std::string x = dds::cyclone_config(s);
  EXPECT_NE(x.find("<NetworkInterface address=\"192.168.1.20\"/>"), std::string::npos) << x;
  EXPECT_NE(x.find("<Peer Address=\"192.168.1.10\"/><Peer Address=\"192.168.1.20\"/>"),
            std::string::npos);
  EXPECT_NE(x.find("<MaxMessageSize>1472B</MaxMessageSize>"), std::string::npos);
  try {
    dds::parse_host_settings("ground", Value(Value::Map{{"domian", 3}}));
    FAIL() << "an unknown key was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hosts.ground.domian: unknown setting"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(dds::parse_host_settings("g", Value(Value::Map{{"domain", 999}})),
               std::invalid_argument);
  EXPECT_THROW(dds::parse_host_settings("g", Value(Value::Map{{"peers", "x"}})),
               std::invalid_argument);
}

TEST(Settings, TheGeneratedConfigurationIsAcceptedByCyclone) {
  dds::HostSettings s = local_settings();
  s.domain = 202;
  dds::Participant p(s, "dfg:test:config");
  EXPECT_GT(p.handle(), 0);
}
