// The tello node's video against a real encoder: simulator frames (drone_source through its
// plugin) encoded by the ffmpeg command-line tool (libx264, Annex-B), sent to the node's video
// port on loopback in 1460-byte datagrams as a Tello sends them, decoded and compared with the
// originals. Skipped with the reason when ffmpeg or the drone_source plugin is absent.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "dfg/plugin.hpp"
#include "dfg/testing.hpp"
#include "dfg_drivers/camera_calibration.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/imu.hpp"
#include "tello.hpp"

using dfg::from_seconds;
using dfg::Nanos;
using dfg::msg::ControllerState;
using dfg::msg::Image;
using dfg::testing::NodeRunner;

namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 960, kHeight = 720;  // the Tello's stream
constexpr int kFrames = 45;                 // 1.5 s at 30 fps, key frames every 15
constexpr std::size_t kDatagram = 1460;     // what a Tello sends

bool have_ffmpeg() { return std::system("ffmpeg -hide_banner -version >/dev/null 2>&1") == 0; }

cv::Mat as_mat(const Image& im) {
  return cv::Mat(im.height, im.width, im.encoding == Image::Encoding::kBgr8 ? CV_8UC3 : CV_8UC1,
                 const_cast<std::uint8_t*>(im.data.data()), static_cast<std::size_t>(im.step));
}

// Least-squares slope of a against b (pixelwise): 1 when the grey scale is preserved.
// The grey-scale gain of a against b: the slope of a regressed on b, over both blurred, since
// the encoder's loss of fine detail (the sharper the scene, the more) would pull the slope of
// the unblurred images below 1 (0.96 on the textured walls of the default scene) without any
// change of the grey scale.
double gain(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat fa, fb;
  a.convertTo(fa, CV_64F);
  b.convertTo(fb, CV_64F);
  cv::GaussianBlur(fa, fa, cv::Size(0, 0), 3.0);
  cv::GaussianBlur(fb, fb, cv::Size(0, 0), 3.0);
  const double ma = cv::mean(fa)[0], mb = cv::mean(fb)[0];
  fa -= ma;
  fb -= mb;
  return fa.dot(fb) / fb.dot(fb);
}

struct TempDir {
  fs::path path;
  TempDir() {
    char t[] = "/tmp/dfg_tello_video_XXXXXX";
    path = mkdtemp(t);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Simulator frames (BGR, kWidth x kHeight) of a flight past the pylons, with the camera model.
struct Rendered {
  std::vector<cv::Mat> frames;
  dfg::msg::CameraModel camera;
};

std::optional<Rendered> render(std::string& why) {
  const std::string plugin = dfg::testing::plugin_file("drone_source");
  if (plugin.empty()) {
    why = "drone_source plugin not built (or DFG_PLUGIN_PATH unset; ctest sets it)";
    return std::nullopt;
  }
  static dfg::Catalog catalog;  // outlives the runner (the node's code is in the plugin)
  if (catalog.find("drone_source") == nullptr && !catalog.load_plugin(plugin)) {
    why = "drone_source plugin failed to load: " + catalog.failures().back().reason;
    return std::nullopt;
  }
  auto r = NodeRunner::create(catalog, "drone_source",
                              {{"backend", "sim"},
                               {"fps", 30.0},
                               {"width", kWidth},
                               {"height", kHeight},
                               {"fx", 920.0},
                               {"fy", 920.0},
                               {"encoding", "bgr"}});
  dfg::msg::VelocityCommand c;  // forward and sideways: every frame differs from the last
  c.vx = 0.5;
  c.vy = 0.4;
  Rendered out;
  for (int k = 0; out.frames.size() < static_cast<std::size_t>(kFrames) && k < 400; ++k) {
    c.stamp = r.now();
    r.push("cmd", c);
    r.advance_to(r.now() + from_seconds(1.0 / 60));
    const auto images = r.outputs<Image>("image");
    while (out.frames.size() < images.size() &&
           out.frames.size() < static_cast<std::size_t>(kFrames)) {
      const auto& im = images[out.frames.size()];
      out.frames.push_back(as_mat(*im).clone());
      out.camera = im->camera;
    }
  }
  return out;
}

// Encodes the frames with the ffmpeg tool: libx264 at a Tello's bitrate (about 3 Mbit/s at
// 960x720, 30 fps), no B-frames, Annex-B. Returns the access units split on the encoder's own
// frame boundaries (the parser is not used for that: ffmpeg writes an AUD before each frame).
std::optional<std::vector<std::uint8_t>> ffmpeg_encode(const std::vector<cv::Mat>& frames,
                                                       const fs::path& dir, std::string& why) {
  const fs::path raw = dir / "frames.bgr", h264 = dir / "stream.h264", log = dir / "ffmpeg.log";
  {
    std::ofstream f(raw, std::ios::binary);
    for (const auto& m : frames) f.write(reinterpret_cast<const char*>(m.data), m.total() * 3);
  }
  const std::string cmd = "ffmpeg -hide_banner -nostdin -y -f rawvideo -pix_fmt bgr24 -s " +
                          std::to_string(kWidth) + "x" + std::to_string(kHeight) + " -r 30 -i " +
                          raw.string() +
                          " -c:v libx264 -preset veryfast -tune zerolatency -b:v 3M -maxrate 3M"
                          " -bufsize 1M -g 15 -bf 0 -pix_fmt yuv420p -x264-params aud=1 -f h264 " +
                          h264.string() + " >" + log.string() + " 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::ifstream l(log);
    why = "ffmpeg could not encode with libx264: " +
          std::string(std::istreambuf_iterator<char>(l), {}).substr(0, 400);
    return std::nullopt;
  }
  std::ifstream f(h264, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), {});
}

