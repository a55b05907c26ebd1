// The AR.Drone 2.0 protocol pieces alone: navdata parsing on packets laid out per the SDK 2.0
// developer guide, AT command text and numbering, the AT*CONFIG handshake, PaVE framing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "at_commands.hpp"
#include "config_session.hpp"
#include "fake_drone.hpp"
#include "navdata.hpp"
#include "pave.hpp"

using namespace dfg::ar_drone2;
using dfg::from_seconds;
namespace fake = dfg::ar_drone2::testing;

TEST(Navdata, DemoPacketAsTheSdkLaysItOut) {
  fake::Demo d;
  d.battery = 67;
  d.theta = 2500.f;  // 2.5 deg nose up
  d.phi = -1250.f;
  d.psi = 90000.f;
  d.altitude = 1234;
  d.vx = 310.f;
  d.vy = -42.f;
  d.vz = 7.f;
  d.num_frames = 99;
  const std::uint32_t state =
      state_bit::kFlying | state_bit::kNavdataDemo | state_bit::kComWatchdog;
  auto pkt = fake::navdata_packet(state, 4711, &d);
  ASSERT_EQ(pkt.size(), 16u + 148u + 8u);
  // the first bytes on the wire: 88 77 66 55 (little-endian magic)
  EXPECT_EQ(pkt[0], 0x88);
  EXPECT_EQ(pkt[3], 0x55);
  std::string err;
  auto n = parse_navdata(pkt.data(), pkt.size(), &err);
  ASSERT_TRUE(n) << err;
  EXPECT_EQ(n->state, state);
  EXPECT_EQ(n->sequence, 4711u);
  EXPECT_EQ(n->options, 1);
  ASSERT_TRUE(n->demo);
  EXPECT_EQ(n->demo->battery_percent, 67u);
  EXPECT_EQ(n->demo->ctrl_state, 0x00020000u);
  EXPECT_FLOAT_EQ(n->demo->theta_mdeg, 2500.f);
  EXPECT_FLOAT_EQ(n->demo->phi_mdeg, -1250.f);
  EXPECT_FLOAT_EQ(n->demo->psi_mdeg, 90000.f);
  EXPECT_EQ(n->demo->altitude, 1234);
  EXPECT_FLOAT_EQ(n->demo->vx, 310.f);
  EXPECT_FLOAT_EQ(n->demo->vy, -42.f);
  EXPECT_FLOAT_EQ(n->demo->vz, 7.f);
  EXPECT_EQ(n->demo->num_frames, 99u);
}

TEST(Navdata, BootstrapPacketHasNoDemo) {
  auto pkt = fake::navdata_packet(state_bit::kNavdataBootstrap, 1, nullptr);
  ASSERT_EQ(pkt.size(), 24u);
  auto n = parse_navdata(pkt.data(), pkt.size());
  ASSERT_TRUE(n);
  EXPECT_FALSE(n->demo);
  EXPECT_EQ(n->options, 0);
}

TEST(Navdata, UnknownOptionsAreSkipped) {
  // an option the parser does not know (tag 16, navdata_vision_detect, 72 bytes) before the demo
  fake::Demo d;
  d.battery = 50;
  auto demo = fake::navdata_packet(0, 2, &d);
  std::vector<std::uint8_t> pkt(demo.begin(), demo.begin() + 16);
  fake::Bytes other;
  other.u16(16);
  other.u16(72);
  for (int i = 0; i < 68; ++i) other.b.push_back(std::uint8_t(i));
  pkt.insert(pkt.end(), other.b.begin(), other.b.end());
  pkt.insert(pkt.end(), demo.begin() + 16, demo.begin() + 16 + 148);
  std::uint32_t cks = 0;
  for (auto c : pkt) cks += c;
  fake::Bytes tail;
  tail.u16(0xFFFF);
  tail.u16(8);
  tail.u32(cks);
  pkt.insert(pkt.end(), tail.b.begin(), tail.b.end());
  std::string err;
  auto n = parse_navdata(pkt.data(), pkt.size(), &err);
  ASSERT_TRUE(n) << err;
  EXPECT_EQ(n->options, 2);
  ASSERT_TRUE(n->demo);
  EXPECT_EQ(n->demo->battery_percent, 50u);
}

