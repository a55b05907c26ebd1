#include "ar_drone2.hpp"

#include <fmt/format.h>
#include <spdlog/logger.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "dfg_drivers/camera_calibration.hpp"
#include "dfg_drivers/camera_model.hpp"
#include "dfg_drivers/h264_decoder.hpp"
#include "dfg_drivers/image_message.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::ar_drone2 {

namespace {

constexpr double kDeg = M_PI / 180.0;
// The navdata wake-up the SDK's navdata client sends (any datagram to 5554 starts the stream).
constexpr std::uint8_t kWakeUp[4] = {1, 0, 0, 0};
// AR.Drone 2.0 video codec ids (video:video_codec): H264_360P_CODEC = 0x81.
constexpr int kH264_360p = 0x81;

std::vector<ConfigSession::Item> config_items(const Params& p) {
  std::vector<ConfigSession::Item> v;
  v.emplace_back("general:navdata_demo", p.get<bool>("navdata_demo") ? "TRUE" : "FALSE");
  if (p.get<bool>("configure_limits")) {
    v.emplace_back("control:euler_angle_max",
                   fmt::format("{:.6f}", p.get<double>("max_tilt_deg") * kDeg));
    v.emplace_back("control:control_vz_max",
                   std::to_string(std::lround(p.get<double>("max_speed_z") * 1000.0)));
    v.emplace_back("control:control_yaw",
                   fmt::format("{:.6f}", p.get<double>("max_yaw_rate_deg") * kDeg));
    v.emplace_back("control:outdoor", p.get<bool>("outdoor") ? "TRUE" : "FALSE");
  }
  if (p.get<bool>("video")) {
    v.emplace_back("video:video_channel", "0");  // the forward camera
    v.emplace_back("video:video_codec", std::to_string(kH264_360p));
    v.emplace_back("video:codec_fps", std::to_string(p.get<int>("video_fps")));
  }
  return v;
}

}  // namespace

drivers::CameraCalibration load_calibration(const std::string& path, const NodeEnv& env) {
  drivers::CameraCalibration cal = drivers::read_camera_calibration(path, env);
  try {
    drivers::camera_model(cal, cal.width, cal.height);  // refused at graph start, not per frame
  } catch (const std::exception& e) {
    throw std::runtime_error("calibration file '" + path + "': " + e.what());
  }
  return cal;
}

