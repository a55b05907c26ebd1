#pragma once
// The executor: node strands on a thread pool (live) or a discrete-event loop (deterministic).
//
// Per node instance (NodeRt):
//   mu    guards its input queues, due timers and `scheduled`; held only briefly.
//   exec  held while any callback of the node runs (process, start, stop, a service handler),
//         which is what serializes a node: a service call from another node takes it too.
// A node is `scheduled` while it sits in the ready queue or runs; whoever makes it runnable
// and finds it unscheduled enqueues it, so every message costs at most one wake-up.
//
// The executor's parts: executor.cpp (building, message flow, service calls, run control and
// the public Executor), live_scheduler.cpp (thread pool and timer thread),
// deterministic_scheduler.cpp (discrete-event loop in simulated time), node_context.cpp (what a
// node's callbacks see), trace_writer.cpp and metrics_format.cpp (the outputs).
#include <spdlog/logger.h>
#include <spdlog/sinks/sink.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <queue>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "executor/trace_writer.hpp"

namespace dfg::detail {

using SteadyClock = std::chrono::steady_clock;

inline Nanos wall_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
inline Nanos steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now().time_since_epoch())
      .count();
}

struct NodeRt;

struct ExecutorCore {
  // ---- per node --------------------------------------------------------------------------
  const GraphSpec& graph;
  const Catalog& catalog;
  RunOptions options;
  ClockKind clock_kind;
  std::shared_ptr<spdlog::sinks::sink> sink;
  std::shared_ptr<spdlog::logger> log;
  std::vector<std::unique_ptr<NodeRt>> nodes;
  std::map<std::string, NodeRt*> by_id;
  bool built = false;

  // ---- run state -------------------------------------------------------------------------
  std::atomic<bool> stop_requested{false};
  std::atomic<bool> draining{false};
  std::atomic<bool> running{false};
  std::mutex state_mu;
  std::condition_variable state_cv;
  std::string stop_reason, failure;
  Nanos run_start_steady = 0;

  // live: ready queue and workers
  std::mutex ready_mu;
  std::condition_variable ready_cv;
  std::deque<NodeRt*> ready;
  // Set when the workers must end: after the drain (or its timeout). A worker ends after the
  // callback it is in; what is still queued then is counted at the end (InputSet::discard_left).
  std::atomic<bool> workers_stop{false};
  std::vector<std::thread> workers;
  // Set by the monitor once the sources are done (or the drain began): only then does it wait
  // for idleness, and only then does a worker that goes idle wake it. Before, it polls every
  // 20 ms; a wake-up per callback would put a futex call and a third thread on the critical
  // path of every hop (measured: one hop 8.1 us with it, test/bench/messaging_bench.cpp).
  std::atomic<bool> watching_idle{false};
  // live: timer thread
  struct TimerEntry {
    Nanos due_steady;
    std::uint64_t order;
    NodeRt* node;
    int timer;
    std::uint64_t generation;
    bool operator>(const TimerEntry& o) const {
      return due_steady != o.due_steady ? due_steady > o.due_steady : order > o.order;
    }
  };
  std::mutex timer_mu;
  std::condition_variable timer_cv;
  std::priority_queue<TimerEntry, std::vector<TimerEntry>, std::greater<>> timer_queue;
  std::uint64_t timer_order = 0;
  bool timer_stop = false;
  std::thread timer_thread;
  // the watchdog thread (only when a node has `watchdog:`), for both clocks
  std::mutex watch_stop_mu;
  std::condition_variable watch_stop_cv;
  bool watch_stop = false;
  std::thread watchdog_thread;
  void watchdog_loop();

  // deterministic: event queue
  struct Event {
    enum Kind { kDeliver, kTimer, kWake } kind;
    Nanos t;
    std::uint64_t order;
    NodeRt* node;
    int index;  // input (deliver) or timer
    std::uint64_t generation;
    MessagePtr msg;
    bool operator>(const Event& o) const { return t != o.t ? t > o.t : order > o.order; }
  };
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events;
  std::uint64_t event_order = 0;
  std::size_t pending_message_events = 0;  // deliveries and wakes (timers excluded)
  void push_event(Event e) {
    e.order = event_order++;
    if (e.kind != Event::kTimer) ++pending_message_events;
    events.push(std::move(e));
  }
  Nanos sim_now = 0;
  std::mutex inject_mu;
  std::vector<std::tuple<NodeRt*, int, MessagePtr>> injected;

  // trace (--trace): one span per callback, written at the end of the run
  bool tracing = false;
  TraceWriter trace;

  // taps registered before run
  std::vector<std::tuple<std::string, std::string, std::function<void(const MessagePtr&)>>>
      pending_taps;

  ExecutorCore(const GraphSpec& g, const Catalog& c, RunOptions o);
  ~ExecutorCore();  // where NodeRt is complete

  Nanos now() const { return clock_kind == ClockKind::kDeterministic ? sim_now : wall_now(); }
  bool deterministic() const { return clock_kind == ClockKind::kDeterministic; }

  void build();
  RunResult run();
  void fail(const std::string& what);
  void request_stop(const std::string& reason);
  CallResult<Message> call_local(NodeRt& server, const ServiceSpec& service, MessagePtr request,
                                 Nanos timeout);

  // scheduling (run_one, deliver, emit, arm_timer: executor.cpp; maybe_schedule, the loops and
  // run_live: live_scheduler.cpp; run_deterministic: deterministic_scheduler.cpp)
  void maybe_schedule(NodeRt* n);
  bool run_one(NodeRt* n, int tid);
  void deliver(NodeRt* to, int input, MessagePtr msg);
  void emit(NodeRt* from, int output, const MessagePtr& msg);
  void arm_timer(NodeRt* n, int timer);
  bool idle();
  bool sources_done();
  bool any_timer_active();
  void stop_all_timers();
  void run_live(RunResult& result);
  void run_deterministic(RunResult& result);
  void worker_loop(int tid);
  void timer_loop();
  void write_trace();
  NodeMetrics node_metrics(NodeRt& n);
  std::vector<NodeMetrics> collect_metrics();  // at the end of the run
  std::vector<NodeMetrics> metrics_now();      // during it (Executor::metrics_now)

  // metrics_now(): the nodes exist once run() has built them; each node's last figures
  std::atomic<bool> nodes_built{false};
  std::mutex snapshot_mu;
  std::vector<NodeMetrics> snapshot;
};

}  // namespace dfg::detail
