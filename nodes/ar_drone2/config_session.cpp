#include "config_session.hpp"

#include "navdata.hpp"

namespace dfg::ar_drone2 {

void ConfigSession::restart() {
  next_ = 0;
  phase_ = Phase::kIdle;
  clearing_only_ = false;
}

std::string ConfigSession::step(AtSequence& seq, Nanos now, std::uint32_t state, Nanos state_time) {
  if (state_time < 0) return {};  // no navdata yet: the ACK bit cannot be seen
  const bool answered = state_time > sent_at_;
  const bool ack = (state & state_bit::kCommandAck) != 0;
  switch (phase_) {
    case Phase::kIdle:
      if (next_ >= items_.size()) return {};
      if (ack) {  // left over from an earlier client or session: clear it first
        clearing_only_ = true;
        phase_ = Phase::kWaitClear;
        sent_at_ = now;
        return at_ctrl(seq, 5, 0);
      }
      phase_ = Phase::kWaitAck;
      sent_at_ = now;
      return at_config(seq, items_[next_].first, items_[next_].second);
    case Phase::kWaitAck:
      if (answered && ack) {
        ++acked_;
        phase_ = Phase::kWaitClear;
        sent_at_ = now;
        return at_ctrl(seq, 5, 0);
      }
      if (now - sent_at_ >= retry_) {
        ++retries_;
        sent_at_ = now;
        return at_config(seq, items_[next_].first, items_[next_].second);
      }
      return {};
    case Phase::kWaitClear:
      if (answered && !ack) {
        if (!clearing_only_) ++next_;
        clearing_only_ = false;
        phase_ = Phase::kIdle;
        return step(seq, now, state, state_time);  // the next key at once
      }
      if (now - sent_at_ >= retry_) {
        ++retries_;
        sent_at_ = now;
        return at_ctrl(seq, 5, 0);
      }
      return {};
  }
  return {};
}

}  // namespace dfg::ar_drone2
