#include "input_set.hpp"

#include <algorithm>
#include <limits>

namespace dfg::detail {

InputSet::InputSet(const Contract& contract, std::vector<QueueSettings> queues) {
  const auto& specs = contract.inputs();
  inputs_.resize(specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    inputs_[i].settings = i < queues.size() ? queues[i] : specs[i].queue;
    if (inputs_[i].settings.depth < 1) inputs_[i].settings.depth = 1;
    if (inputs_[i].settings.policy == QueuePolicy::kBlock) has_block_ = true;
  }
  auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < specs.size(); ++i)
      if (specs[i].name == name) return static_cast<int>(i);
    return -1;
  };
  for (const auto& g : contract.sync_groups()) {
    if (g.policy == Sync::kEach) continue;  // same as ungrouped
    Group group{g.policy, {}};
    for (const auto& name : g.inputs) {
      int idx = index_of(name);
      if (idx >= 0) group.members.push_back(idx);
    }
    if (group.members.empty()) continue;
    int gi = static_cast<int>(groups_.size());
    for (std::size_t k = 0; k < group.members.size(); ++k) {
      inputs_[group.members[k]].group = gi;
      inputs_[group.members[k]].latest_only = g.policy == Sync::kLatest && k > 0;
    }
    groups_.push_back(std::move(group));
    units_.push_back(-(gi + 1));
  }
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].group < 0) units_.push_back(static_cast<int>(i));
}

InputSet::Offer InputSet::offer(int input, MessagePtr msg) {
  Input& in = inputs_[input];
  ++in.received;
  if (in.latest_only) {
    in.latest = std::move(msg);
    return Offer::kLatestUpdated;
  }
  Offer result = Offer::kQueued;
  if (static_cast<int>(in.queue.size()) >= in.settings.depth) {
    switch (in.settings.policy) {
      case QueuePolicy::kDropOldest:
        in.queue.pop_front();
        ++in.dropped;
        result = Offer::kQueuedDroppedOldest;
        break;
      case QueuePolicy::kDropNewest:
        ++in.dropped;
        return Offer::kDroppedNewest;
      case QueuePolicy::kBlock:
        break;  // never drops; the executor holds the producer back (over_capacity)
    }
  }
  in.queue.push_back({std::move(msg), ++arrivals_});
  in.max_queued = std::max(in.max_queued, static_cast<std::int64_t>(in.queue.size()));
  if (in.group >= 0 && groups_[in.group].policy == Sync::kExactStamp)
    align_exact(groups_[in.group]);
  return result;
}

// Drops messages at the heads of an exact-stamp group that can no longer find partners: each
// queue is in arrival order, so a head older than another queue's head never will.
void InputSet::align_exact(Group& g) {
  for (;;) {
    Nanos newest = std::numeric_limits<Nanos>::min();
    for (int m : g.members) {
      if (inputs_[m].queue.empty()) return;
      newest = std::max(newest, inputs_[m].queue.front().msg->stamp);
    }
    bool dropped = false;
    for (int m : g.members) {
      auto& q = inputs_[m].queue;
      while (!q.empty() && q.front().msg->stamp < newest) {
        q.pop_front();
        ++inputs_[m].unmatched;
        dropped = true;
      }
    }
    if (!dropped) return;
  }
}

bool InputSet::unit_ready(int unit) const {
  if (unit >= 0) return !inputs_[unit].queue.empty();
  const Group& g = groups_[-unit - 1];
  if (g.policy == Sync::kLatest) return !inputs_[g.members.front()].queue.empty();
  Nanos stamp = 0;
  bool first = true;
  for (int m : g.members) {
    const auto& q = inputs_[m].queue;
    if (q.empty()) return false;
    if (first)
      stamp = q.front().msg->stamp;
    else if (q.front().msg->stamp != stamp)
      return false;
    first = false;
  }
  return true;
}

std::uint64_t InputSet::unit_arrival(int unit) const {
  if (unit >= 0) return inputs_[unit].queue.front().arrival;
  const Group& g = groups_[-unit - 1];
  if (g.policy == Sync::kLatest) return inputs_[g.members.front()].queue.front().arrival;
  std::uint64_t a = 0;  // a complete set is ready when its last member arrived
  for (int m : g.members) a = std::max(a, inputs_[m].queue.front().arrival);
  return a;
}

bool InputSet::ready() const {
  for (int u : units_)
    if (unit_ready(u)) return true;
  return false;
}

std::uint64_t InputSet::next_arrival() const {
  std::uint64_t best = std::numeric_limits<std::uint64_t>::max();
  for (int u : units_)
    if (unit_ready(u)) best = std::min(best, unit_arrival(u));
  return best;
}

bool InputSet::next(WorkItem& out) {
  int best = 0;
  std::uint64_t best_arrival = std::numeric_limits<std::uint64_t>::max();
  bool found = false;
  for (int u : units_) {
    if (!unit_ready(u)) continue;
    std::uint64_t a = unit_arrival(u);
    if (a < best_arrival) {
      best_arrival = a;
      best = u;
      found = true;
    }
  }
  if (!found) return false;
  out.msgs.resize(inputs_.size());
  std::fill(out.msgs.begin(), out.msgs.end(), nullptr);
  if (best >= 0) {
    out.trigger = best;
    out.msgs[best] = std::move(inputs_[best].queue.front().msg);
    inputs_[best].queue.pop_front();
    return true;
  }
  const Group& g = groups_[-best - 1];
  out.trigger = g.members.front();
  if (g.policy == Sync::kLatest) {
    auto& q = inputs_[out.trigger].queue;
    out.msgs[out.trigger] = std::move(q.front().msg);
    q.pop_front();
    for (std::size_t k = 1; k < g.members.size(); ++k)
      out.msgs[g.members[k]] = inputs_[g.members[k]].latest;
  } else {
    for (int m : g.members) {
      out.msgs[m] = std::move(inputs_[m].queue.front().msg);
      inputs_[m].queue.pop_front();
    }
    align_exact(groups_[-best - 1]);
  }
  return true;
}

bool InputSet::over_capacity(int input) const {
  const Input& in = inputs_[input];
  return in.settings.policy == QueuePolicy::kBlock &&
         static_cast<int>(in.queue.size()) >= in.settings.depth;
}

std::size_t InputSet::queued() const {
  std::size_t n = 0;
  for (const auto& in : inputs_) n += in.queue.size();
  return n;
}

std::size_t InputSet::discard_unmatched() {
  std::size_t n = 0;
  for (auto& in : inputs_) {
    if (in.group < 0 || groups_[in.group].policy != Sync::kExactStamp || in.queue.empty()) continue;
    n += in.queue.size();
    in.unmatched += static_cast<std::int64_t>(in.queue.size());
    in.queue.clear();
  }
  return n;
}

std::size_t InputSet::discard_left() {
  std::size_t n = 0;
  for (auto& in : inputs_) {
    n += in.queue.size();
    in.left_at_stop += static_cast<std::int64_t>(in.queue.size());
    in.queue.clear();
  }
  return n;
}

void InputSet::clear() {
  for (auto& in : inputs_) {
    in.queue.clear();
    in.latest.reset();
  }
}

}  // namespace dfg::detail