void ArDrone2::declare(Contract& c) {
  c.doc(
      "Parrot AR.Drone 2.0 (thesis 6.1): navdata demo (UDP 5554) as navdata IMU, velocity "
      "commands as AT*PCMD every at_period_s (UDP 5556), take-off/land/emergency as AT*REF, "
      "H.264 video (TCP 5555, PaVE) decoded with libavcodec");
  c.input<msg::VelocityCommand>("cmd", "velocity command in Q (x front, y left, z up) with actions")
      .make_optional();
  c.output<msg::Imu>("imu",
                     "navdata (kind navdata): demo angles (rad) and velocities (m/s) in Q, stamp "
                     "= receive time");
  c.output<msg::Image>("image",
                       "decoded front camera frame (display size, 640x360), camera model from the "
                       "calibration file, stamp = receive time of its first byte");
  c.output<msg::Scalar>("battery", "battery percent, with every navdata demo packet");
  c.output<msg::Scalar>("height", "altitude (m), with every navdata demo packet");
  c.output<msg::ControllerState>(
      "status", "connected, link lost/restored, hover on command timeout, battery low, emergency");
  c.param<std::string>("drone_ip", "192.168.1.1", "the drone's address (its own access point)");
  c.param<int>("navdata_port", 5554, "the drone's navdata port (UDP)").range(1, 65535);
  c.param<int>("at_port", 5556, "the drone's AT command port (UDP)").range(1, 65535);
  c.param<int>("video_port", 5555, "the drone's video port (TCP)").range(1, 65535);
  c.param<std::string>("bind_ip", "0.0.0.0", "local address the sockets bind to");
  c.param<int>("navdata_local_port", 0,
               "local port of the navdata socket (the drone answers the wake-up there); 0: any")
      .range(0, 65535);
  c.param<int>("at_local_port", 0, "local port of the AT socket; 0: any").range(0, 65535);
  c.param<double>("at_period_s", 0.03,
                  "AT*REF + AT*PCMD are sent this often (the SDK asks for 30 ms; at most 50 ms)")
      .range(0.005, 0.05);
  c.param("at_sender", "thread",
          "thread: a thread of the node sends the AT commands at absolute deadlines of "
          "CLOCK_MONOTONIC, whatever the executor's load (for flying); timer: the executor's "
          "timer on the graph's clock (deterministic or manual-clock runs, e.g. the tests)")
      .one_of({"thread", "timer"});
  c.param<double>("poll_rate_hz", 200.0,
                  "how often the sockets are read (sets the stamp resolution)")
      .range(1.0, 10000.0);
  c.param<double>("wakeup_retry_s", 0.5,
                  "the navdata wake-up is resent this often while no navdata arrives (s)")
      .range(0.01, 60.0);
  c.param<double>("config_retry_s", 0.5,
                  "an AT*CONFIG (or its AT*CTRL ACK reset) without answer is resent after (s)")
      .range(0.01, 60.0);
  c.param<bool>("navdata_demo", true,
                "general:navdata_demo: true, demo option only (15 Hz); false, all options "
                "(about 200 Hz, the thesis' 170 Hz), the demo option among them");
  c.param<double>("cmd_timeout_s", 0.5,
                  "no velocity command for this long: AT*PCMD hover mode (the drone holds)")
      .range(0.01, 60.0);
  c.param<double>("link_timeout_s", 1.0, "no navdata for this long: link lost").range(0.05, 60.0);
  c.param<int>("battery_land_percent", 15, "land when the battery falls below this (0: never)")
      .range(0, 100);
  c.param<double>("max_speed_xy", 1.0,
                  "horizontal speed that maps to a full tilt (fraction 1 of max_tilt_deg; "
                  "calibrate on the drone) (m/s)")
      .range(0.01, 20.0);
  c.param<double>("max_speed_z", 0.7,
                  "vertical speed that maps to gaz 1 (sent as control:control_vz_max) (m/s)")
      .range(0.2, 2.0);
  c.param<double>("max_yaw_rate_deg", 100.0,
                  "yaw rate that maps to yaw 1 (sent as control:control_yaw) (deg/s)")
      .range(40.0, 350.0);
  c.param<double>("max_tilt_deg", 12.0, "full tilt (sent as control:euler_angle_max) (deg)")
      .range(1.0, 30.0);
  c.param<bool>("configure_limits", true,
                "send max_tilt_deg, max_speed_z, max_yaw_rate_deg and outdoor to the drone at "
                "connection (false: the drone's own settings define the fractions)");
  c.param<bool>("outdoor", false, "control:outdoor (the drone's outdoor flight settings)");
  c.param<double>("emergency_max_s", 1.0,
                  "the emergency bit is held until the drone reports emergency, at most this long")
      .range(0.05, 10.0);
  c.param<bool>("land_on_stop", true, "when the graph stops: hover and land (false: only hover)");
  c.param<double>("altitude_unit_m", 0.001,
                  "metres per unit of the demo altitude (AR.Drone 2.0 firmware: mm; the SDK "
                  "document says cm)")
      .range(1e-5, 1.0);
  c.param<bool>("video", true, "connect to the video stream and publish decoded frames");
  c.param("encoding", "bgr", "image encoding: bgr or gray").one_of({"bgr", "gray"});
  c.param<int>("video_fps", 30, "video:codec_fps (the thesis streamed 10 fps)").range(1, 30);
  c.param<double>("video_retry_s", 1.0, "reconnect the video stream this often after a failure (s)")
      .range(0.01, 60.0);
  c.param<std::string>("calibration", "",
                       "camera calibration file (dfg-calibrate's YAML; relative: to the graph's "
                       "folder, then the working directory); empty: frames carry no camera model "
                       "and the vision chain drops them");
  c.param<std::string>("record_video", "",
                       "append the H.264 stream (Annex-B, without PaVE headers) to this file, "
                       "e.g. a chessboard video for dfg-calibrate; empty: off");
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"at_deadline_missed",
                           "at_sent",
                           "battery_land",
                           "drone_emergency",
                           "dropped_bad_navdata",
                           "dropped_calibration_size",
                           "dropped_nan_command",
                           "dropped_not_connected",
                           "dropped_old_navdata",
                           "dropped_video_codec",
                           "dropped_video_stamp",
                           "emergency_confirmed",
                           "emergency_unconfirmed",
                           "hover_timeouts",
                           "images",
                           "link_lost",
                           "navdata_bootstrap_again",
                           "navdata_received",
                           "record_failed",
                           "send_failed",
                           "sent_ftrim",
                           "sent_emergency",
                           "sent_land",
                           "sent_takeoff",
                           "socket_failed",
                           "takeoff_refused_battery",
                           "video_connect_failed",
                           "video_connected",
                           "video_connects",
                           "video_decode_errors",
                           "video_disconnected",
                           "video_frames",
                           "video_resyncs",
                           "video_skipped_bytes",
                           "wakeups_sent",
                           "watchdog_resets"})
    c.counter(name);
}

