#pragma once
// A node instance's run-time state inside the executor (see executor_core.hpp for the locks).
#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "dfg/executor.hpp"
#include "dfg/node.hpp"
#include "executor/strand.hpp"
#include "histogram.hpp"
#include "input_set.hpp"

namespace dfg::detail {

struct ExecutorCore;
struct NodeRt;

struct Route {
  NodeRt* to;
  int input;
};

struct TimerRt {
  std::string name;
  Nanos next = 0;
  Nanos period = 0;  // 0: one-shot
  std::uint64_t generation = 0;
  bool active = false;
  bool pending = false;  // fired, waiting for the node to run it
};

struct Outgoing {  // deterministic runs: outputs held back by the latency model
  int output;
  MessagePtr msg;
};

struct NodeRt {
  ExecutorCore* ex = nullptr;
  const NodeSpec* spec = nullptr;
  const NodeType* type = nullptr;
  int index = 0;
  std::unique_ptr<Node> node;
  std::shared_ptr<spdlog::logger> logger;

  std::mutex mu;
  Strand exec;
  std::unique_ptr<detail::InputSet> inputs;  // guarded by mu
  bool scheduled = false;                    // guarded by mu
  std::vector<TimerRt> timers;               // guarded by mu
  std::deque<int> due;                       // guarded by mu
  std::atomic<bool> finished{false};

  std::vector<std::string> output_names;
  std::vector<std::vector<Route>> routes;                                 // per output
  std::vector<std::vector<std::function<void(const MessagePtr&)>>> taps;  // per output
  std::vector<std::uint64_t> seq;       // per output, strand-owned
  std::vector<std::int64_t> published;  // per output, strand-owned
  // block-policy backpressure: consumers' (input) fullness, read by producers without locks
  std::unique_ptr<std::atomic<bool>[]> input_full;
  std::vector<std::pair<NodeRt*, int>> block_routes;  // my outputs that go to block inputs
  std::vector<std::vector<NodeRt*>> producers;        // per input: who feeds it
  std::vector<detail::DeadlineWatch> deadlines;       // per input, guarded by mu

  // clients: per client port, the server and its service
  struct Binding {
    NodeRt* server = nullptr;
    const ServiceSpec* service = nullptr;
    std::function<CallResult<Message>(MessagePtr, Nanos)> remote;  // a transport's proxy
  };
  std::vector<std::string> client_names;
  std::vector<Binding> bindings;

  // strand-owned state of the running callback
  detail::WorkItem item;  // the running callback's
  detail::WorkItem next;  // being taken from the queues (run_one only)
  std::string trigger;
  std::vector<Outgoing> outbox;  // deterministic + latency
  Nanos busy_until = 0;          // deterministic

  // metrics, strand-owned
  detail::Histogram hist;
  std::int64_t errors = 0;
  std::map<std::string, std::int64_t, std::less<>> counters;
  std::map<std::string, detail::Histogram, std::less<>> observed;  // Context::observe
  // Raised by the timer thread, which does not hold the strand (only `mu`): kept out of
  // `counters` (a race ThreadSanitizer found between a timer overrun and the node's own count()),
  // merged into them as "timer_overrun" by collect_metrics().
  std::atomic<std::int64_t> timer_overruns{0};
  // watchdog (graph file `watchdog: S`): when the running callback began (steady ns, 0: none),
  // read by the watchdog thread; its trigger under watch_mu; expiries counted like overruns.
  std::atomic<Nanos> busy_since{0};
  std::atomic<bool> watchdog_fired{false};
  std::mutex watch_mu;
  std::string watch_trigger;
  std::atomic<std::int64_t> watchdog_expired{0};

  bool blocked_by_backpressure() const {
    for (const auto& [to, input] : block_routes)
      if (to->input_full[input].load(std::memory_order_acquire)) return true;
    return false;
  }
  // caller holds mu
  bool has_work_locked() const {
    if (blocked_by_backpressure()) return false;
    return !due.empty() || inputs->ready();
  }
  int output_index(std::string_view port) const {
    for (std::size_t i = 0; i < output_names.size(); ++i)
      if (output_names[i] == port) return static_cast<int>(i);
    return -1;
  }
  int input_index(std::string_view port) const {
    const auto& in = type->contract.inputs();
    for (std::size_t i = 0; i < in.size(); ++i)
      if (in[i].name == port) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace dfg::detail
