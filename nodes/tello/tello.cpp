#include "tello.hpp"

#include <fmt/format.h>
#include <spdlog/logger.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "dfg_drivers/camera_calibration.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/scalar.hpp"

namespace dfg::tello {

void Tello::declare(Contract& c) {
  c.doc(
      "DJI/Ryze Tello over SDK 2.0 (UDP): state as navdata, velocity commands as rc at a steady "
      "rate, take-off/land/emergency; H.264 video decoded into images with the calibration's "
      "camera model");
  c.input<msg::VelocityCommand>("cmd", "velocity command in Q (x front, y left, z up) with actions")
      .make_optional();
  c.output<msg::Imu>(
      "imu",
      "navdata (kind navdata): angles (rad) and velocities (m/s) in Q, stamp = receive time");
  c.output<msg::Scalar>("battery", "battery percent, with every state datagram");
  c.output<msg::Scalar>("height", "height (m) from the state's h field, with every state datagram");
  c.output<msg::Image>("image",
                       "camera frames (gray8 or bgr8, 960x720 times image_scale), camera model "
                       "from `calibration`, "
                       "stamp = receive time of the frame's first datagram (the imu's clock)");
  c.output<msg::ControllerState>(
      "status",
      "connected, link lost/restored, video lost/restored, calibration mismatch, hover on "
      "command timeout, battery low");
  c.param<std::string>("drone_ip", "192.168.10.1", "the Tello's address");
  c.param<int>("command_port", 8889, "the Tello's command port").range(1, 65535);
  c.param<std::string>("bind_ip", "0.0.0.0", "local address the sockets bind to");
  c.param<int>("local_command_port", 0,
               "local port of the command socket (replies come back here); 0: any")
      .range(0, 65535);
  c.param<int>("state_port", 8890, "local port the Tello sends its state to").range(1, 65535);
  c.param<double>("rc_rate_hz", 20.0, "rate of the rc command").range(1.0, 100.0);
  c.param<double>("poll_rate_hz", 100.0,
                  "how often the sockets are read (sets the state stamp resolution)")
      .range(1.0, 10000.0);
  c.param<double>("handshake_retry_s", 1.0,
                  "resend 'command' until the Tello answers ok, this often (s)")
      .range(0.01, 60.0);
  c.param<double>("cmd_timeout_s", 0.5, "no velocity command for this long: rc 0 0 0 0 (hover)")
      .range(0.01, 60.0);
  c.param<double>("link_timeout_s", 1.0, "no state datagram for this long: link lost")
      .range(0.05, 60.0);
  c.param<int>("battery_land_percent", 15, "land when the battery falls below this (0: never)")
      .range(0, 100);
  c.param<double>("max_speed_xy", 1.0, "horizontal speed that maps to stick 100 (m/s)")
      .range(0.01, 20.0);
  c.param<double>("max_speed_z", 1.0, "vertical speed that maps to stick 100 (m/s)")
      .range(0.01, 20.0);
  c.param<double>("max_yaw_rate_deg", 100.0, "yaw rate that maps to stick 100 (deg/s)")
      .range(1.0, 1000.0);
  c.param<bool>("land_on_stop", true,
                "when the graph stops: rc 0 0 0 0 and land (false: only rc 0 0 0 0)");
  c.param<double>("velocity_unit_m", 0.1, "metres per unit of vgx/vgy/vgz (0.1: dm/s)")
      .range(1e-4, 10.0);
  c.param<bool>("video", true, "send streamon, decode the H.264 stream, publish `image`");
  c.param<int>("video_port", 11111, "local port the Tello sends its video to").range(1, 65535);
  c.param<double>("video_timeout_s", 1.0,
                  "no video datagram for this long (after streamon): video lost, streamon resent")
      .range(0.05, 60.0);
  c.param("encoding", "gray", "image encoding: gray (what SIFT uses) or bgr")
      .one_of({"gray", "bgr"});
  c.param("calibration", "",
          "camera calibration file (OpenCV YAML, dfg-calibrate); relative: to the graph file's "
          "folder; empty: images carry no camera model (key_image_gate drops them)");
  c.param<double>("video_latency_s", 0.0,
                  "subtracted from the receive time of a frame (camera-to-datagram delay, if "
                  "measured)")
      .range(0.0, 5.0);
  c.param<double>("image_scale", 1.0,
                  "frames resized by this factor before publishing, intrinsics scaled with them "
                  "(e.g. 0.6667: 640x480, less work for SIFT)")
      .range(0.1, 1.0);
  c.param("record_video", "",
          "also write the raw H.264 stream to this file (e.g. a chessboard video for "
          "dfg-calibrate); empty: no recording");
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"battery_land",
                           "dropped_calibration_size",
                           "dropped_malformed_state",
                           "dropped_nan_command",
                           "dropped_not_connected",
                           "handshakes_sent",
                           "hover_timeouts",
                           "link_lost",
                           "rc_sent",
                           "replies_ok",
                           "replies_other",
                           "send_failed",
                           "sent_emergency",
                           "sent_land",
                           "sent_takeoff",
                           "socket_failed",
                           "streamon_sent",
                           "takeoff_refused_battery",
                           "video_datagrams",
                           "video_decode_errors",
                           "video_frames",
                           "video_frames_same_poll",
                           "video_frames_skipped",
                           "video_lost"})
    c.counter(name);
}