ArDrone2::ArDrone2(const Params& p, const NodeEnv& env)
    : drone_ip_(p.get<std::string>("drone_ip")),
      bind_ip_(p.get<std::string>("bind_ip")),
      navdata_port_(p.get<int>("navdata_port")),
      at_port_(p.get<int>("at_port")),
      video_port_(p.get<int>("video_port")),
      navdata_local_port_(p.get<int>("navdata_local_port")),
      at_local_port_(p.get<int>("at_local_port")),
      at_period_(from_seconds(p.get<double>("at_period_s"))),
      poll_period_(std::max<Nanos>(1, from_seconds(1.0 / p.get<double>("poll_rate_hz")))),
      wakeup_retry_(from_seconds(p.get<double>("wakeup_retry_s"))),
      link_timeout_(from_seconds(p.get<double>("link_timeout_s"))),
      video_retry_(from_seconds(p.get<double>("video_retry_s"))),
      emergency_max_(from_seconds(p.get<double>("emergency_max_s"))),
      altitude_unit_(p.get<double>("altitude_unit_m")),
      land_on_stop_(p.get<bool>("land_on_stop")),
      video_enabled_(p.get<bool>("video")),
      gray_(p.get<std::string>("encoding") == "gray"),
      record_path_(p.get<std::string>("record_video")),
      at_thread_(p.get<std::string>("at_sender") == "thread"),
      config_(config_items(p), from_seconds(p.get<double>("config_retry_s"))),
      policy_({from_seconds(p.get<double>("cmd_timeout_s")), p.get<int>("battery_land_percent")}) {
  lim_.max_speed_xy = p.get<double>("max_speed_xy");
  lim_.max_speed_z = p.get<double>("max_speed_z");
  lim_.max_yaw_rate = p.get<double>("max_yaw_rate_deg") * kDeg;
  const std::string cal = p.get<std::string>("calibration");
  if (!cal.empty()) calibration_ = load_calibration(cal, env);  // throws with the file named
  if (video_enabled_) decoder_ = std::make_unique<drivers::H264Decoder>(gray_);
  if (!record_path_.empty()) {
    record_.open(record_path_, std::ios::binary | std::ios::app);
    if (!record_)
      throw std::runtime_error("ar_drone2: cannot open record_video file '" + record_path_ + "'");
  }
}

ArDrone2::~ArDrone2() { sender_.stop(); }  // before any member it uses goes

Nanos ArDrone2::link_now(Context& ctx) const {
  return at_thread_ ? drivers::PeriodicThread::now() : ctx.now();
}

void ArDrone2::report(Context& ctx, Reports& r) {
  for (const auto& [name, n] : r.counts) ctx.count(name, n);
  for (const auto& st : r.statuses) status(ctx, st.level, st.state, st.reason);
  r = Reports{};
}

void ArDrone2::drain_sender(Context& ctx) {
  if (!at_thread_) return;
  Reports r;
  {
    std::lock_guard<std::mutex> lock(link_mu_);
    std::swap(r, pending_);
  }
  report(ctx, r);
  // deadlines the thread did not get the CPU for (or a send blocked through): none under the
  // loads measured (README), kept visible in the metrics
  const std::uint64_t missed = sender_.missed();
  if (missed > reported_missed_) {
    ctx.count("at_deadline_missed", static_cast<std::int64_t>(missed - reported_missed_));
    reported_missed_ = missed;
  }
}

void ArDrone2::status(Context& ctx, msg::ControllerState::Level level, const std::string& state,
                      const std::string& reason) {
  msg::ControllerState s;
  s.stamp = ctx.now();
  s.level = level;
  s.state = state;
  s.reason = reason;
  ctx.publish("status", s);
}

