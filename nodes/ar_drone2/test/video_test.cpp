// The video path end to end: simulator frames (drone_source through its plugin) encoded to H.264
// by the ffmpeg command-line tool (a real encoder, libx264), cut into access units, framed with
// PaVE headers as the AR.Drone 2.0 sends them, served on a loopback TCP port with garbage in
// between, received, depacketized and decoded by the node; compared frame by frame (PSNR).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "ar_drone2.hpp"
#include "dfg/plugin.hpp"
#include "dfg/testing.hpp"
#include "dfg_drivers/camera_calibration.hpp"
#include "dfg_msg/image.hpp"
#include "fake_drone.hpp"
#include "pave.hpp"

using dfg::from_seconds;
using dfg::msg::Image;
using dfg::msg::VelocityCommand;
using dfg::testing::NodeRunner;
using namespace dfg::ar_drone2;
namespace fs = std::filesystem;
namespace fake = dfg::ar_drone2::testing;

namespace {

bool have_ffmpeg_x264(std::string& why) {
  if (std::system("ffmpeg -hide_banner -loglevel error -version > /dev/null 2>&1") != 0) {
    why = "the ffmpeg command-line tool is not installed (Debian: apt-get install ffmpeg)";
    return false;
  }
  if (std::system("ffmpeg -hide_banner -encoders 2>/dev/null | grep -q libx264") != 0) {
    why = "this ffmpeg has no libx264 encoder";
    return false;
  }
  return true;
}

struct TempDir {
  fs::path p;
  TempDir() {
    char t[] = "/tmp/dfg_ar_drone2_XXXXXX";
    p = mkdtemp(t);
  }
  ~TempDir() { fs::remove_all(p); }
};

cv::Mat to_mat(const Image& im) {
  const int type = im.encoding == Image::Encoding::kBgr8 ? CV_8UC3 : CV_8UC1;
  return cv::Mat(im.height, im.width, type, const_cast<std::uint8_t*>(im.data.data()), im.step)
      .clone();
}

/// Cuts an Annex-B stream into access units: a new one starts at an AUD, SPS, or SEI, or at a
/// slice whose first_mb_in_slice is 0 (its first bit after the NAL header is 1), once the
/// current unit already holds a slice.
std::vector<std::vector<std::uint8_t>> access_units(const std::vector<std::uint8_t>& s) {
  std::vector<std::size_t> starts;  // positions of start codes (00 00 01 or 00 00 00 01)
  for (std::size_t i = 0; i + 3 < s.size(); ++i)
    if (s[i] == 0 && s[i + 1] == 0 && s[i + 2] == 1) {
      starts.push_back(i > 0 && s[i - 1] == 0 ? i - 1 : i);
      i += 2;
    }
  std::vector<std::vector<std::uint8_t>> aus;
  std::vector<std::uint8_t> cur;
  bool has_slice = false;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const std::size_t b = starts[k], e = k + 1 < starts.size() ? starts[k + 1] : s.size();
    const std::size_t h = s[b + 2] == 1 ? b + 3 : b + 4;
    const int type = s[h] & 0x1f;
    const bool slice = type == 1 || type == 5;
    const bool first_mb0 = slice && h + 1 < s.size() && (s[h + 1] & 0x80);
    if (has_slice && (type == 9 || type == 7 || type == 6 || (slice && first_mb0))) {
      aus.push_back(std::move(cur));
      cur.clear();
      has_slice = false;
    }
    cur.insert(cur.end(), s.begin() + b, s.begin() + e);
    has_slice = has_slice || slice;
  }
  if (!cur.empty()) aus.push_back(std::move(cur));
  return aus;
}

}  // namespace