// Access units of an Annex-B stream written with aud=1: each begins at an access unit
// delimiter (00 00 00 01 09).
std::vector<std::vector<std::uint8_t>> split_at_aud(const std::vector<std::uint8_t>& s) {
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i + 4 < s.size(); ++i) {
    if (s[i] == 0 && s[i + 1] == 0 && s[i + 2] == 0 && s[i + 3] == 1 && (s[i + 4] & 0x1F) == 9)
      starts.push_back(i);
  }
  std::vector<std::vector<std::uint8_t>> aus;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const std::size_t end = k + 1 < starts.size() ? starts[k + 1] : s.size();
    aus.emplace_back(s.begin() + starts[k], s.begin() + end);
  }
  return aus;
}

int free_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  close(fd);
  return ntohs(a.sin_port);
}

// The drone's side: answers `command`, sends state and video datagrams.
class Drone {
 public:
  Drone() {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_in a = loopback(0);
    bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
  }
  ~Drone() { close(fd_); }
  int port() const { return port_; }
  // Text datagrams the node sent to the command port since the last call; replies ok to each.
  std::vector<std::string> commands() {
    std::vector<std::string> out;
    char buf[2048];
    sockaddr_in from{};
    socklen_t n = sizeof from;
    for (ssize_t k;
         (k = recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &n)) > 0;) {
      out.emplace_back(buf, static_cast<std::size_t>(k));
      if (out.back().rfind("rc ", 0) != 0)
        sendto(fd_, "ok", 2, 0, reinterpret_cast<sockaddr*>(&from), n);
    }
    return out;
  }
  void send(int port, const std::uint8_t* data, std::size_t size) {
    const sockaddr_in a = loopback(port);
    sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  }
  // A frame as a Tello sends it: 1460-byte datagrams, the last one shorter.
  void send_frame(int port, const std::vector<std::uint8_t>& au, int skip_datagram = -1) {
    int k = 0;
    for (std::size_t at = 0; at < au.size(); at += kDatagram, ++k) {
      if (k == skip_datagram) continue;
      send(port, au.data() + at, std::min(kDatagram, au.size() - at));
    }
  }

 private:
  static sockaddr_in loopback(int port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    return a;
  }
  int fd_ = -1;
  int port_ = 0;
};