void ArDrone2::start(Context& ctx) {
  using L = msg::ControllerState::Level;
  std::string e = nav_sock_.open(bind_ip_, navdata_local_port_);
  if (e.empty()) e = at_sock_.open(bind_ip_, at_local_port_);
  if (!e.empty()) {
    ctx.log().error("ar_drone2: {}", e);
    ctx.count("socket_failed");
    status(ctx, L::kAlert, "socket_failed", e);
  }
  if (!calibration_) {
    ctx.log().warn(
        "ar_drone2: no calibration file: frames carry no camera model (the vision chain drops "
        "them); calibrate with dfg-calibrate (nodes/ar_drone2/README.md)");
  }
  {
    std::lock_guard<std::mutex> lock(link_mu_);
    seq_.restart();
  }
  next_wakeup_ = link_now(ctx);
  next_video_try_ = ctx.now();
  ctx.every("poll", poll_period_);
  poll(ctx);  // the wake-up goes out at once
  if (!at_thread_) {
    ctx.every("at", at_period_);
    send_at(ctx);
  } else if (at_sock_.is_open()) {  // its first datagram at once, then every at_period_s
    sender_.start(at_period_, [this](Nanos, Nanos now) { sender_tick(now); });
  }
}

void ArDrone2::stop(Context& ctx) {
  sender_.stop();  // joined: the datagrams below are numbered after its last one
  drain_sender(ctx);
  if (at_sock_.is_open()) {
    // Never leave the drone on its last command. UDP may lose a datagram: three, each numbered.
    std::lock_guard<std::mutex> lock(link_mu_);
    want_emergency_ = false;
    if (land_on_stop_) want_fly_ = false;
    for (int i = 0; i < 3; ++i) {
      std::string d = land_on_stop_ ? at_ref(seq_, kRefBase) : std::string();
      d += at_pcmd(seq_, Pcmd{});  // numbered after the AT*REF before it
      if (!at_sock_.send_to(drone_ip_, at_port_, d)) ctx.count("send_failed");
    }
    if (land_on_stop_) ctx.count("sent_land");
  }
  if (decoder_) {
    decoder_->flush();
    publish_frames(ctx);
  }
  nav_sock_.close();
  at_sock_.close();
  video_.close();
  record_.close();
}

void ArDrone2::on_navdata(Context& ctx, const std::string& d) {
  using L = msg::ControllerState::Level;
  std::string err;
  auto n = parse_navdata(reinterpret_cast<const std::uint8_t*>(d.data()), d.size(), &err);
  if (!n) {
    ctx.count("dropped_bad_navdata");
    ctx.log().warn("ar_drone2: navdata datagram of {} bytes dropped ({})", d.size(), err);
    return;
  }
  const bool bootstrap = (n->state & state_bit::kNavdataBootstrap) != 0;
  if (!bootstrap && last_nav_seq_ >= 0 && n->sequence <= last_nav_seq_) {
    ctx.count("dropped_old_navdata");  // reordered or duplicated by the network
    return;
  }
  const Nanos t = ctx.now();
  const bool emergency = (n->state & state_bit::kEmergency) != 0;
  bool configure_again = false, restored = false, emergency_began = false, battery_low = false;
  {
    std::lock_guard<std::mutex> lock(link_mu_);
    battery_low = n->demo && policy_.battery_says_land(n->demo->battery_percent);
    if (bootstrap && config_.done()) {
      // the drone restarted its navdata (reboot, other client): configure it again
      config_.restart();
      configure_again = true;
    }
    last_nav_ = link_now(ctx);
    state_ = n->state;
    restored = link_lost_;
    link_lost_ = false;
    emergency_began = emergency && !drone_emergency_;
    drone_emergency_ = emergency;
    if (battery_low) want_fly_ = false;
  }
  last_nav_seq_ = n->sequence;
  if (configure_again) ctx.count("navdata_bootstrap_again");
  ctx.count("navdata_received");
  if (restored) status(ctx, L::kInfo, "link_restored", "navdata arrives again");
  if (emergency_began) {
    ctx.count("drone_emergency");
    status(ctx, L::kAlert, "drone_emergency",
           "the drone reports emergency (motors cut); take-off resets it");
  }
  if (!n->demo) return;  // bootstrap: header and checksum only
  if (!connected_) {
    connected_ = true;
    status(ctx, L::kInfo, "connected", "navdata demo arrives");
  }
  const NavdataDemo& demo = *n->demo;
  msg::Imu m;
  m.stamp = t;
  m.kind = msg::Imu::Kind::kNavdata;
  // AR.Drone: x front, y right, z down (theta nose-up, phi right-down, psi clockwise positive);
  // Q: x front, y left, z up. The same mapping as ardrone_autonomy, which the thesis used.
  m.rot_x = demo.phi_mdeg * 1e-3 * kDeg;
  m.rot_y = -demo.theta_mdeg * 1e-3 * kDeg;
  m.rot_z = -demo.psi_mdeg * 1e-3 * kDeg;
  m.v_x = demo.vx * 1e-3;
  m.v_y = -demo.vy * 1e-3;
  m.v_z = -demo.vz * 1e-3;
  ctx.publish("imu", m);
  msg::Scalar b;
  b.stamp = t;
  b.value = demo.battery_percent;
  ctx.publish("battery", b);
  msg::Scalar h;
  h.stamp = t;
  h.value = demo.altitude * altitude_unit_;
  ctx.publish("height", h);
  if (battery_low) {                                   // want_fly_ was cleared above
    const int below = policy_.battery_land_percent();  // a setting: read without the lock
    ctx.count("battery_land");
    ctx.log().warn("ar_drone2: battery {}% below {}%: landing", demo.battery_percent, below);
    status(ctx, L::kAlert, "battery_low",
           fmt::format("battery {}% below {}%: landing", demo.battery_percent, below));
  }
}

