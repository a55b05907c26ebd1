#pragma once
// tello: the DJI/Ryze Tello (SDK 2.0) as a drone: navdata in, velocity commands out.
#include <memory>
#include <string>

#include "dfg/node.hpp"
#include "dfg/node_env.hpp"
#include "dfg_drivers/flight_policy.hpp"
#include "dfg_drivers/sockets.hpp"
#include "dfg_msg/control.hpp"
#include "tello_protocol.hpp"
#include "tello_video.hpp"

namespace dfg::tello {

class Tello final : public Node {
 public:
  static void declare(Contract& c);
  Tello(const Params& p, const NodeEnv& env);
  void start(Context& ctx) override;
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

 private:
  void poll(Context& ctx);
  void send_rc(Context& ctx);
  void on_command(Context& ctx, const msg::VelocityCommand& c);
  void on_state(Context& ctx, const std::string& text);
  void poll_video(Context& ctx);
  bool send(Context& ctx, const std::string& text);
  void status(Context& ctx, msg::ControllerState::Level level, const std::string& state,
              const std::string& reason);

  std::string drone_ip_, bind_ip_;
  int command_port_, local_command_port_, state_port_;
  double rc_rate_hz_, poll_rate_hz_;
  Nanos handshake_retry_, link_timeout_;
  double velocity_unit_;
  bool land_on_stop_;
  RcLimits lim_;

  drivers::UdpSocket cmd_sock_, state_sock_;
  bool connected_ = false;
  Nanos next_handshake_ = 0;
  Nanos connected_at_ = 0;
  Nanos last_state_ = -1;
  bool link_lost_ = false;
  drivers::FlightPolicy policy_;  // command freshness, battery landing, take-off rules

  // Video (nullptr when the `video` parameter is off).
  std::unique_ptr<TelloVideo> video_;
  Nanos video_timeout_ = 0;
  Nanos streamon_at_ = -1;  // last `streamon` sent; -1: not yet
  Nanos last_video_ = -1;   // last video datagram
  bool video_lost_ = false;
  std::uint64_t decode_errors_ = 0, frames_skipped_ = 0, dropped_size_ = 0,
                bunched_ = 0;  // reported so far
};

}  // namespace dfg::tello