// Everything the tests share: rendered frames, their encoding, a calibration file of the
// simulated camera (so the node's images must carry the simulator's own intrinsics).
class TelloVideoTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!have_ffmpeg()) {
      skip_ = "the ffmpeg command-line tool is not installed (Debian: apt-get install ffmpeg)";
      return;
    }
    auto r = render(skip_);
    if (!r) return;
    dir_ = std::make_unique<TempDir>();
    auto stream = ffmpeg_encode(r->frames, dir_->path, skip_);
    if (!stream) return;
    frames_ = r->frames;
    camera_ = r->camera;
    access_units_ = split_at_aud(*stream);
    dfg::drivers::CameraCalibration cal;
    cal.width = camera_.width;
    cal.height = camera_.height;
    cal.K = cv::Matx33d(camera_.fx, 0, camera_.cx, 0, camera_.fy, camera_.cy, 0, 0, 1);
    cal.distortion = {camera_.k1, camera_.k2, camera_.p1, camera_.p2, camera_.k3};
    calibration_ = (dir_->path / "sim_camera.yaml").string();
    dfg::drivers::write_camera_calibration(calibration_, cal);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    ASSERT_EQ(access_units_.size(), frames_.size()) << "one access unit per frame";
  }

  NodeRunner node(dfg::Value::Map extra = {}) {
    dfg::Value::Map p{{"drone_ip", "127.0.0.1"},       {"bind_ip", "127.0.0.1"},
                      {"command_port", drone_.port()}, {"state_port", state_port_},
                      {"video_port", video_port_},     {"calibration", calibration_},
                      {"link_timeout_s", 10.0}};
    for (auto& [k, v] : extra) p[k] = v;
    return NodeRunner::of<dfg::tello::Tello>(p);
  }
  // Starts the node, answers its handshake; returns what it sent after `ok`.
  std::vector<std::string> connect(NodeRunner& r) {
    r.start();
    drone_.commands();  // command -> ok
    r.advance_to(r.now() + from_seconds(0.02));
    return drone_.commands();
  }

  static std::string skip_;
  static std::unique_ptr<TempDir> dir_;
  static std::vector<cv::Mat> frames_;
  static dfg::msg::CameraModel camera_;
  static std::vector<std::vector<std::uint8_t>> access_units_;
  static std::string calibration_;
  Drone drone_;
  int video_port_ = free_udp_port();
  int state_port_ = free_udp_port();
};

std::string TelloVideoTest::skip_;
std::unique_ptr<TempDir> TelloVideoTest::dir_;
std::vector<cv::Mat> TelloVideoTest::frames_;
dfg::msg::CameraModel TelloVideoTest::camera_;
std::vector<std::vector<std::uint8_t>> TelloVideoTest::access_units_;
std::string TelloVideoTest::calibration_;

// 28 dB: x264 at 3 Mbit/s (a Tello's rate) keeps 31.3-35 dB of luma on these frames (the
// default scene's printed walls; measured, printed below; 36.0-38.4 dB on the earlier bare
// walls); decoding adds no loss of its own, so a correct decoder stays above 28 dB with margin,
// while the frame before (the camera moves ~1.5 px per frame over sharp texture) measures 22 dB:
// a frame mix-up fails. (A luma range left unexpanded is caught by the grey-scale gain.)
constexpr double kMinPsnr = 28.0;

TEST_F(TelloVideoTest, StreamonThenEveryFrameDecodedAboveThePsnrBound) {
  NodeRunner r = node();
  const auto after_ok = connect(r);
  EXPECT_NE(std::find(after_ok.begin(), after_ok.end(), "streamon"), after_ok.end());
  const Nanos period = from_seconds(1.0 / 30);
  std::vector<Nanos> sent_at;
  for (const auto& au : access_units_) {
    sent_at.push_back(r.now());
    drone_.send_frame(video_port_, au);
    r.advance_to(r.now() + period);
  }
  const auto images = r.outputs<Image>("image");
  // The parser hands a frame on when the next one begins: all but the last are out.
  ASSERT_EQ(images.size(), frames_.size() - 1);
  EXPECT_EQ(r.counter("video_frames"), static_cast<std::int64_t>(frames_.size() - 1));
  EXPECT_EQ(r.counter("video_decode_errors"), 0);
  double worst = 1e9, sum = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Image& im = *images[i];
    ASSERT_EQ(im.encoding, Image::Encoding::kGray8);
    ASSERT_EQ(im.width, kWidth);
    ASSERT_EQ(im.height, kHeight);
    ASSERT_TRUE(im.consistent());
    cv::Mat gray;
    cv::cvtColor(frames_[i], gray, cv::COLOR_BGR2GRAY);
    const double psnr = cv::PSNR(as_mat(im), gray);
    worst = std::min(worst, psnr);
    sum += psnr;
    EXPECT_GT(psnr, kMinPsnr) << "frame " << i;
    // The grey scale itself: decoded = gain * original + offset with gain 1. Limited-range luma
    // (16..235) passed on as 0..255 keeps 33 dB on these frames but has a gain of 0.86.
    EXPECT_NEAR(gain(as_mat(im), gray), 1.0, 0.03) << "frame " << i;
    if (i == 0) {
      cv::Mat limited;
      as_mat(im).convertTo(limited, CV_8U, 219.0 / 255.0, 16.0);
      EXPECT_LT(gain(limited, gray), 0.9);
    }
    // Stamped at the poll that read its first datagram: the clock of the imu output.
    EXPECT_GE(im.stamp, sent_at[i]) << i;
    EXPECT_LE(im.stamp, sent_at[i] + from_seconds(0.01)) << i;
    // The calibration file's intrinsics travel with every image.
    EXPECT_DOUBLE_EQ(im.camera.fx, camera_.fx);
    EXPECT_DOUBLE_EQ(im.camera.cy, camera_.cy);
    EXPECT_DOUBLE_EQ(im.camera.k1, camera_.k1);
    EXPECT_EQ(im.camera.width, kWidth);
  }
  // The bound can fail: the frame before is far off.
  cv::Mat before;
  cv::cvtColor(frames_[10], before, cv::COLOR_BGR2GRAY);
  const double neighbour = cv::PSNR(as_mat(*images[11]), before);
  EXPECT_LT(neighbour, kMinPsnr);
  std::printf(
      "[ measured ] PSNR decoded vs original luma: mean %.2f dB, worst %.2f dB over %zu frames; "
      "decoded frame 11 vs original 10: %.2f dB\n",
      sum / images.size(), worst, images.size(), neighbour);
}

