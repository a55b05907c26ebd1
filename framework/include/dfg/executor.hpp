#pragma once
// Executor: runs a validated graph.
//
// Live (wall clock): a thread pool sized to the machine; each node is a strand (its callbacks
// never overlap), different nodes run in parallel; timers follow the system clock.
//
// Deterministic: a discrete-event scheduler in simulated time. The clock moves to the next
// event only when nothing is runnable at the current time; callbacks run one at a time in a
// fixed order; a node's outputs are delayed by its latency model (graph file: `latency:`).
// Two runs of one graph on the same inputs produce identical outputs.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dfg/graph.hpp"
#include "dfg/message.hpp"
#include "dfg/plugin.hpp"
#include "dfg/service.hpp"

namespace spdlog::sinks {
class sink;
}

namespace dfg {

/// Advances the deterministic executors of a split graph's hosts (one process each) together,
/// one simulated instant at a time, so that a split run gives the results of the same graph in
/// one process. A transport implements it (framework/dds: HostLink::step_clock()); an executor
/// given one calls it between instants from its event loop.
class StepClock {
 public:
  static constexpr Nanos kNoEvent = INT64_MAX;
  virtual ~StepClock() = default;
  /// Called after the instant `done` (the run's start before the first) with this executor's
  /// earliest pending event (kNoEvent: none) and whether it has finished (sources done, nothing
  /// in flight). Hands the executor (Executor::inject) what the other hosts sent during `done`,
  /// then returns the next instant, the same on every host, or kNoEvent once every host has
  /// finished. Blocks until the other hosts have reported; throws std::runtime_error when one
  /// cannot be reached.
  virtual Nanos next_step(Nanos done, Nanos next_local, bool finished) = 0;
  /// This executor leaves the run (stopped, failed, duration reached): the others go on.
  virtual void leave() = 0;
};

struct RunOptions {
  std::optional<ClockKind> clock;  ///< overrides the graph file's clock
  std::optional<double> duration;  ///< seconds (wall or simulated); overrides the file's
  std::string trace_path;          ///< write Chrome trace-event JSON here when not empty
  int workers = 0;                 ///< live worker threads; 0: one per core
  double drain_timeout = 5.0;      ///< seconds to finish in-flight work after a stop request
  /// Run only the nodes of this host (graph `host:`); "" runs every node. Edges and service
  /// clients that cross to other hosts are left to a transport (tap, inject, bind_remote_client).
  std::string host;
  std::shared_ptr<spdlog::sinks::sink> log_sink;  ///< default: stderr
  /// Deterministic clock only: advance together with other hosts' executors (see StepClock).
  /// Not owned; must outlive run().
  StepClock* step_clock = nullptr;
};

struct PortMetrics {
  std::string port;
  std::int64_t received = 0;      ///< inputs: messages offered to the queue
  std::int64_t dropped = 0;       ///< inputs: lost to the queue policy
  std::int64_t unmatched = 0;     ///< inputs: dropped by exact-stamp sync (no partner)
  std::int64_t left_at_stop = 0;  ///< inputs: still queued when the run ended (drain timeout)
  std::int64_t max_queued = 0;    ///< inputs: the most messages the queue held at once
  int depth = 0;                  ///< inputs: the queue's depth (graph file or contract)
  std::string policy;  ///< inputs: drop_oldest, drop_newest, block; "latest" for a kLatest member
  std::int64_t published = 0;  ///< outputs
};

/// A distribution a node recorded with Context::observe.
struct ObservedMetrics {
  std::int64_t count = 0;
  Nanos p50 = 0, p90 = 0, p99 = 0, max = 0;
};

struct NodeMetrics {
  std::string id, type;
  std::vector<PortMetrics> inputs, outputs;
  std::int64_t callbacks = 0, errors = 0;
  Nanos p50 = 0, p90 = 0, p99 = 0, max = 0, total = 0;  ///< callback durations (wall time)
  std::map<std::string, std::int64_t> counters;         ///< Context::count
  std::map<std::string, ObservedMetrics> observed;      ///< Context::observe
};

struct RunResult {
  bool ok = true;
  std::string error;        ///< the failure that stopped the graph, if any
  std::string stop_reason;  ///< "sources finished", "duration", "stop requested", ...
  double wall_seconds = 0;
  Nanos end_time = 0;  ///< clock value at the end (simulated time in deterministic runs)
  std::vector<NodeMetrics> metrics;
};

/// A per-node metrics table for humans (messages in/out, drops, callback time percentiles).
std::string format_metrics(const std::vector<NodeMetrics>& metrics);

/// The same for programs: one JSON object with the run's outcome (ok, error, stop_reason,
/// wall_seconds, end_time_ns), `labels` as extra string members (graph, host, ...) and `nodes`,
/// one object per node (id, type, callbacks, errors, time_ns {p50, p90, p99, max, total},
/// inputs [{port, received, dropped, unmatched, max_queued, depth, policy}], outputs [{port,
/// published}], counters {name: value}, observed {name: {count, p50_ns, p90_ns, p99_ns,
/// max_ns}}). `dfg run --metrics FILE` writes it.
std::string format_metrics_json(const RunResult& result,
                                const std::map<std::string, std::string>& labels = {});

/// Keeps glibc malloc from returning large blocks to the kernel after every message
/// (docs/platform.md trap 3: ~25 ms per key-image cycle). Called by `dfg run`; call it in your own
/// program's main() when you embed the executor.
void tune_process_allocator();

class Executor {
 public:
  Executor(const GraphSpec& graph, const Catalog& catalog, RunOptions options = {});
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  /// Instantiates the nodes (throws std::runtime_error naming the node if a constructor
  /// throws), runs start(), then runs until the sources finish, the duration passes, a node
  /// fails under `on_error: stop`, or request_stop(). Then drains, calls stop(), returns.
  RunResult run();

  /// Asks a running graph to stop: sources stop, in-flight messages drain. Thread-safe.
  void request_stop(const std::string& reason = "stop requested");

  /// Calls `fn` with every message published on node/output (from the publishing thread;
  /// keep it short). Register before run(). For recorders, transports and tests.
  void tap(const std::string& node, const std::string& output,
           std::function<void(const MessagePtr&)> fn);

  /// Offers a message to node/input from outside the graph (transports, tests). Thread-safe.
  /// In deterministic runs it is delivered at the current simulated time.
  void inject(const std::string& node, const std::string& input, MessagePtr msg);

  /// Routes calls on node/client to `call` (a transport's proxy for a server on another host).
  void bind_remote_client(const std::string& node, const std::string& client,
                          std::function<CallResult<Message>(MessagePtr, Nanos)> call);

  /// Calls a service of a local node on its serialized context (a transport serving remote
  /// clients). Thread-safe; valid while run() is running.
  CallResult<Message> call_service(const std::string& node, const std::string& service,
                                   MessagePtr request, Nanos timeout);

  /// Whether `node` runs in this executor (false for other hosts' nodes).
  bool has_node(const std::string& node) const;

  /// The executor's clock: simulated time under the deterministic clock (the instant of the
  /// event being handled, so a tap sees the time its message is delivered), else wall time.
  Nanos now() const;

  /// The metrics so far, from any thread while run() runs (empty before it has built the
  /// nodes; after it returns, the figures at its end). Each node is read on its strand between
  /// two of its callbacks, so that the figures are consistent; a node that stays inside one
  /// callback for more than 20 ms keeps the figures of the previous call (zero at first), so
  /// that a slow or hung node never blocks the caller. `dfg run --metrics` writes them
  /// periodically.
  std::vector<NodeMetrics> metrics_now();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dfg