TEST(ArDrone2Video, SimulatorFramesThroughFfmpegPaveAndTheDecoder) {
  std::string why;
  if (!have_ffmpeg_x264(why)) GTEST_SKIP() << why;
  const std::string plugin = dfg::testing::plugin_file("drone_source");
  if (plugin.empty())
    GTEST_SKIP() << "drone_source plugin not built (the simulator makes the frames)";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(plugin));

  // 1. 30 simulator frames, 640x360 at 10 fps, the drone turning left so that frames differ
  constexpr int kFrames = 30;
  auto sim = NodeRunner::create(catalog, "drone_source",
                                {{"fps", 10.0}, {"width", 640}, {"height", 360}, {"seed", 3}});
  sim.start();
  for (int i = 0; i < kFrames * 10 && sim.outputs<Image>("image").size() < kFrames; ++i) {
    VelocityCommand c;
    c.stamp = sim.now();
    c.yaw_rate = 2.0;
    sim.push("cmd", c);
    sim.advance_to(sim.now() + from_seconds(0.01));
  }
  auto imgs = sim.outputs<Image>("image");
  ASSERT_GE(imgs.size(), std::size_t(kFrames));
  std::vector<cv::Mat> originals;
  for (int i = 0; i < kFrames; ++i) originals.push_back(to_mat(*imgs[i]));
  ASSERT_EQ(originals[0].type(), CV_8UC3);

  // 2. encode with ffmpeg: baseline profile, no B-frames, a key frame every 10 (as the drone)
  TempDir dir;
  {
    std::ofstream raw(dir.p / "in.bgr", std::ios::binary);
    for (auto& m : originals) raw.write(reinterpret_cast<const char*>(m.data), m.total() * 3);
  }
  const std::string cmd =
      "ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt bgr24 -s 640x360 -r 10 -i " +
      (dir.p / "in.bgr").string() +
      " -c:v libx264 -profile:v baseline -pix_fmt yuv420p -g 10 -bf 0 -qp 18 "
      "-f h264 " +
      (dir.p / "out.h264").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(dir.p / "out.h264", std::ios::binary);
  std::vector<std::uint8_t> h264((std::istreambuf_iterator<char>(in)), {});
  auto aus = access_units(h264);
  ASSERT_EQ(aus.size(), std::size_t(kFrames));

  // 3. PaVE-framed on TCP, 64-byte headers, 640x368 encoded / 640x360 shown as the drone says;
  //    garbage after frames 4 and 17 (a resync each)
  std::vector<std::uint8_t> stream;
  std::vector<std::size_t> starts;  // where each frame (and the garbage after it) begins
  for (int i = 0; i < kFrames; ++i) {
    starts.push_back(stream.size());
    PaveHeader h;
    h.version = 3;
    h.codec = kPaveCodecH264;
    h.payload_size = static_cast<std::uint32_t>(aus[i].size());
    h.encoded_width = 640;
    h.encoded_height = 368;
    h.display_width = 640;
    h.display_height = 360;
    h.frame_number = static_cast<std::uint32_t>(i);
    h.timestamp_ms = static_cast<std::uint32_t>(5000 + 100 * i);  // the drone's clock, 10 fps
    h.frame_type = i % 10 == 0 ? 1 : 3;
    auto b = pave_header(h);
    stream.insert(stream.end(), b.begin(), b.end());
    stream.insert(stream.end(), aus[i].begin(), aus[i].end());
    if (i == 4 || i == 17)
      for (int k = 0; k < 777; ++k) stream.push_back(std::uint8_t((k * 31) ^ 0x5a));
  }

  // 4. the node, with a calibration file and no navdata peer
  dfg::drivers::CameraCalibration cal;
  cal.width = 640;
  cal.height = 360;
  cal.K = cv::Matx33d(565, 0, 319.5, 0, 565, 179.5, 0, 0, 1);
  cal.distortion = {-0.25, 0.06, 0.0005, -0.0003, 0};
  cal.reprojection_error = 0.2;
  dfg::drivers::write_camera_calibration((dir.p / "cal.yaml").string(), cal);
  fake::VideoServer server;
  auto r = NodeRunner::of<ArDrone2>({{"drone_ip", "127.0.0.1"},
                                     {"bind_ip", "127.0.0.1"},
                                     {"navdata_port", 9},
                                     {"at_port", 9},
                                     {"video_port", server.port()},
                                     {"encoding", "bgr"},
                                     {"calibration", (dir.p / "cal.yaml").string()},
                                     {"record_video", (dir.p / "rec.h264").string()}});
  r.start();
  ASSERT_TRUE(server.accept_client());
  starts.push_back(stream.size());
  // frames 0..19 as the drone sends them, one per 100 ms, in TCP segments of 1460 bytes; then a
  // stall of the link: frames 20..29 (sent during it) arrive together in one read
  const dfg::Nanos t0 = r.now();
  for (int i = 0; i < 20; ++i) {
    for (std::size_t at = starts[i]; at < starts[i + 1]; at += 1460)
      server.send({stream.begin() + at, stream.begin() + std::min(starts[i + 1], at + 1460)});
    fake::settle();
    r.advance_to(t0 + from_seconds(0.1 * (i + 1)));
  }
  r.advance_to(t0 + from_seconds(3.0 - 0.005));
  server.send({stream.begin() + starts[20], stream.end()});
  fake::settle();
  fake::settle();
  for (int i = 0; i < 100 && r.outputs<Image>("image").size() < kFrames - 1; ++i) {
    fake::settle();
    r.advance_to(r.now() + from_seconds(0.005));
  }
  r.stop();  // flushes the decoder: the last frame too
  auto out = r.outputs<Image>("image");
  ASSERT_EQ(out.size(), std::size_t(kFrames));
  EXPECT_EQ(r.counter("video_frames"), kFrames);
  EXPECT_EQ(r.counter("video_skipped_bytes"), 2 * 777);
  EXPECT_EQ(r.counter("video_resyncs"), 2);
  EXPECT_EQ(r.counter("video_decode_errors"), 0);
  EXPECT_EQ(r.counter("dropped_video_stamp"), 0);
  double min_psnr = 1e9, max_shifted = 0;
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(out[i]->width, 640);
    ASSERT_EQ(out[i]->height, 360);
    ASSERT_EQ(out[i]->encoding, Image::Encoding::kBgr8);
    EXPECT_DOUBLE_EQ(out[i]->camera.fx, 565.0);
    EXPECT_DOUBLE_EQ(out[i]->camera.k1, -0.25);
    EXPECT_GT(out[i]->stamp, 0);
    if (i > 0) {
      EXPECT_GT(out[i]->stamp, out[i - 1]->stamp);  // spread by the PaVE timestamps
    }
    const cv::Mat m = to_mat(*out[i]);
    min_psnr = std::min(min_psnr, cv::PSNR(m, originals[i]));
    if (i + 1 < kFrames) max_shifted = std::max(max_shifted, cv::PSNR(m, originals[i + 1]));
  }
  // the ten frames of one read: stamped back from the read's time by their PaVE timestamps
  for (int i = 21; i < kFrames; ++i)
    EXPECT_EQ(out[i]->stamp - out[i - 1]->stamp, from_seconds(0.1)) << "frame " << i;
  std::printf("PSNR decoded vs original: min %.2f dB; vs the next original: max %.2f dB\n",
              min_psnr, max_shifted);
  EXPECT_GT(min_psnr, 35.0);
  EXPECT_LT(max_shifted, min_psnr - 5.0);  // a frame mix-up would fail
  // a calibration of another aspect ratio (640x480) cannot describe these frames: dropped,
  // counted, and said once on the status output
  cal.height = 480;
  cal.K = cv::Matx33d(565, 0, 319.5, 0, 565, 239.5, 0, 0, 1);
  dfg::drivers::write_camera_calibration((dir.p / "cal43.yaml").string(), cal);
  fake::VideoServer server2;
  auto r2 = NodeRunner::of<ArDrone2>({{"drone_ip", "127.0.0.1"},
                                      {"bind_ip", "127.0.0.1"},
                                      {"navdata_port", 9},
                                      {"at_port", 9},
                                      {"video_port", server2.port()},
                                      {"calibration", (dir.p / "cal43.yaml").string()}});
  r2.start();
  ASSERT_TRUE(server2.accept_client());
  server2.send(stream);
  for (int i = 0; i < 20; ++i) {
    fake::settle();
    r2.advance_to(r2.now() + from_seconds(0.005));
  }
  r2.stop();
  EXPECT_TRUE(r2.outputs<Image>("image").empty());
  EXPECT_EQ(r2.counter("dropped_calibration_size"), kFrames);
  auto st = r2.outputs<dfg::msg::ControllerState>("status");
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0]->state, "calibration_mismatch");
  // the recording is the Annex-B stream without PaVE headers or garbage
  std::ifstream rec(dir.p / "rec.h264", std::ios::binary);
  std::vector<std::uint8_t> recorded((std::istreambuf_iterator<char>(rec)), {});
  EXPECT_EQ(recorded, h264);
}