TEST_F(TelloVideoTest, BgrFramesMatchTheOriginals) {
  NodeRunner r = node({{"encoding", "bgr"}});
  connect(r);
  for (std::size_t i = 0; i < 6; ++i) {
    drone_.send_frame(video_port_, access_units_[i]);
    r.advance_to(r.now() + from_seconds(1.0 / 30));
  }
  const auto images = r.outputs<Image>("image");
  ASSERT_EQ(images.size(), 5u);
  for (std::size_t i = 0; i < images.size(); ++i) {
    ASSERT_EQ(images[i]->encoding, Image::Encoding::kBgr8);
    // Colour is subsampled 2x2 by 4:2:0; the simulator's textures are mostly grey: same bound.
    EXPECT_GT(cv::PSNR(as_mat(*images[i]), frames_[i]), kMinPsnr) << i;
  }
}

TEST_F(TelloVideoTest, ImageScaleShrinksFramesAndIntrinsicsTogether) {
  NodeRunner r = node({{"image_scale", 2.0 / 3.0}});
  connect(r);
  for (std::size_t i = 0; i < 3; ++i) {
    drone_.send_frame(video_port_, access_units_[i]);
    r.advance_to(r.now() + from_seconds(1.0 / 30));
  }
  const auto images = r.outputs<Image>("image");
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0]->width, 640);
  EXPECT_EQ(images[0]->height, 480);
  EXPECT_EQ(images[0]->camera.width, 640);
  EXPECT_NEAR(images[0]->camera.fx, camera_.fx * 2 / 3, 1e-9);
  EXPECT_NEAR(images[0]->camera.cx, (camera_.cx + 0.5) * 2 / 3 - 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(images[0]->camera.k1, camera_.k1);
  cv::Mat gray, small;
  cv::cvtColor(frames_[0], gray, cv::COLOR_BGR2GRAY);
  cv::resize(gray, small, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
  EXPECT_GT(cv::PSNR(as_mat(*images[0]), small), kMinPsnr);
}

TEST_F(TelloVideoTest, FramesOfOneLatePollKeepStampsIncreasing) {
  NodeRunner r = node();
  connect(r);
  drone_.send_frame(video_port_, access_units_[0]);
  r.advance_to(r.now() + from_seconds(1.0 / 30));
  // A late poll: frames 1, 2 and 3 all wait in the socket and are read at one time. It decodes
  // frame 0 (stamped by the poll before), 1 and 2 (this poll's time: 2 is kept, the last to
  // arrive); frame 3, decoded when frame 4 begins, has that time too and is dropped.
  for (std::size_t i = 1; i <= 3; ++i) drone_.send_frame(video_port_, access_units_[i]);
  r.advance_to(r.now() + from_seconds(0.011));
  drone_.send_frame(video_port_, access_units_[4]);
  r.advance_to(r.now() + from_seconds(0.011));
  const auto images = r.outputs<Image>("image");
  ASSERT_EQ(images.size(), 2u);
  EXPECT_LT(images[0]->stamp, images[1]->stamp);
  EXPECT_EQ(r.counter("video_frames_same_poll"), 2);
  for (std::size_t k : {0, 1}) {
    cv::Mat gray;
    cv::cvtColor(frames_[2 * k], gray, cv::COLOR_BGR2GRAY);  // frames 0 and 2
    EXPECT_GT(cv::PSNR(as_mat(*images[k]), gray), kMinPsnr) << k;
  }
}

TEST_F(TelloVideoTest, ImageAndImuOfOneMomentShareTheStamp) {
  NodeRunner r = node();
  connect(r);
  const std::string state =
      "pitch:0;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;templ:60;temph:62;tof:10;h:0;bat:80;baro:1.0;"
      "time:0;agx:0.0;agy:0.0;agz:-1000.0;\r\n";
  for (std::size_t i = 0; i < 3; ++i) {
    drone_.send(state_port_, reinterpret_cast<const std::uint8_t*>(state.data()), state.size());
    drone_.send_frame(video_port_, access_units_[i]);
    r.advance_to(r.now() + from_seconds(1.0 / 30));
  }
  const auto images = r.outputs<Image>("image");
  const auto imu = r.outputs<dfg::msg::Imu>("imu");
  ASSERT_EQ(images.size(), 2u);
  ASSERT_EQ(imu.size(), 3u);
  for (std::size_t i = 0; i < images.size(); ++i) EXPECT_EQ(images[i]->stamp, imu[i]->stamp);
}

TEST_F(TelloVideoTest, LostAndCorruptDatagramsAreCountedNeverACrash) {
  NodeRunner r = node();
  connect(r);
  std::mt19937 rng(5);
  for (std::size_t i = 0; i < access_units_.size(); ++i) {
    auto au = access_units_[i];
    if (i == 15) {  // key frame 15 loses a datagram (Wi-Fi)
      drone_.send_frame(video_port_, au, 3);
    } else if (i == 32) {  // bytes flipped inside a frame
      for (int k = 0; k < 30; ++k) au[au.size() / 3 + rng() % (au.size() / 2)] ^= 0x5A;
      drone_.send_frame(video_port_, au);
    } else if (i == 40) {  // a datagram of garbage
      std::vector<std::uint8_t> junk(kDatagram);
      for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
      drone_.send(video_port_, junk.data(), junk.size());
      drone_.send_frame(video_port_, au);
    } else {
      drone_.send_frame(video_port_, au);
    }
    r.advance_to(r.now() + from_seconds(1.0 / 30));
  }
  EXPECT_GE(r.counter("video_decode_errors"), 2);   // the lost datagram and the flipped bytes
  EXPECT_GT(r.counter("video_frames_skipped"), 0);  // frames predicting from damaged ones
  const auto images = r.outputs<Image>("image");
  EXPECT_GE(images.size(), 15u);  // frames 0..14 at least
  EXPECT_LT(images.size(), frames_.size() - 1);
  // Whatever came out is a clean frame: each is close to one of the originals.
  for (const auto& im : images) {
    double best = 0;
    for (const auto& f : frames_) {
      cv::Mat g;
      cv::cvtColor(f, g, cv::COLOR_BGR2GRAY);
      best = std::max(best, cv::PSNR(as_mat(*im), g));
    }
    EXPECT_GT(best, kMinPsnr);
  }
  // A stream cut off in the middle of a frame: nothing breaks, the node goes on.
  drone_.send(video_port_, access_units_[0].data(),
              access_units_[0].size() / 3 > kDatagram ? kDatagram : access_units_[0].size() / 3);
  r.advance_to(r.now() + from_seconds(0.1));
  EXPECT_EQ(r.counter("errors"), 0);
}

TEST_F(TelloVideoTest, VideoLossIsReportedCountedAndStreamonResent) {
  NodeRunner r = node({{"video_timeout_s", 0.5}, {"handshake_retry_s", 0.2}});
  connect(r);
  for (std::size_t i = 0; i < 5; ++i) {
    drone_.send_frame(video_port_, access_units_[i]);
    r.advance_to(r.now() + from_seconds(1.0 / 30));
  }
  drone_.commands();
  EXPECT_EQ(r.counter("video_lost"), 0);
  r.advance_to(r.now() + from_seconds(0.6));  // no video for 0.6 s
  EXPECT_EQ(r.counter("video_lost"), 1);
  auto st = r.last<ControllerState>("status");
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, "video_lost");
  EXPECT_EQ(st->level, ControllerState::Level::kAlert);
  EXPECT_EQ(st->reason, "no video datagram for more than 0.50 s");
  r.advance_to(r.now() + from_seconds(0.5));
  const auto sent = drone_.commands();
  EXPECT_GE(std::count(sent.begin(), sent.end(), "streamon"), 2);  // retried while lost
  EXPECT_EQ(r.counter("video_lost"), 1);                           // once per loss
  drone_.send_frame(video_port_, access_units_[0]);
  r.advance_to(r.now() + from_seconds(0.02));
  EXPECT_EQ(r.last<ControllerState>("status")->state, "video_restored");
}

