#pragma once
// The AT*CONFIG acknowledgement handshake (AR.Drone SDK 2.0 developer guide 6.5 and 7.1.2):
// send one AT*CONFIG, wait until navdata shows the command-ACK state bit, send AT*CTRL=<seq>,5,0
// (ACK_CONTROL_MODE) so that the drone clears the bit, wait until it is clear, then the next key.
// A key without an answer within the retry time is sent again (UDP may lose either side).
#include <string>
#include <utility>
#include <vector>

#include "at_commands.hpp"
#include "dfg/time.hpp"

namespace dfg::ar_drone2 {

class ConfigSession {
 public:
  using Item = std::pair<std::string, std::string>;  ///< key ("general:navdata_demo"), value

  ConfigSession(std::vector<Item> items, Nanos retry) : items_(std::move(items)), retry_(retry) {}

  /// Starts over from the first key (a rebooted drone forgot them all).
  void restart();
  /// Gives the AT line(s) to send now (possibly empty). `state` is the state word of the newest
  /// navdata packet and `state_time` when it arrived (< 0: none yet); only a packet that arrived
  /// after the last command was sent counts as its answer.
  std::string step(AtSequence& seq, Nanos now, std::uint32_t state, Nanos state_time);

  bool done() const { return next_ >= items_.size() && phase_ == Phase::kIdle; }
  std::size_t acknowledged() const { return acked_; }
  std::size_t retries() const { return retries_; }
  /// The key waiting for its acknowledgement ("" when none).
  std::string pending() const { return next_ < items_.size() ? items_[next_].first : ""; }

 private:
  enum class Phase { kIdle, kWaitAck, kWaitClear };
  std::vector<Item> items_;
  Nanos retry_;
  std::size_t next_ = 0;
  Phase phase_ = Phase::kIdle;
  Nanos sent_at_ = 0;
  bool clearing_only_ = false;  ///< a stale ACK bit is being cleared before the first key
  std::size_t acked_ = 0, retries_ = 0;
};

}  // namespace dfg::ar_drone2