TEST(Navdata, BadPacketsAreRejectedWithTheReason) {
  fake::Demo d;
  const auto good = fake::navdata_packet(0, 3, &d);
  auto reason = [](std::vector<std::uint8_t> p) {
    std::string err;
    EXPECT_FALSE(parse_navdata(p.data(), p.size(), &err));
    return err;
  };
  auto bad_cks = good;
  bad_cks[40] ^= 0x01;  // a flipped bit inside the demo option
  EXPECT_EQ(reason(bad_cks), "checksum mismatch");
  auto bad_magic = good;
  bad_magic[0] = 0x89;
  EXPECT_EQ(reason(bad_magic), "bad magic (not 0x55667788)");
  EXPECT_NE(reason({good.begin(), good.begin() + 10}).find("truncated: 10 bytes"),
            std::string::npos);
  // cut inside the demo option: its size runs past the end
  EXPECT_NE(reason({good.begin(), good.begin() + 100}).find("runs past the end"),
            std::string::npos);
  // cut after the demo option: no checksum
  EXPECT_EQ(reason({good.begin(), good.begin() + 16 + 148}), "truncated: no checksum option");
  auto zero_size = good;
  zero_size[18] = 0;
  zero_size[19] = 0;  // demo size 0 would loop forever
  EXPECT_NE(reason(zero_size).find("(< 4)"), std::string::npos);
  // a short demo option (checksum right)
  auto shortdemo = fake::navdata_packet(0, 3, nullptr);
  {
    std::vector<std::uint8_t> p(shortdemo.begin(), shortdemo.begin() + 16);
    fake::Bytes o;
    o.u16(0);
    o.u16(20);
    for (int i = 0; i < 16; ++i) o.b.push_back(0);
    p.insert(p.end(), o.b.begin(), o.b.end());
    std::uint32_t cks = 0;
    for (auto c : p) cks += c;
    fake::Bytes t;
    t.u16(0xFFFF);
    t.u16(8);
    t.u32(cks);
    p.insert(p.end(), t.b.begin(), t.b.end());
    EXPECT_NE(reason(p).find("demo option of 20 bytes"), std::string::npos);
  }
  fake::Demo nan;
  nan.vx = NAN;
  EXPECT_EQ(reason(fake::navdata_packet(0, 3, &nan)), "demo option with a non-finite value");
  fake::Demo full;
  full.battery = 255;
  EXPECT_EQ(reason(fake::navdata_packet(0, 3, &full)), "demo option with battery 255% (> 100)");
}

TEST(AtCommands, FloatsTravelAsTheirBitPatterns) {
  // the SDK document's example: -0.8 is sent as -1085485875
  EXPECT_EQ(float_bits(-0.8f), -1085485875);
  EXPECT_EQ(float_bits(0.0f), 0);
  EXPECT_EQ(float_bits(1.0f), 1065353216);
  EXPECT_EQ(float_bits(0.5f), 1056964608);
}

TEST(AtCommands, TextAndStrictlyIncreasingNumbers) {
  AtSequence s;
  EXPECT_EQ(at_ref(s, kRefBase), "AT*REF=1,290717696\r");                // land
  EXPECT_EQ(at_ref(s, kRefBase | kRefTakeOff), "AT*REF=2,290718208\r");  // take-off
  EXPECT_EQ(at_ref(s, kRefBase | kRefEmergency), "AT*REF=3,290717952\r");
  Pcmd p;
  p.progressive = true;
  p.roll = -0.8f;
  p.pitch = 0.5f;
  p.gaz = 0;
  p.yaw = 1.0f;
  EXPECT_EQ(at_pcmd(s, p), "AT*PCMD=4,1,-1085485875,1056964608,0,1065353216\r");
  EXPECT_EQ(at_pcmd(s, Pcmd{}), "AT*PCMD=5,0,0,0,0,0\r");
  EXPECT_EQ(at_config(s, "general:navdata_demo", "TRUE"),
            "AT*CONFIG=6,\"general:navdata_demo\",\"TRUE\"\r");
  EXPECT_EQ(at_ctrl(s, 5, 0), "AT*CTRL=7,5,0\r");
  EXPECT_EQ(at_comwdg(s), "AT*COMWDG=8\r");
  EXPECT_EQ(at_ftrim(s), "AT*FTRIM=9\r");
  EXPECT_EQ(s.last(), 9u);
  s.restart();  // number 1 resets the drone's counter too
  EXPECT_EQ(s.next(), 1u);
  EXPECT_EQ(s.next(), 2u);
}