TEST_F(TelloVideoTest, ACalibrationOfAnotherAspectDropsFramesWithAnAlert) {
  dfg::drivers::CameraCalibration wide;
  wide.width = 1280;
  wide.height = 720;
  wide.K = cv::Matx33d(900, 0, 640, 0, 900, 360, 0, 0, 1);
  const std::string path = (dir_->path / "wide.yaml").string();
  dfg::drivers::write_camera_calibration(path, wide);
  NodeRunner r = node({{"calibration", path}});
  connect(r);
  for (std::size_t i = 0; i < 4; ++i) {
    drone_.send_frame(video_port_, access_units_[i]);
    r.advance_to(r.now() + from_seconds(1.0 / 30));
  }
  EXPECT_TRUE(r.outputs<Image>("image").empty());
  EXPECT_EQ(r.counter("dropped_calibration_size"), 3);
  const auto st = r.last<ControllerState>("status");
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state, "calibration_mismatch");
  EXPECT_NE(st->reason.find("960x720"), std::string::npos) << st->reason;
}

TEST_F(TelloVideoTest, RecordVideoWritesTheStreamAsReceived) {
  const std::string path = (dir_->path / "recorded.h264").string();
  std::vector<std::uint8_t> sent;
  {
    NodeRunner r = node({{"record_video", path}});
    connect(r);
    for (std::size_t i = 0; i < 5; ++i) {
      drone_.send_frame(video_port_, access_units_[i]);
      sent.insert(sent.end(), access_units_[i].begin(), access_units_[i].end());
      r.advance_to(r.now() + from_seconds(1.0 / 30));
    }
    r.stop();
  }
  std::ifstream f(path, std::ios::binary);
  const std::vector<std::uint8_t> recorded(std::istreambuf_iterator<char>(f), {});
  EXPECT_EQ(recorded, sent);
}

