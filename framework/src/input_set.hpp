#pragma once
// InputSet: the input queues of one node instance and its sync groups, turning arriving
// messages into work items (one process() call each). Shared by the executor and the test
// harness so that both apply the same queue and sync semantics. Not thread-safe: the owner
// serializes access.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "dfg/contract.hpp"
#include "dfg/message.hpp"

namespace dfg::detail {

/// An input's deadline (graph file: `deadline: S` on the edge): the longest gap the consumer
/// expects between two messages. Shared by the executor and the test harness.
struct DeadlineWatch {
  std::optional<Nanos> deadline;
  Nanos last = 0;        ///< the last arrival, or the node's start
  bool counted = false;  ///< this gap was counted already
  void arrived(Nanos now) {
    last = now;
    counted = false;
  }
  /// Late now; `newly` is set the first time for one gap (the caller counts it).
  bool late(Nanos now, bool& newly) {
    newly = false;
    if (!deadline || now - last <= *deadline) return false;
    newly = !counted;
    counted = true;
    return true;
  }
};

struct WorkItem {
  int trigger = -1;              ///< input index that triggers (group's first input for groups)
  std::vector<MessagePtr> msgs;  ///< per input index; null where not part of this callback
};

class InputSet {
 public:
  /// `queues` has one entry per contract input (the graph's settings or the contract defaults).
  InputSet(const Contract& contract, std::vector<QueueSettings> queues);

  enum class Offer { kQueued, kQueuedDroppedOldest, kDroppedNewest, kLatestUpdated };
  Offer offer(int input, MessagePtr msg);

  /// Whether next() would produce a work item.
  bool ready() const;
  /// The arrival number of the oldest message that next() would consume (for fair ordering).
  std::uint64_t next_arrival() const;
  /// Takes the next work item, oldest arrival first. Returns false when nothing is ready.
  bool next(WorkItem& out);

  /// For `block` inputs: true when the queue holds `depth` or more messages.
  bool over_capacity(int input) const;
  bool has_block_inputs() const { return has_block_; }
  std::size_t queued() const;
  std::size_t size() const { return inputs_.size(); }

  std::int64_t received(int input) const { return inputs_[input].received; }
  std::int64_t dropped(int input) const { return inputs_[input].dropped; }
  std::int64_t unmatched(int input) const { return inputs_[input].unmatched; }
  std::int64_t left_at_stop(int input) const { return inputs_[input].left_at_stop; }
  const QueueSettings& settings(int input) const { return inputs_[input].settings; }
  /// A non-trigger member of a kLatest group: keeps only its newest message, never queues.
  bool latest_only(int input) const { return inputs_[input].latest_only; }
  /// The most messages the input's queue held at once (its high-water mark).
  std::int64_t max_queued(int input) const { return inputs_[input].max_queued; }
  void clear();
  /// At the end of a run: the messages still queued in exact-stamp groups (no partner came) are
  /// counted as unmatched and removed; returns how many.
  std::size_t discard_unmatched();
  /// At the end of a run, after discard_unmatched(): every message still queued (the drain
  /// timeout ended the run before it was processed) is counted as left at stop and removed, so
  /// that received = processed + dropped + unmatched + left at stop; returns how many.
  std::size_t discard_left();

 private:
  struct Queued {
    MessagePtr msg;
    std::uint64_t arrival;
  };
  struct Input {
    QueueSettings settings;
    std::deque<Queued> queue;
    MessagePtr latest;  // kLatest groups: non-trigger members
    int group = -1;     // index into groups_, -1: on its own
    bool latest_only = false;
    std::int64_t received = 0, dropped = 0, unmatched = 0, left_at_stop = 0, max_queued = 0;
  };
  struct Group {
    Sync policy;
    std::vector<int> members;  // first = trigger
  };
  void align_exact(Group& g);
  bool unit_ready(int unit) const;
  std::uint64_t unit_arrival(int unit) const;

  std::vector<Input> inputs_;
  std::vector<Group> groups_;
  // Units of work: an input on its own (>= 0) or a group (-(g + 1)).
  std::vector<int> units_;
  std::uint64_t arrivals_ = 0;
  bool has_block_ = false;
};

}  // namespace dfg::detail
