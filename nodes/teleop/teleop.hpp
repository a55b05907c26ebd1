#pragma once
// teleop: operator velocity commands for the assisted controller (thesis 5.2.2).
#include <termios.h>
#include <memory>
#include <string>
#include <vector>

#include "dfg/node.hpp"
#include "dfg_msg/control.hpp"
#include "operator_input.hpp"

namespace dfg::teleop {

class Teleop final : public Node {
 public:
  static void declare(Contract& c);
  explicit Teleop(const Params& p);
  ~Teleop() override;
  void start(Context& ctx) override;
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

 private:
  void open_input(Context& ctx);
  void close_input();
  void read_keyboard(Context& ctx);
  void read_joystick(Context& ctx);
  void apply(Context& ctx, Action a);
  void tick(Context& ctx);
  void show_state(Context& ctx, const msg::ControllerState& s);
  void play_sound(Context& ctx);
  void reap_players();

  std::string device_;
  std::string joystick_path_;
  int given_fd_;
  int alert_fd_;
  bool bell_;
  std::string alert_sound_;
  std::string sound_player_;
  std::vector<int> players_;  ///< pids of player processes not yet reaped
  double rate_hz_;
  double reopen_s_;
  KeyModel keys_;
  JoystickModel stick_;
  int fd_ = -1;
  bool own_fd_ = false;
  bool tty_raw_ = false;
  int saved_flags_ = -1;  ///< file status flags before O_NONBLOCK was added (restored at close)
  struct termios saved_ {};
  Nanos next_open_ = 0;
  msg::VelocityCommand::Action pending_ = msg::VelocityCommand::Action::kNone;
  unsigned char partial_[8] = {};  ///< joystick: bytes of an event split across reads
  std::size_t partial_n_ = 0;
};

}  // namespace dfg::teleop