void ArDrone2::poll(Context& ctx) {
  using L = msg::ControllerState::Level;
  drain_sender(ctx);
  while (auto d = nav_sock_.receive()) on_navdata(ctx, *d);
  const Nanos now = link_now(ctx);  // last_nav_ is link time (written by on_navdata only)
  const bool streaming = last_nav_ >= 0 && now - last_nav_ <= wakeup_retry_;
  if (!streaming && nav_sock_.is_open() && now >= next_wakeup_) {
    if (!nav_sock_.send_to(drone_ip_, navdata_port_, kWakeUp, sizeof kWakeUp))
      ctx.count("send_failed");
    ctx.count("wakeups_sent");
    next_wakeup_ = now + wakeup_retry_;
  }
  if (last_nav_ >= 0 && !link_lost_ && now - last_nav_ > link_timeout_) {
    {
      // The drone may reboot or drop its AT counter (2 s without commands): number from 1
      // again, accept its navdata sequence from anywhere, and configure it again when it
      // answers.
      std::lock_guard<std::mutex> lock(link_mu_);
      link_lost_ = true;
      seq_.restart();
      config_.restart();
    }
    last_nav_seq_ = -1;
    ctx.count("link_lost");
    ctx.log().warn("ar_drone2: no navdata for {:.2f} s: link lost", to_seconds(now - last_nav_));
    status(ctx, L::kAlert, "link_lost",
           fmt::format("no navdata for more than {:.2f} s", to_seconds(link_timeout_)));
  }
  poll_video(ctx);
}

void ArDrone2::poll_video(Context& ctx) {
  if (!video_enabled_) return;
  const Nanos now = ctx.now();
  if (!video_.is_open()) {
    if (now < next_video_try_) return;
    next_video_try_ = now + video_retry_;
    pave_.reset();
    const std::string e = video_.connect(drone_ip_, video_port_);
    ctx.count("video_connects");
    if (!e.empty()) {
      ctx.count("video_connect_failed");
      ctx.log().warn("ar_drone2: video: {}", e);
    }
    return;
  }
  std::vector<std::uint8_t> buf;
  std::string err;
  const bool was_established = video_.established();
  const auto r = video_.read(buf, 4u << 20, &err);
  if (!was_established && video_.established()) ctx.count("video_connected");
  if (!buf.empty()) {
    pave_.feed(buf.data(), buf.size());
    const std::uint64_t skipped = pave_.skipped_bytes(), resyncs = pave_.resyncs();
    // Frames that arrived in one read share its time; the drone's PaVE timestamps (ms) spread
    // them back over the time they were sent: the newest gets the read's time.
    std::vector<PaveFrame> frames;
    for (PaveFrame f; pave_.next(f);) frames.push_back(std::move(f));
    // Not before the previous read, which did not complete them (the drone's clock and the
    // link's delays disagree by some milliseconds): stamps stay increasing.
    const std::uint32_t newest = frames.empty() ? 0 : frames.back().header.timestamp_ms;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const std::uint32_t back = newest - frames[k].header.timestamp_ms;  // wraps if disordered
      Nanos stamp = back < 1000 ? now - from_seconds(back * 1e-3) : now;
      if (last_video_read_ >= 0)
        stamp = std::max(stamp, last_video_read_ + 1 + static_cast<Nanos>(k));
      on_video_frame(ctx, frames[k], std::min(stamp, now));
    }
    last_video_read_ = now;
    if (pave_.skipped_bytes() != skipped) {
      const auto n = static_cast<std::int64_t>(pave_.skipped_bytes() - skipped);
      ctx.count("video_skipped_bytes", n);
      ctx.count("video_resyncs", static_cast<std::int64_t>(pave_.resyncs() - resyncs));
      ctx.log().warn("ar_drone2: video: {} bytes without PaVE framing skipped (resync)", n);
    }
  }
  if (r == drivers::TcpClient::Read::kClosed || !video_.is_open()) {
    // a connection that never came up (drone off, port closed) is no disconnection
    ctx.count(was_established || !buf.empty() ? "video_disconnected" : "video_connect_failed");
    ctx.log().warn("ar_drone2: video stream {} ({}); trying again in {:.1f} s",
                   was_established || !buf.empty() ? "closed" : "not connected", err,
                   to_seconds(video_retry_));
    next_video_try_ = now + video_retry_;
  }
}