TEST(AtCommands, VelocityToPcmdFractionsWithLimits) {
  PcmdLimits lim{1.0, 0.5, 1.0};
  dfg::msg::VelocityCommand c;
  c.vx = 0.5;        // forward: nose down, pitch negative
  c.vy = -0.25;      // right: roll positive
  c.vz = -0.25;      // down, half of max_speed_z
  c.yaw_rate = 0.5;  // left: yaw negative (AT*PCMD's yaw is clockwise)
  Pcmd p = to_pcmd(c, lim);
  EXPECT_TRUE(p.progressive);
  EXPECT_FLOAT_EQ(p.pitch, -0.5f);
  EXPECT_FLOAT_EQ(p.roll, 0.25f);
  EXPECT_FLOAT_EQ(p.gaz, -0.5f);
  EXPECT_FLOAT_EQ(p.yaw, -0.5f);
  c.vx = -3;
  c.vy = 3;
  c.vz = 2;
  c.yaw_rate = -5;
  p = to_pcmd(c, lim);  // clamped
  EXPECT_FLOAT_EQ(p.pitch, 1.f);
  EXPECT_FLOAT_EQ(p.roll, -1.f);
  EXPECT_FLOAT_EQ(p.gaz, 1.f);
  EXPECT_FLOAT_EQ(p.yaw, 1.f);
  c.hover = true;
  EXPECT_FALSE(to_pcmd(c, lim).progressive);
  EXPECT_FALSE(to_pcmd(dfg::msg::VelocityCommand{}, lim).progressive);  // all zero: hover mode
}

TEST(ConfigSession, AckHandshakeOneKeyAtATime) {
  using dfg::Nanos;
  ConfigSession cs({{"general:navdata_demo", "TRUE"}, {"control:outdoor", "FALSE"}},
                   from_seconds(0.5));
  AtSequence s;
  const std::uint32_t ack = state_bit::kCommandAck;
  EXPECT_EQ(cs.step(s, 0, 0, -1), "");  // no navdata yet
  EXPECT_EQ(cs.step(s, 10, 0, 5), "AT*CONFIG=1,\"general:navdata_demo\",\"TRUE\"\r");
  EXPECT_EQ(cs.step(s, 20, ack, 10), "");  // arrived before the command was sent: no answer
  EXPECT_EQ(cs.step(s, 30, 0, 25), "");    // no ACK yet
  EXPECT_EQ(cs.step(s, 40, ack, 35), "AT*CTRL=2,5,0\r");                            // ACK: reset it
  EXPECT_EQ(cs.step(s, 50, ack, 45), "");                                           // still set
  EXPECT_EQ(cs.step(s, 60, 0, 55), "AT*CONFIG=3,\"control:outdoor\",\"FALSE\"\r");  // next key
  EXPECT_EQ(cs.acknowledged(), 1u);
  // no answer: resent after the retry time
  EXPECT_EQ(cs.step(s, from_seconds(0.4), 0, 100), "");
  EXPECT_EQ(cs.step(s, 60 + from_seconds(0.5), 0, 200),
            "AT*CONFIG=4,\"control:outdoor\",\"FALSE\"\r");
  EXPECT_EQ(cs.retries(), 1u);
  const Nanos t = 60 + from_seconds(0.5);
  EXPECT_EQ(cs.step(s, t + 10, ack, t + 5), "AT*CTRL=5,5,0\r");
  EXPECT_FALSE(cs.done());
  EXPECT_EQ(cs.step(s, t + 20, 0, t + 15), "");
  EXPECT_TRUE(cs.done());
  EXPECT_EQ(cs.acknowledged(), 2u);
  // a stale ACK bit (another client's) is cleared before the first key
  cs.restart();
  EXPECT_EQ(cs.step(s, t + 30, ack, t + 25), "AT*CTRL=6,5,0\r");
  EXPECT_EQ(cs.step(s, t + 40, 0, t + 35), "AT*CONFIG=7,\"general:navdata_demo\",\"TRUE\"\r");
}

