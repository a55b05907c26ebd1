#pragma once
// ar_drone2: the Parrot AR.Drone 2.0 (the thesis' drone, 6.1) as a dfg node: navdata in (UDP
// 5554), AT commands out (UDP 5556), H.264 video in (TCP 5555, PaVE framing).
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "at_commands.hpp"
#include "config_session.hpp"
#include "dfg/msg/control.hpp"
#include "dfg/msg/image.hpp"
#include "dfg/node.hpp"
#include "dfg_drivers/sockets.hpp"
#include "navdata.hpp"
#include "pave.hpp"

#include "dfg_drivers/camera_calibration.hpp"

namespace dfg::drivers {
class H264Decoder;
}

namespace dfg::ar_drone2 {

class ArDrone2 final : public Node {
 public:
  static void declare(Contract& c);
  explicit ArDrone2(const Params& p);
  ~ArDrone2() override;
  void start(Context& ctx) override;
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

 private:
  void poll(Context& ctx);
  void poll_video(Context& ctx);
  void send_at(Context& ctx);
  std::uint32_t ref_bits(Context& ctx);
  void on_command(Context& ctx, const msg::VelocityCommand& c);
  void on_navdata(Context& ctx, const std::string& d);
  void on_video_frame(Context& ctx, const PaveFrame& f, Nanos stamp);
  void publish_frames(Context& ctx);
  void status(Context& ctx, msg::ControllerState::Level level, const std::string& state,
              const std::string& reason);

  // parameters
  std::string drone_ip_, bind_ip_;
  int navdata_port_, at_port_, video_port_, navdata_local_port_, at_local_port_;
  Nanos at_period_, poll_period_, wakeup_retry_, cmd_timeout_, link_timeout_, video_retry_,
      emergency_max_;
  int battery_land_;
  double altitude_unit_;
  bool land_on_stop_, video_enabled_, gray_;
  PcmdLimits lim_;
  std::string record_path_;
  std::optional<drivers::CameraCalibration> calibration_;  ///< from the calibration file

  // link
  drivers::UdpSocket nav_sock_, at_sock_;
  AtSequence seq_;
  ConfigSession config_;
  Nanos next_wakeup_ = 0;
  Nanos last_nav_ = -1;      ///< receive time of the newest valid navdata (-1: none yet)
  std::uint32_t state_ = 0;  ///< its state word
  std::int64_t last_nav_seq_ = -1;
  bool connected_ = false, link_lost_ = false, drone_emergency_ = false;

  // flight
  bool want_fly_ = false, want_emergency_ = false, ftrim_pending_ = false;
  Nanos emergency_since_ = 0;
  bool have_cmd_ = false, cmd_timed_out_ = true, battery_landed_ = false;
  msg::VelocityCommand last_cmd_;
  Nanos last_cmd_time_ = 0;

  // video
  drivers::TcpClient video_;
  Nanos next_video_try_ = 0;
  PaveDepacketizer pave_;
  std::unique_ptr<drivers::H264Decoder> decoder_;
  std::uint16_t display_w_ = 0, display_h_ = 0;
  std::ofstream record_;
  int model_w_ = -1, model_h_ = -1;        ///< frame size the camera model below is for
  std::optional<msg::CameraModel> model_;  ///< none: the calibration does not fit that size
  Nanos last_image_stamp_ = -1;
  Nanos last_video_read_ = -1;  ///< time of the last read that brought video bytes
};

/// Reads a calibration file and checks that it fits dfg.msg.Image's camera model (throws
/// std::runtime_error naming the file when it is unusable, has a skew, or has distortion terms
/// beyond k1 k2 p1 p2 k3).
drivers::CameraCalibration load_calibration(const std::string& path);

}  // namespace dfg::ar_drone2