TEST_F(TelloVideoTest, WithoutCalibrationImagesCarryNoCameraModel) {
  NodeRunner r = node({{"calibration", ""}});
  connect(r);
  for (std::size_t i = 0; i < 3; ++i) {
    drone_.send_frame(video_port_, access_units_[i]);
    r.advance_to(r.now() + from_seconds(1.0 / 30));
  }
  const auto images = r.outputs<Image>("image");
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0]->camera.fx, 0.0);  // key_image_gate drops these and says why
}

}  // namespace

TEST(TelloCalibration, AMissingOrBadFileStopsTheNodeAtConstructionWithTheReason) {
  try {
    NodeRunner::of<dfg::tello::Tello>({{"calibration", "/nonexistent/tello.yaml"}});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tello.yaml' not found"), std::string::npos)
        << e.what();
  }
  const fs::path bad =
      fs::temp_directory_path() / ("dfg_tello_bad_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(bad) << "%YAML:1.0\n---\nimage_width: 960\n";
  try {
    NodeRunner::of<dfg::tello::Tello>({{"calibration", bad.string()}});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("missing key 'image_height'"), std::string::npos)
        << e.what();
  }
  fs::remove(bad);
}

TEST(TelloCalibration, TheShippedExampleIsFoundNextToTheGraphAndReads) {
  const std::string graphs = std::string(DFG_SOURCE_DIR) + "/graphs";
  const auto c = dfg::drivers::read_camera_calibration(graphs + "/calibration/tello_example.yaml");
  EXPECT_EQ(c.width, 960);
  EXPECT_EQ(c.height, 720);
  EXPECT_DOUBLE_EQ(c.K(0, 0), 921.170702);
  EXPECT_EQ(c.distortion.size(), 5u);
  // `calibration: calibration/tello_example.yaml` in a graph of graphs/ (the executor gives the
  // node the graph file's folder in its NodeEnv)
  EXPECT_NO_THROW(NodeRunner::of<dfg::tello::Tello>(
      {{"calibration", "calibration/tello_example.yaml"}, {"video_port", free_udp_port()}},
      "under_test", dfg::NodeEnv(graphs, "", nullptr)));
  // without that folder the relative path is the working directory's, where it is not
  EXPECT_THROW(NodeRunner::of<dfg::tello::Tello>({{"calibration", "calibration/tello_example.yaml"},
                                                  {"video_port", free_udp_port()}}),
               std::runtime_error);
}