void ArDrone2::on_video_frame(Context& ctx, const PaveFrame& f, Nanos stamp) {
  ctx.count("video_frames");
  if (f.header.codec != kPaveCodecH264) {
    ctx.count("dropped_video_codec");
    ctx.log().warn("ar_drone2: video frame with codec {} dropped (expected H.264 = 4)",
                   f.header.codec);
    return;
  }
  display_w_ = f.header.display_width;
  display_h_ = f.header.display_height;
  if (record_.is_open()) {
    record_.write(reinterpret_cast<const char*>(f.payload.data()),
                  static_cast<std::streamsize>(f.payload.size()));
    if (!record_) {
      ctx.count("record_failed");
      ctx.log().error("ar_drone2: writing '{}' failed: recording stopped", record_path_);
      record_.close();
    }
  }
  const std::uint64_t errors = decoder_->decode_errors();
  decoder_->feed(f.payload.data(), f.payload.size(), stamp);
  publish_frames(ctx);
  if (decoder_->decode_errors() != errors) ctx.count("video_decode_errors");
}

void ArDrone2::publish_frames(Context& ctx) {
  using L = msg::ControllerState::Level;
  cv::Mat m;
  std::int64_t stamp = 0;
  while (decoder_->next_frame(m, stamp)) {
    // the encoder works on whole macroblocks (640x368); the picture is the display size
    const int w = display_w_ > 0 && display_w_ <= m.cols ? display_w_ : m.cols;
    const int h = display_h_ > 0 && display_h_ <= m.rows ? display_h_ : m.rows;
    if (w != model_w_ || h != model_h_) {
      model_w_ = w;
      model_h_ = h;
      model_ = msg::CameraModel{};  // no calibration: an empty model (fx 0)
      model_->width = w;
      model_->height = h;
      if (calibration_) {
        try {  // the same sensor area at another resolution is scaled; a crop is refused
          model_ = drivers::camera_model(*calibration_, w, h);
        } catch (const std::runtime_error& e) {
          model_.reset();
          ctx.log().error("ar_drone2: video frames dropped: {}", e.what());
          status(ctx, L::kAlert, "calibration_mismatch", e.what());
        }
      }
    }
    if (!model_) {
      ctx.count("dropped_calibration_size");
      continue;
    }
    if (stamp == drivers::H264Decoder::kNoStamp) stamp = ctx.now();
    if (stamp <= last_image_stamp_) {  // key_image_gate needs increasing stamps
      ctx.count("dropped_video_stamp");
      continue;
    }
    last_image_stamp_ = stamp;
    ctx.count("images");
    ctx.publish("image", drivers::image_message(m(cv::Rect(0, 0, w, h)), stamp, *model_));
  }
}

