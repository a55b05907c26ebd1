#pragma once
// ar_drone2: the Parrot AR.Drone 2.0 (the thesis' drone, 6.1) as a dfg node: navdata in (UDP
// 5554), AT commands out (UDP 5556), H.264 video in (TCP 5555, PaVE framing).
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "at_commands.hpp"
#include "config_session.hpp"
#include "dfg/node.hpp"
#include "dfg/node_env.hpp"
#include "dfg_drivers/flight_policy.hpp"
#include "dfg_drivers/periodic_thread.hpp"
#include "dfg_drivers/sockets.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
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
  ArDrone2(const Params& p, const NodeEnv& env);
  ~ArDrone2() override;
  void start(Context& ctx) override;
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

 private:
  /// What composing an AT datagram asks the node to report. The sender thread has no Context:
  /// it collects these and the next poll() counts and publishes them.
  struct Reports {
    struct Status {
      msg::ControllerState::Level level;
      std::string state, reason;
    };
    std::map<std::string, std::int64_t> counts;
    std::vector<Status> statuses;
  };

  void poll(Context& ctx);
  void poll_video(Context& ctx);
  /// The time of the AT link (command and navdata ages, timeouts, the ACK handshake): the
  /// sender thread's CLOCK_MONOTONIC with at_sender: thread, the graph's clock with timer.
  Nanos link_now(Context& ctx) const;
  void send_at(Context& ctx);   ///< at_sender: timer, the "at" timer's callback
  void sender_tick(Nanos now);  ///< at_sender: thread, on the sender thread
  /// The next AT datagram (COMWDG, FTRIM, REF, PCMD, CONFIG step), numbered. Holds link_mu_.
  std::string compose_at(Nanos now, Reports& r);
  std::uint32_t ref_bits(Nanos now, Reports& r);  ///< holds link_mu_
  void report(Context& ctx, Reports& r);
  void drain_sender(Context& ctx);  ///< reports what the sender thread left in pending_
  void on_command(Context& ctx, const msg::VelocityCommand& c);
  void on_navdata(Context& ctx, const std::string& d);
  void on_video_frame(Context& ctx, const PaveFrame& f, Nanos stamp);
  void publish_frames(Context& ctx);
  void status(Context& ctx, msg::ControllerState::Level level, const std::string& state,
              const std::string& reason);

  // parameters
  std::string drone_ip_, bind_ip_;
  int navdata_port_, at_port_, video_port_, navdata_local_port_, at_local_port_;
  Nanos at_period_, poll_period_, wakeup_retry_, link_timeout_, video_retry_, emergency_max_;
  double altitude_unit_;
  bool land_on_stop_, video_enabled_, gray_;
  PcmdLimits lim_;
  std::string record_path_;
  std::optional<drivers::CameraCalibration> calibration_;  ///< from the calibration file

  bool at_thread_;  ///< at_sender: thread

  // The AT link and the flight wishes, shared by the callbacks and the AT sender (the sender
  // thread, or the "at" timer). Everything from link_mu_ to sender_ is guarded by link_mu_,
  // with one relaxation: a field only the callbacks write (state_, last_nav_, link_lost_,
  // drone_emergency_, want_fly_, policy_'s command) is written under the lock
  // but may be read by a callback without it. The lock is never held while publishing (a
  // blocking edge would stall the sender).
  std::mutex link_mu_;
  drivers::UdpSocket at_sock_;  ///< opened before the sender starts, closed after it stopped
  AtSequence seq_;
  ConfigSession config_;
  Nanos last_nav_ = -1;      ///< link time of the newest valid navdata (-1: none yet)
  std::uint32_t state_ = 0;  ///< its state word
  bool link_lost_ = false, drone_emergency_ = false;
  bool want_fly_ = false, want_emergency_ = false, ftrim_pending_ = false;
  Nanos emergency_since_ = 0;
  drivers::FlightPolicy policy_;  ///< command freshness (link time), battery landing, take-off
  Reports pending_;               ///< from the sender thread, for the next poll()
  drivers::PeriodicThread sender_;

  // navdata (callbacks only)
  drivers::UdpSocket nav_sock_;
  Nanos next_wakeup_ = 0;  ///< link time
  std::int64_t last_nav_seq_ = -1;
  bool connected_ = false;
  std::uint64_t reported_missed_ = 0;  ///< sender_.missed() already counted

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

/// Reads a calibration file (a relative path: the graph file's folder's, else the working
/// directory's) and checks that it fits dfg.msg.Image's camera model (throws std::runtime_error
/// naming the file, or every place looked at, when it is missing or unusable, has a skew, or
/// has distortion terms beyond k1 k2 p1 p2 k3).
drivers::CameraCalibration load_calibration(const std::string& path, const NodeEnv& env = {});

}  // namespace dfg::ar_drone2