namespace {
std::vector<std::uint8_t> pave_frame(std::uint32_t number, const std::vector<std::uint8_t>& payload,
                                     std::uint8_t codec = kPaveCodecH264) {
  PaveHeader h;
  h.version = 3;
  h.codec = codec;
  h.payload_size = static_cast<std::uint32_t>(payload.size());
  h.encoded_width = 640;
  h.encoded_height = 368;
  h.display_width = 640;
  h.display_height = 360;
  h.frame_number = number;
  h.timestamp_ms = number * 33;
  h.frame_type = number == 0 ? 1 : 3;
  auto b = pave_header(h);
  b.insert(b.end(), payload.begin(), payload.end());
  return b;
}
}  // namespace

TEST(Pave, FramesInAnyChunkingWithHeaderFields) {
  std::vector<std::uint8_t> stream;
  std::vector<std::vector<std::uint8_t>> payloads;
  for (std::uint32_t i = 0; i < 5; ++i) {
    std::vector<std::uint8_t> p(100 + 37 * i);
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = std::uint8_t(k * 7 + i);
    payloads.push_back(p);
    auto f = pave_frame(i, p);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  for (std::size_t chunk : {std::size_t(1), std::size_t(7), std::size_t(64), stream.size()}) {
    PaveDepacketizer d;
    std::vector<PaveFrame> got;
    for (std::size_t at = 0; at < stream.size(); at += chunk) {
      d.feed(stream.data() + at, std::min(chunk, stream.size() - at));
      PaveFrame f;
      while (d.next(f)) got.push_back(f);
    }
    ASSERT_EQ(got.size(), 5u) << "chunk " << chunk;
    for (std::uint32_t i = 0; i < 5; ++i) {
      EXPECT_EQ(got[i].payload, payloads[i]);
      EXPECT_EQ(got[i].header.frame_number, i);
      EXPECT_EQ(got[i].header.codec, kPaveCodecH264);
      EXPECT_EQ(got[i].header.header_size, 64);
      EXPECT_EQ(got[i].header.encoded_height, 368);
      EXPECT_EQ(got[i].header.display_height, 360);
    }
    EXPECT_EQ(d.skipped_bytes(), 0u);
  }
}

TEST(Pave, GarbageAndBadHeadersAreSkippedToTheNextFrame) {
  std::vector<std::uint8_t> payload(200, 0x42);
  std::vector<std::uint8_t> stream;
  auto add = [&](const std::vector<std::uint8_t>& v) {
    stream.insert(stream.end(), v.begin(), v.end());
  };
  add({1, 2, 3, 'P', 'a', 'V'});  // joined mid-stream; a partial signature
  add(pave_frame(0, payload));
  std::vector<std::uint8_t> junk(333);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = std::uint8_t(i * 13);
  add(junk);
  // a "PaVE" whose sizes are impossible (header_size 8)
  auto fake_header = pave_frame(9, payload);
  fake_header[6] = 8;
  fake_header[7] = 0;
  add({fake_header.begin(), fake_header.begin() + 64});
  add(pave_frame(1, payload));
  // header with a 100 MB payload: corrupt
  auto huge = pave_frame(10, payload);
  huge[11] = 0x06;
  add({huge.begin(), huge.begin() + 64});
  add(pave_frame(2, payload));
  PaveDepacketizer d;
  std::vector<PaveFrame> got;
  for (std::size_t at = 0; at < stream.size(); at += 50) {
    d.feed(stream.data() + at, std::min<std::size_t>(50, stream.size() - at));
    PaveFrame f;
    while (d.next(f)) got.push_back(f);
  }
  ASSERT_EQ(got.size(), 3u);
  for (std::uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(got[i].header.frame_number, i);
    EXPECT_EQ(got[i].payload, payload);
  }
  EXPECT_EQ(d.bad_headers(), 2u);
  EXPECT_EQ(d.skipped_bytes(), 6u + 333u + 64u + 64u);
  EXPECT_EQ(d.resyncs(), 3u);  // before frame 0, junk + bad header, the huge header
}