Tello::Tello(const Params& p, const NodeEnv& env)
    : drone_ip_(p.get<std::string>("drone_ip")),
      bind_ip_(p.get<std::string>("bind_ip")),
      command_port_(p.get<int>("command_port")),
      local_command_port_(p.get<int>("local_command_port")),
      state_port_(p.get<int>("state_port")),
      rc_rate_hz_(p.get<double>("rc_rate_hz")),
      poll_rate_hz_(p.get<double>("poll_rate_hz")),
      handshake_retry_(from_seconds(p.get<double>("handshake_retry_s"))),
      link_timeout_(from_seconds(p.get<double>("link_timeout_s"))),
      velocity_unit_(p.get<double>("velocity_unit_m")),
      land_on_stop_(p.get<bool>("land_on_stop")),
      policy_({from_seconds(p.get<double>("cmd_timeout_s")), p.get<int>("battery_land_percent")}) {
  lim_.max_speed_xy = p.get<double>("max_speed_xy");
  lim_.max_speed_z = p.get<double>("max_speed_z");
  lim_.max_yaw_rate = p.get<double>("max_yaw_rate_deg") * M_PI / 180.0;
  if (p.get<bool>("video")) {
    TelloVideo::Settings v;
    v.bind_ip = bind_ip_;
    v.port = p.get<int>("video_port");
    v.gray = p.get<std::string>("encoding") == "gray";
    v.latency = from_seconds(p.get<double>("video_latency_s"));
    v.frame_id = "camera";
    v.record_path = p.get<std::string>("record_video");
    v.scale = p.get<double>("image_scale");
    const std::string calibration = p.get<std::string>("calibration");
    if (!calibration.empty()) {
      // relative: the graph file's folder, then the working directory (the error lists both)
      v.calibration = drivers::read_camera_calibration(calibration, env);
    }
    video_ = std::make_unique<TelloVideo>(std::move(v));
    video_timeout_ = from_seconds(p.get<double>("video_timeout_s"));
  }
}

void Tello::status(Context& ctx, msg::ControllerState::Level level, const std::string& state,
                   const std::string& reason) {
  msg::ControllerState s;
  s.stamp = ctx.now();
  s.level = level;
  s.state = state;
  s.reason = reason;
  ctx.publish("status", s);
}

bool Tello::send(Context& ctx, const std::string& text) {
  if (cmd_sock_.send_to(drone_ip_, command_port_, text)) return true;
  ctx.count("send_failed");
  return false;
}

void Tello::start(Context& ctx) {
  using L = msg::ControllerState::Level;
  std::string e = cmd_sock_.open(bind_ip_, local_command_port_);
  if (e.empty()) e = state_sock_.open(bind_ip_, state_port_);
  if (e.empty() && video_) e = video_->open();
  if (!e.empty()) {
    ctx.log().error("tello: {}", e);
    ctx.count("socket_failed");
    status(ctx, L::kAlert, "socket_failed", e);
  }
  next_handshake_ = ctx.now();
  ctx.every("poll", std::max<Nanos>(1, from_seconds(1.0 / poll_rate_hz_)));
  ctx.every("rc", std::max<Nanos>(1, from_seconds(1.0 / rc_rate_hz_)));
  poll(ctx);  // the first 'command' goes out at once
}