std::uint32_t ArDrone2::ref_bits(Nanos now, Reports& r) {
  if (want_emergency_ && (drone_emergency_ || now - emergency_since_ > emergency_max_)) {
    ++r.counts[drone_emergency_ ? "emergency_confirmed" : "emergency_unconfirmed"];
    want_emergency_ = false;
  }
  std::uint32_t bits = kRefBase;
  if (want_emergency_) {
    bits |= kRefEmergency;  // cut the motors
  } else if (drone_emergency_ && want_fly_) {
    bits |= kRefEmergency;  // take-off after an emergency: leave the emergency state first
  } else if (want_fly_) {
    bits |= kRefTakeOff;
  }
  return bits;
}

std::string ArDrone2::compose_at(Nanos now, Reports& r) {
  using L = msg::ControllerState::Level;
  std::string d;
  if (state_ & state_bit::kComWatchdog) {
    d += at_comwdg(seq_);
    ++r.counts["watchdog_resets"];
  }
  if (ftrim_pending_) {
    d += at_ftrim(seq_);  // on the ground before take-off (SDK 6.6: flat trim when landed)
    ftrim_pending_ = false;
    ++r.counts["sent_ftrim"];
  }
  d += at_ref(seq_, ref_bits(now, r));
  // The command's age is judged here, by the sender, so that the drone hovers on time even
  // when the callbacks that would bring a new command are held up.
  const bool fresh = policy_.fresh(now);
  if (policy_.became_stale(now)) {
    ++r.counts["hover_timeouts"];
    r.statuses.push_back(
        {L::kWarning, "hover_no_command", "no velocity command within the timeout: hovering"});
  }
  const Pcmd p = fresh && !link_lost_ ? to_pcmd(policy_.command(), lim_) : Pcmd{};
  d += at_pcmd(seq_, p);
  d += config_.step(seq_, now, state_, last_nav_);
  return d;
}

void ArDrone2::send_at(Context& ctx) {
  if (!at_sock_.is_open()) return;
  Reports r;
  std::string d;
  {
    std::lock_guard<std::mutex> lock(link_mu_);
    d = compose_at(link_now(ctx), r);
  }
  ++r.counts[at_sock_.send_to(drone_ip_, at_port_, d) ? "at_sent" : "send_failed"];
  report(ctx, r);
}

void ArDrone2::sender_tick(Nanos now) {
  // One datagram per tick, composed from the newest state under the lock and sent after it:
  // the thread is the only sender while it runs, so send order is numbering order.
  std::unique_lock<std::mutex> lock(link_mu_);
  const std::string d = compose_at(now, pending_);
  lock.unlock();
  const bool sent = at_sock_.send_to(drone_ip_, at_port_, d);
  lock.lock();
  ++pending_.counts[sent ? "at_sent" : "send_failed"];
}

void ArDrone2::on_command(Context& ctx, const msg::VelocityCommand& c) {
  using O = drivers::FlightPolicy::Outcome;
  const Nanos now = link_now(ctx);
  O o;
  {
    std::lock_guard<std::mutex> lock(link_mu_);
    o = policy_.on_command(c, now, connected_ && !link_lost_);
    switch (o) {
      case O::kNone:
      case O::kDroppedNan:
      case O::kTakeOffRefusedBattery:
      case O::kDroppedNotConnected:
        break;
      case O::kEmergency:
        want_emergency_ = !drone_emergency_;  // already in emergency: the bit would leave it
        emergency_since_ = now;
        want_fly_ = false;
        break;
      case O::kTakeOff:
        if (!want_fly_ && !(state_ & state_bit::kFlying)) ftrim_pending_ = true;
        want_fly_ = true;
        want_emergency_ = false;
        break;
      case O::kLand:
        want_fly_ = false;
        break;
    }
  }
  if (o == O::kNone) return;
  ctx.count(drivers::FlightPolicy::counter(o));
  if (o == O::kDroppedNan)
    ctx.log().warn("ar_drone2: command with NaN/inf dropped");
  else if (o == O::kTakeOffRefusedBattery)
    ctx.log().warn("ar_drone2: take-off refused, battery low");
  else if (o == O::kDroppedNotConnected)
    ctx.log().warn("ar_drone2: take-off dropped, no navdata from the drone");
}

void ArDrone2::process(Context& ctx) {
  const auto trig = ctx.trigger();
  if (trig == "poll") {
    poll(ctx);
  } else if (trig == "at") {
    send_at(ctx);
  } else if (auto c = ctx.input<msg::VelocityCommand>("cmd")) {
    on_command(ctx, *c);
  }
}

}  // namespace dfg::ar_drone2

DFG_NODE(dfg::ar_drone2::ArDrone2, "ar_drone2")