void Tello::stop(Context& ctx) {
  if (connected_) {  // the graph ends (Ctrl-C): never leave the drone on its last command
    send(ctx, Rc{}.text());
    if (land_on_stop_) {
      send(ctx, "land");
      ctx.count("sent_land");
    }
  }
  cmd_sock_.close();
  state_sock_.close();
  if (video_) video_->close();
}

void Tello::on_state(Context& ctx, const std::string& text) {
  using L = msg::ControllerState::Level;
  std::string err;
  auto s = parse_state(text, &err);
  if (!s) {
    ctx.count("dropped_malformed_state");
    ctx.log().warn("tello: malformed state datagram dropped ({})", err);
    return;
  }
  const Nanos t = ctx.now();
  last_state_ = t;
  if (link_lost_) {
    link_lost_ = false;
    status(ctx, L::kInfo, "link_restored", "state datagrams arrive again");
  }
  constexpr double kDeg = M_PI / 180.0;
  msg::Imu m;
  m.stamp = t;
  m.kind = msg::Imu::Kind::kNavdata;
  // Tello: x front, y right, z down (pitch nose-up, roll right-down, yaw clockwise positive);
  // Q: x front, y left, z up
  m.rot_x = s->roll_deg * kDeg;
  m.rot_y = -s->pitch_deg * kDeg;
  m.rot_z = -s->yaw_deg * kDeg;
  m.v_x = s->vgx * velocity_unit_;
  m.v_y = -s->vgy * velocity_unit_;
  m.v_z = -s->vgz * velocity_unit_;
  ctx.publish("imu", m);
  msg::Scalar b;
  b.stamp = t;
  b.value = s->battery;
  ctx.publish("battery", b);
  msg::Scalar h;
  h.stamp = t;
  h.value = s->height_cm * 0.01;
  ctx.publish("height", h);
  if (policy_.battery_says_land(s->battery)) {
    ctx.count("battery_land");
    ctx.log().warn("tello: battery {}% below {}%: landing", s->battery,
                   policy_.battery_land_percent());
    send(ctx, "land");
    status(ctx, L::kAlert, "battery_low",
           "battery " + std::to_string(s->battery) + "% below " +
               std::to_string(policy_.battery_land_percent()) + "%: landing");
  }
}

void Tello::poll(Context& ctx) {
  using L = msg::ControllerState::Level;
  const Nanos now = ctx.now();
  while (auto r = cmd_sock_.receive()) {
    std::string t = *r;
    while (!t.empty() && (t.back() == '\r' || t.back() == '\n' || t.back() == ' ')) t.pop_back();
    if (t == "ok") {
      ctx.count("replies_ok");
      if (!connected_) {
        connected_ = true;
        connected_at_ = now;
        status(ctx, L::kInfo, "connected", "SDK mode entered (command: ok)");
      }
    } else {
      ctx.count("replies_other");
      ctx.log().warn("tello: reply '{}'", t);
    }
  }
  while (auto s = state_sock_.receive()) on_state(ctx, *s);
  if (video_) poll_video(ctx);
  if (!connected_ && cmd_sock_.is_open() && now >= next_handshake_) {
    send(ctx, "command");
    ctx.count("handshakes_sent");
    next_handshake_ = now + handshake_retry_;
  }
  if (connected_ && !link_lost_) {
    const Nanos since = last_state_ >= 0 ? last_state_ : connected_at_;
    if (now - since > link_timeout_) {
      link_lost_ = true;
      ctx.count("link_lost");
      ctx.log().warn("tello: no state for {:.2f} s: link lost", to_seconds(now - since));
      status(ctx, L::kAlert, "link_lost",
             fmt::format("no state datagram for more than {:.2f} s", to_seconds(link_timeout_)));
    }
  }
}

void Tello::poll_video(Context& ctx) {
  using L = msg::ControllerState::Level;
  const Nanos now = ctx.now();
  std::vector<msg::Image> images;
  const int datagrams = video_->poll(now, images);
  if (datagrams > 0) {
    ctx.count("video_datagrams", datagrams);
    last_video_ = now;
    if (video_lost_) {
      video_lost_ = false;
      status(ctx, L::kInfo, "video_restored", "video datagrams arrive again");
    }
  }
  for (const auto& im : images) ctx.publish("image", im);
  if (!images.empty()) ctx.count("video_frames", static_cast<std::int64_t>(images.size()));
  // Damage in the stream (lost datagrams on Wi-Fi): counted, logged per poll, not per frame.
  if (video_->decode_errors() > decode_errors_) {
    const auto n = video_->decode_errors() - decode_errors_;
    decode_errors_ = video_->decode_errors();
    ctx.count("video_decode_errors", static_cast<std::int64_t>(n));
    ctx.log().warn("tello: {} damaged video frame(s) dropped (lost datagrams?)", n);
  }
  if (video_->frames_skipped() > frames_skipped_) {
    ctx.count("video_frames_skipped",
              static_cast<std::int64_t>(video_->frames_skipped() - frames_skipped_));
    frames_skipped_ = video_->frames_skipped();
  }
  if (video_->bunched() > bunched_) {
    ctx.count("video_frames_same_poll", static_cast<std::int64_t>(video_->bunched() - bunched_));
    bunched_ = video_->bunched();
  }
  if (video_->dropped_size() > dropped_size_) {
    if (dropped_size_ == 0) {
      ctx.log().error("tello: video frames dropped: {}", video_->size_error());
      status(ctx, L::kAlert, "calibration_mismatch", video_->size_error());
    }
    ctx.count("dropped_calibration_size",
              static_cast<std::int64_t>(video_->dropped_size() - dropped_size_));
    dropped_size_ = video_->dropped_size();
  }
  if (!connected_ || !video_->is_open()) return;
  // streamon once connected; again while no video arrives (the datagram or its effect was lost,
  // or the Tello restarted its stream).
  if (streamon_at_ < 0 || (video_lost_ && now - streamon_at_ >= handshake_retry_)) {
    if (send(ctx, "streamon")) ctx.count("streamon_sent");
    streamon_at_ = now;
  }
  if (!video_lost_) {
    const Nanos since = last_video_ >= 0 ? last_video_ : streamon_at_;
    if (now - since > video_timeout_) {
      video_lost_ = true;
      ctx.count("video_lost");
      ctx.log().warn("tello: no video for {:.2f} s: video lost", to_seconds(now - since));
      status(ctx, L::kAlert, "video_lost",
             fmt::format("no video datagram for more than {:.2f} s", to_seconds(video_timeout_)));
    }
  }
}

void Tello::send_rc(Context& ctx) {
  using L = msg::ControllerState::Level;
  if (!connected_) return;
  const bool fresh = policy_.fresh(ctx.now());
  if (policy_.became_stale(ctx.now())) {
    ctx.count("hover_timeouts");
    status(ctx, L::kWarning, "hover_no_command",
           "no velocity command within the timeout: hovering");
  }
  const Rc rc = fresh ? to_rc(policy_.command(), lim_) : Rc{};
  if (send(ctx, rc.text())) ctx.count("rc_sent");
}

void Tello::on_command(Context& ctx, const msg::VelocityCommand& c) {
  using O = drivers::FlightPolicy::Outcome;
  const O o = policy_.on_command(c, ctx.now(), connected_);
  switch (o) {
    case O::kNone:
      return;
    case O::kDroppedNan:
      ctx.count(drivers::FlightPolicy::counter(o));
      ctx.log().warn("tello: command with NaN/inf dropped");
      return;
    case O::kTakeOffRefusedBattery:
      ctx.count(drivers::FlightPolicy::counter(o));
      ctx.log().warn("tello: take-off refused, battery low");
      return;
    case O::kDroppedNotConnected:
      ctx.count(drivers::FlightPolicy::counter(o));
      ctx.log().warn("tello: 'takeoff' dropped, not connected");
      return;
    case O::kTakeOff:
    case O::kLand:
    case O::kEmergency:
      break;
  }
  const char* text = o == O::kTakeOff ? "takeoff" : o == O::kLand ? "land" : "emergency";
  if (o == O::kLand && !connected_) {  // the SDK has no link to send it on; emergency is tried
    ctx.count("dropped_not_connected");
    ctx.log().warn("tello: 'land' dropped, not connected");
    return;
  }
  send(ctx, text);
  ctx.count(drivers::FlightPolicy::counter(o));
}

void Tello::process(Context& ctx) {
  const auto trig = ctx.trigger();
  if (trig == "poll") {
    poll(ctx);
  } else if (trig == "rc") {
    send_rc(ctx);
  } else if (auto c = ctx.input<msg::VelocityCommand>("cmd")) {
    on_command(ctx, *c);
  }
}

}  // namespace dfg::tello

DFG_NODE(dfg::tello::Tello, "tello")
