// The executor: node strands on a thread pool (live) or a discrete-event loop (deterministic).
//
// Per node instance (NodeRt):
//   mu    guards its input queues, due timers and `scheduled`; held only briefly.
//   exec  held while any callback of the node runs (process, start, stop, a service handler),
//         which is what serializes a node: a service call from another node takes it too.
// A node is `scheduled` while it sits in the ready queue or runs; whoever makes it runnable
// and finds it unscheduled enqueues it, so every message costs at most one wake-up.
#include "dfg/executor.hpp"

#include <malloc.h>
#include <spdlog/logger.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <mutex>
#include <queue>
#include <sstream>
#include <thread>

#include "dfg/node.hpp"
#include "histogram.hpp"
#include "input_set.hpp"
#include "node_logger.hpp"

namespace dfg {

void tune_process_allocator() {
  // Image-sized blocks (hundreds of KB) would otherwise be mmap'ed and unmapped per message,
  // and the heap top trimmed after every free: both cost page faults on the next message.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

namespace {

using SteadyClock = std::chrono::steady_clock;

Nanos wall_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
Nanos steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now().time_since_epoch())
      .count();
}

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

struct TraceEvent {
  int node;
  std::string trigger;
  Nanos start, dur;  // wall, relative to run start
  Nanos sim;         // clock value when it ran
  int tid;
};

struct Outgoing {  // deterministic runs: outputs held back by the latency model
  int output;
  MessagePtr msg;
};

}  // namespace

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

  // trace
  bool tracing = false;
  std::mutex trace_mu;
  std::vector<TraceEvent> trace;

  // taps registered before run
  std::vector<std::tuple<std::string, std::string, std::function<void(const MessagePtr&)>>>
      pending_taps;

  ExecutorCore(const GraphSpec& g, const Catalog& c, RunOptions o)
      : graph(g), catalog(c), options(std::move(o)), clock_kind(options.clock.value_or(g.clock)) {
    sink = options.log_sink ? options.log_sink : detail::make_stderr_sink();
    log = detail::make_logger("dfg", sink);
    tracing = !options.trace_path.empty();
  }

  Nanos now() const { return clock_kind == ClockKind::kDeterministic ? sim_now : wall_now(); }
  bool deterministic() const { return clock_kind == ClockKind::kDeterministic; }

  void build();
  RunResult run();
  void fail(const std::string& what);
  void request_stop(const std::string& reason);
  CallResult<Message> call_local(NodeRt& server, const ServiceSpec& service, MessagePtr request,
                                 Nanos timeout);

  // scheduling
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
  std::vector<NodeMetrics> collect_metrics();
};

namespace {

// A node's strand: held while one of its callbacks or a service call on it runs, so that a node
// never runs concurrently with itself. A mutex, a condition variable and a flag rather than
// std::timed_mutex: libstdc++ 12 implements timed_mutex::try_lock_for with
// pthread_mutex_clocklock, which ThreadSanitizer (GCC 12 and clang 14) does not intercept; it
// then misses the lock, reports the unlock as "unlock of an unlocked mutex" and cannot see what
// the strand orders. Same semantics, visible to the tool (tools/bootstrap.sh tsan).
class Strand {
 public:
  void lock() {
    std::unique_lock<std::mutex> l(mu_);
    free_.wait(l, [this] { return !held_; });
    held_ = true;
  }
  bool try_lock_for(std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> l(mu_);
    if (!free_.wait_for(l, timeout, [this] { return !held_; })) return false;
    held_ = true;
    return true;
  }
  void unlock() {
    {
      std::lock_guard<std::mutex> l(mu_);
      held_ = false;
    }
    free_.notify_one();
  }

 private:
  std::mutex mu_;
  std::condition_variable free_;
  bool held_ = false;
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

class NodeContext final : public Context {
 public:
  explicit NodeContext(NodeRt& n) : n_(n) {}
  const std::string& node_id() const override { return n_.spec->id; }
  std::string_view trigger() const override { return n_.trigger; }
  Nanos now() const override { return n_.ex->now(); }

  void every(std::string_view name, Nanos period) override {
    if (period <= 0)
      throw std::invalid_argument("timer '" + std::string(name) + "': period must be > 0");
    set_timer(name, now() + period, period);
  }
  void at(std::string_view name, Nanos t) override { set_timer(name, std::max(t, now()), 0); }
  void cancel(std::string_view name) override {
    std::lock_guard<std::mutex> lock(n_.mu);
    for (std::size_t i = 0; i < n_.timers.size(); ++i) {
      auto& t = n_.timers[i];
      if (t.name != name) continue;
      t.active = false;
      ++t.generation;
      if (t.pending) {  // fired but not run yet: it must not run after cancel()
        t.pending = false;
        n_.due.erase(std::remove(n_.due.begin(), n_.due.end(), static_cast<int>(i)), n_.due.end());
      }
    }
  }
  void finish() override {
    {
      std::lock_guard<std::mutex> lock(n_.mu);
      for (auto& t : n_.timers) {
        t.active = false;
        ++t.generation;
      }
      n_.due.clear();
      for (auto& t : n_.timers) t.pending = false;
    }
    n_.finished = true;
    n_.ex->state_cv.notify_all();
  }
  bool finished() const override { return n_.finished; }
  bool input_late(std::string_view port) override {
    const int i = n_.input_index(port);
    if (i < 0)
      throw std::logic_error("node '" + n_.spec->id + "' asks for unknown input '" +
                             std::string(port) + "'");
    bool late = false, newly = false;
    {
      std::lock_guard<std::mutex> lock(n_.mu);
      late = n_.deadlines[static_cast<std::size_t>(i)].late(now(), newly);
    }
    if (newly) count("deadline_missed_" + std::string(port), 1);
    return late;
  }
  void count(std::string_view counter, std::int64_t k) override {
    auto it = n_.counters.find(counter);
    if (it == n_.counters.end())
      n_.counters.emplace(std::string(counter), k);
    else
      it->second += k;
  }
  spdlog::logger& log() override { return *n_.logger; }

 protected:
  MessagePtr input_erased(std::string_view port, std::string_view t) const override {
    int i = n_.input_index(port);
    if (i < 0)
      throw std::logic_error("node '" + n_.spec->id + "' reads unknown input '" +
                             std::string(port) + "'");
    if (n_.type->contract.inputs()[i].type != t)
      throw std::logic_error("node '" + n_.spec->id + "' reads input '" + std::string(port) +
                             "' as " + std::string(t) + ", declared " +
                             n_.type->contract.inputs()[i].type);
    return i < static_cast<int>(n_.item.msgs.size()) ? n_.item.msgs[i] : nullptr;
  }
  void publish_erased(std::string_view port, std::string_view t, MessagePtr msg,
                      Message* fresh) override {
    int o = n_.output_index(port);
    if (o < 0)
      throw std::logic_error("node '" + n_.spec->id + "' publishes on unknown output '" +
                             std::string(port) + "'");
    if (n_.type->contract.outputs()[o].type != t)
      throw std::logic_error("node '" + n_.spec->id + "' publishes " + std::string(t) + " on '" +
                             std::string(port) + "', declared " +
                             n_.type->contract.outputs()[o].type);
    if (!msg)
      throw std::logic_error("node '" + n_.spec->id + "' publishes a null message on '" +
                             std::string(port) + "'");
    if (fresh) fresh->seq = ++n_.seq[o];
    ++n_.published[o];
    if (n_.ex->deterministic() && n_.spec->latency.kind != LatencyModel::Kind::kNone) {
      n_.outbox.push_back({o, std::move(msg)});
      return;
    }
    n_.ex->emit(&n_, o, msg);
  }
  CallResult<Message> call_erased(std::string_view client, std::string_view req_type,
                                  std::string_view rep_type, MessagePtr request,
                                  Nanos timeout) override;

 private:
  void set_timer(std::string_view name, Nanos t, Nanos period) {
    int idx = -1;
    {
      std::lock_guard<std::mutex> lock(n_.mu);
      if (n_.finished) return;
      for (std::size_t i = 0; i < n_.timers.size(); ++i)
        if (n_.timers[i].name == name) idx = static_cast<int>(i);
      if (idx < 0) {
        n_.timers.push_back(TimerRt{std::string(name)});
        idx = static_cast<int>(n_.timers.size()) - 1;
      }
      auto& tm = n_.timers[idx];
      tm.next = t;
      tm.period = period;
      tm.active = true;
      ++tm.generation;
    }
    n_.ex->arm_timer(&n_, idx);
  }
  NodeRt& n_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Building

void ExecutorCore::build() {
  if (built) return;
  built = true;
  int index = 0;
  for (const auto& spec : graph.nodes) {
    if (!options.host.empty() && spec.host != options.host) continue;  // another host's node
    const NodeType* t = catalog.find(spec.type);
    if (!t)
      throw std::runtime_error("node '" + spec.id + "': unknown node type '" + spec.type + "'");
    auto n = std::make_unique<NodeRt>();
    n->ex = this;
    n->spec = &spec;
    n->type = t;
    n->index = index++;
    n->logger = detail::make_logger(spec.id, sink);
    std::vector<QueueSettings> queues;
    for (const auto& in : t->contract.inputs()) queues.push_back(in.queue);
    for (const auto& e : graph.edges)
      if (e.to_node == spec.id)
        for (std::size_t i = 0; i < t->contract.inputs().size(); ++i)
          if (t->contract.inputs()[i].name == e.to_port) queues[i] = e.queue;
    n->inputs = std::make_unique<detail::InputSet>(t->contract, queues);
    n->input_full = std::make_unique<std::atomic<bool>[]>(t->contract.inputs().size());
    n->producers.resize(t->contract.inputs().size());
    n->deadlines.resize(t->contract.inputs().size());
    for (const auto& e : graph.edges)
      if (e.to_node == spec.id && e.deadline)
        for (std::size_t i = 0; i < t->contract.inputs().size(); ++i)
          if (t->contract.inputs()[i].name == e.to_port) n->deadlines[i].deadline = e.deadline;
    for (const auto& o : t->contract.outputs()) n->output_names.push_back(o.name);
    n->routes.resize(n->output_names.size());
    n->taps.resize(n->output_names.size());
    n->seq.assign(n->output_names.size(), 0);
    n->published.assign(n->output_names.size(), 0);
    for (const auto& c : t->contract.clients()) n->client_names.push_back(c.name);
    n->bindings.resize(n->client_names.size());
    by_id[spec.id] = n.get();
    nodes.push_back(std::move(n));
  }
  for (const auto& e : graph.edges) {
    if (!by_id.count(e.from_node) || !by_id.count(e.to_node))
      continue;  // crosses hosts: a transport's job
    NodeRt* from = by_id.at(e.from_node);
    NodeRt* to = by_id.at(e.to_node);
    int o = from->output_index(e.from_port);
    int i = to->input_index(e.to_port);
    from->routes[o].push_back({to, i});
    to->producers[i].push_back(from);
    if (e.queue.policy == QueuePolicy::kBlock) from->block_routes.emplace_back(to, i);
  }
  for (const auto& c : graph.clients) {
    if (!by_id.count(c.client_node) || !by_id.count(c.server_node))
      continue;  // remote: bind_remote_client
    NodeRt* client = by_id.at(c.client_node);
    NodeRt* server = by_id.at(c.server_node);
    for (std::size_t k = 0; k < client->client_names.size(); ++k)
      if (client->client_names[k] == c.client_port)
        client->bindings[k] = {server, server->type->contract.find_service(c.service)};
  }
  for (auto& [node, output, fn] : pending_taps) {
    auto it = by_id.find(node);
    if (it == by_id.end()) throw std::invalid_argument("tap: no node '" + node + "'");
    int o = it->second->output_index(output);
    if (o < 0)
      throw std::invalid_argument("tap: node '" + node + "' has no output '" + output + "'");
    it->second->taps[o].push_back(std::move(fn));
  }
  pending_taps.clear();
  // Construct the nodes (parameters were checked by the loader).
  for (auto& n : nodes) {
    try {
      n->node = n->type->create(n->spec->params);
    } catch (const std::exception& e) {
      throw std::runtime_error("node '" + n->spec->id + "' (" + n->spec->type +
                               ") failed to construct: " + e.what());
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Message flow

void ExecutorCore::emit(NodeRt* from, int output, const MessagePtr& msg) {
  for (const auto& tap : from->taps[output]) tap(msg);
  for (const auto& r : from->routes[output]) deliver(r.to, r.input, msg);
}

void ExecutorCore::deliver(NodeRt* to, int input, MessagePtr msg) {
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(to->mu);
    to->deadlines[static_cast<std::size_t>(input)].arrived(now());
    to->inputs->offer(input, std::move(msg));
    if (to->inputs->has_block_inputs())
      to->input_full[input].store(to->inputs->over_capacity(input), std::memory_order_release);
    if (!deterministic() && !to->scheduled && to->has_work_locked()) {
      to->scheduled = true;
      wake = true;
    }
  }
  if (wake) {
    {
      std::lock_guard<std::mutex> lock(ready_mu);
      ready.push_back(to);
    }
    ready_cv.notify_one();
  }
}

void ExecutorCore::maybe_schedule(NodeRt* n) {
  if (deterministic()) return;
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(n->mu);
    if (!n->scheduled && n->has_work_locked()) {
      n->scheduled = true;
      wake = true;
    }
  }
  if (wake) {
    {
      std::lock_guard<std::mutex> lock(ready_mu);
      ready.push_back(n);
    }
    ready_cv.notify_one();
  }
}

void ExecutorCore::arm_timer(NodeRt* n, int timer) {
  Nanos t;
  std::uint64_t gen;
  {
    std::lock_guard<std::mutex> lock(n->mu);
    t = n->timers[timer].next;
    gen = n->timers[timer].generation;
  }
  if (deterministic()) {
    push_event(Event{Event::kTimer, t, 0, n, timer, gen, nullptr});
    return;
  }
  Nanos due = steady_now() + (t - wall_now());
  {
    std::lock_guard<std::mutex> lock(timer_mu);
    timer_queue.push(TimerEntry{due, timer_order++, n, timer, gen});
  }
  timer_cv.notify_one();
}

// Runs one callback of n (a due timer first, else the next input work item). Returns false
// when n has nothing it may run now.
bool ExecutorCore::run_one(NodeRt* n, int tid) {
  // Only one thread runs run_one() for a node at a time (the `scheduled` hand-off), so the
  // node's `next` item can be filled under mu and swapped in under exec, reusing its buffers.
  detail::WorkItem& item = n->next;
  std::string trig;
  std::vector<int> freed;  // block inputs that dropped below capacity
  {
    std::lock_guard<std::mutex> lock(n->mu);
    if (n->blocked_by_backpressure()) return false;
    if (!n->due.empty()) {
      int timer = n->due.front();
      n->due.pop_front();
      n->timers[timer].pending = false;
      trig = n->timers[timer].name;
    } else if (n->inputs->next(item)) {
      trig = n->type->contract.inputs()[item.trigger].name;
      if (n->inputs->has_block_inputs()) {
        for (std::size_t i = 0; i < n->inputs->size(); ++i) {
          bool full = n->inputs->over_capacity(static_cast<int>(i));
          if (n->input_full[i].exchange(full) && !full) freed.push_back(static_cast<int>(i));
        }
      }
    } else {
      return false;
    }
  }
  for (int i : freed)
    for (NodeRt* p : n->producers[i]) maybe_schedule(p);

  // Everything below touches strand-owned state: under exec, like a service call would.
  std::lock_guard<Strand> exec(n->exec);
  std::swap(n->item, item);
  n->trigger = std::move(trig);
  NodeContext ctx(*n);
  Nanos t0 = steady_now();
  if (n->spec->watchdog) {
    std::lock_guard<std::mutex> lock(n->watch_mu);
    n->watch_trigger = n->trigger;
    n->busy_since.store(t0);
  }
  bool threw = false;
  std::string what;
  try {
    n->node->process(ctx);
  } catch (const std::exception& e) {
    threw = true;
    what = e.what();
  } catch (...) {
    threw = true;
    what = "unknown exception";
  }
  Nanos dur = steady_now() - t0;
  if (n->spec->watchdog) {
    n->busy_since.store(0);
    if (n->watchdog_fired.exchange(false))
      n->logger->warn("watchdog: process({}) returned after {:.3f} s", n->trigger, to_seconds(dur));
  }
  n->hist.add(dur);
  if (tracing) {
    std::lock_guard<std::mutex> lock(trace_mu);
    trace.push_back({n->index, n->trigger, t0 - run_start_steady, dur, now(), tid});
  }
  std::fill(n->item.msgs.begin(), n->item.msgs.end(), nullptr);  // release, keep capacity
  if (threw) {
    ++n->errors;
    std::string msg = "node '" + n->spec->id + "' (" + n->spec->type + ") threw in process(" +
                      n->trigger + "): " + what;
    if (n->spec->on_error == ErrorPolicy::kStop) {
      n->logger->error("{} (on_error: stop)", msg);
      fail(msg);
    } else {
      n->logger->warn("{} (on_error: drop, message dropped)", msg);
    }
  }
  if (deterministic() && n->spec->latency.kind != LatencyModel::Kind::kNone) {
    Nanos cost = n->spec->latency.kind == LatencyModel::Kind::kFixed ? n->spec->latency.fixed : dur;
    n->busy_until = sim_now + cost;
    for (auto& out : n->outbox)
      push_event(Event{Event::kDeliver, sim_now + cost, 0, n, out.output, 0, std::move(out.msg)});
    n->outbox.clear();
    if (cost > 0) push_event(Event{Event::kWake, sim_now + cost, 0, n, -1, 0, nullptr});
  }
  n->trigger.clear();
  return true;
}

CallResult<Message> NodeContext::call_erased(std::string_view client, std::string_view req_type,
                                             std::string_view rep_type, MessagePtr request,
                                             Nanos timeout) {
  CallResult<Message> r;
  int k = -1;
  for (std::size_t i = 0; i < n_.client_names.size(); ++i)
    if (n_.client_names[i] == client) k = static_cast<int>(i);
  if (k < 0)
    throw std::logic_error("node '" + n_.spec->id + "' calls unknown client port '" +
                           std::string(client) + "'");
  const ServiceSpec* declared = n_.type->contract.find_client(client);
  if (declared->request_type != req_type || declared->reply_type != rep_type)
    throw std::logic_error("node '" + n_.spec->id + "' calls '" + std::string(client) + "' with " +
                           std::string(req_type) + " -> " + std::string(rep_type) + ", declared " +
                           declared->request_type + " -> " + declared->reply_type);
  auto& b = n_.bindings[k];
  if (!b.server && b.remote) return b.remote(std::move(request), timeout);
  if (!b.server) {
    r.status = CallStatus::kUnavailable;
    r.error = "client '" + std::string(client) + "' of node '" + n_.spec->id +
              "' is not wired to a service";
    return r;
  }
  return n_.ex->call_local(*b.server, *b.service, std::move(request), timeout);
}

CallResult<Message> ExecutorCore::call_local(NodeRt& s, const ServiceSpec& service,
                                             MessagePtr request, Nanos timeout) {
  CallResult<Message> r;
  const ServiceSpec* svc = &service;
  auto start = SteadyClock::now();
  std::unique_lock<Strand> exec(s.exec, std::defer_lock);
  if (deterministic()) {
    exec.lock();  // one thread: never contended
  } else if (!exec.try_lock_for(std::chrono::nanoseconds(std::max<Nanos>(timeout, 0)))) {
    r.status = CallStatus::kTimeout;
    r.error = "server '" + s.spec->id + "' stayed busy past the " +
              std::to_string(to_seconds(timeout)) + " s timeout";
    return r;
  }
  std::string saved = s.trigger;
  s.trigger = svc->name;
  NodeContext server_ctx(s);
  Nanos t0 = steady_now();
  try {
    r.reply = svc->handler(*s.node, server_ctx, *request);
    r.status = CallStatus::kOk;
  } catch (const std::exception& e) {
    ++s.errors;
    r.status = CallStatus::kServerError;
    r.error = "service '" + s.spec->id + "/" + svc->name + "' threw: " + e.what();
    s.logger->warn("{}", r.error);
  }
  Nanos dur = steady_now() - t0;
  s.hist.add(dur);
  if (tracing) {
    std::lock_guard<std::mutex> lock(trace_mu);
    trace.push_back({s.index, svc->name, t0 - run_start_steady, dur, now(), -1});
  }
  s.trigger = saved;
  exec.unlock();
  if (!deterministic() && r.ok() &&
      SteadyClock::now() - start > std::chrono::nanoseconds(timeout)) {
    r.status = CallStatus::kTimeout;
    r.reply.reset();
    r.error = "reply from '" + s.spec->id + "' came after the " +
              std::to_string(to_seconds(timeout)) + " s timeout";
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// Run control

void ExecutorCore::fail(const std::string& what) {
  {
    std::lock_guard<std::mutex> lock(state_mu);
    if (failure.empty()) failure = what;
  }
  request_stop("node failed");
}

void ExecutorCore::request_stop(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(state_mu);
    if (stop_reason.empty()) stop_reason = reason;
  }
  stop_requested = true;
  state_cv.notify_all();
}

bool ExecutorCore::idle() {
  for (auto& n : nodes) {
    std::lock_guard<std::mutex> lock(n->mu);
    // Queued messages that cannot be processed (an exact-stamp group waiting for a partner that
    // finished sources will never send) are no work: counting them kept a deterministic run
    // with a non-source timer (a monitor, a controller) going forever.
    if (n->scheduled || !n->due.empty() || n->inputs->ready()) return false;
  }
  return true;
}

bool ExecutorCore::sources_done() {
  bool any = false;
  for (auto& n : nodes) {
    if (!n->type->contract.is_source()) continue;
    any = true;
    if (!n->finished) return false;
  }
  return any ? true : !any_timer_active();
}

bool ExecutorCore::any_timer_active() {
  for (auto& n : nodes) {
    std::lock_guard<std::mutex> lock(n->mu);
    for (const auto& t : n->timers)
      if (t.active) return true;
  }
  return false;
}

void ExecutorCore::stop_all_timers() {
  for (auto& n : nodes) {
    std::lock_guard<std::mutex> lock(n->mu);
    for (auto& t : n->timers) {
      t.active = false;
      t.pending = false;
      ++t.generation;
    }
    n->due.clear();
  }
}

void ExecutorCore::worker_loop(int tid) {
  for (;;) {
    NodeRt* n = nullptr;
    {
      std::unique_lock<std::mutex> lock(ready_mu);
      ready_cv.wait(lock, [&] { return workers_stop || !ready.empty(); });
      if (workers_stop || ready.empty()) return;  // stopping
      n = ready.front();
      ready.pop_front();
    }
    // A small budget per turn keeps busy nodes from starving others while amortizing the
    // ready-queue hand-off across bursts.
    // (Stopping ends the turn: a node with a backlog would otherwise hold the run past its drain
    // timeout, 32 callbacks at a time, until its queue was empty.)
    for (int k = 0; k < 32 && !workers_stop; ++k)
      if (!run_one(n, tid)) break;
    bool again = false;
    {
      std::lock_guard<std::mutex> lock(n->mu);
      again = !workers_stop && n->has_work_locked();
      if (!again) n->scheduled = false;
    }
    if (again) {
      {
        std::lock_guard<std::mutex> lock(ready_mu);
        ready.push_back(n);
      }
      ready_cv.notify_one();
    } else {
      state_cv.notify_all();  // the monitor may be waiting for idleness
    }
  }
}

// Reports a node whose callback has run longer than its `watchdog:` (it is hung, or far too slow
// for its graph). A callback cannot be stopped from outside without corrupting the node, so the
// graph runs on: the node's consumers see no new messages, which their own fail-safes handle
// (the controller hovers on a late pose or map, or on a query without reply).
void ExecutorCore::watchdog_loop() {
  Nanos period = from_millis(250);
  for (const auto& n : nodes)
    if (n->spec->watchdog)
      period = std::min(period, std::max(from_millis(5), *n->spec->watchdog / 4));
  std::unique_lock<std::mutex> lock(watch_stop_mu);
  while (!watch_stop) {
    watch_stop_cv.wait_for(lock, std::chrono::nanoseconds(period));
    const Nanos now_s = steady_now();
    for (const auto& n : nodes) {
      if (!n->spec->watchdog) continue;
      const Nanos since = n->busy_since.load();
      if (since == 0 || now_s - since <= *n->spec->watchdog || n->watchdog_fired.load()) continue;
      std::string trig;
      {
        std::lock_guard<std::mutex> wl(n->watch_mu);
        if (n->busy_since.load() != since) continue;  // it returned meanwhile
        trig = n->watch_trigger;
      }
      n->watchdog_fired.store(true);
      ++n->watchdog_expired;
      log->error(
          "watchdog: node '{}' ({}) has been in process({}) for {:.3f} s (watchdog {:.3f} s): hung "
          "or far "
          "too slow; its outputs have stopped",
          n->spec->id, n->spec->type, trig, to_seconds(now_s - since),
          to_seconds(*n->spec->watchdog));
    }
  }
}

void ExecutorCore::timer_loop() {
  std::unique_lock<std::mutex> lock(timer_mu);
  for (;;) {
    if (timer_stop) return;
    if (timer_queue.empty()) {
      timer_cv.wait(lock);
      continue;
    }
    TimerEntry top = timer_queue.top();
    Nanos now_s = steady_now();
    if (top.due_steady > now_s) {
      timer_cv.wait_for(lock, std::chrono::nanoseconds(top.due_steady - now_s));
      continue;
    }
    timer_queue.pop();
    lock.unlock();
    NodeRt* n = top.node;
    bool rearm = false;
    {
      std::lock_guard<std::mutex> nl(n->mu);
      TimerRt& t = n->timers[top.timer];
      if (t.active && t.generation == top.generation) {
        if (!t.pending) {
          t.pending = true;
          n->due.push_back(top.timer);
        } else {
          ++n->timer_overruns;  // the node is behind: skip, never pile up
        }
        if (t.period > 0) {
          t.next += t.period;
          Nanos wn = wall_now();
          if (t.next < wn - t.period) t.next = wn;  // far behind: resume the cadence from now
          rearm = true;
        } else {
          t.active = false;
        }
      }
    }
    if (rearm) arm_timer(n, top.timer);
    maybe_schedule(n);
    lock.lock();
  }
}

void ExecutorCore::run_live(RunResult& result) {
  int nworkers = options.workers > 0
                     ? options.workers
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  timer_thread = std::thread([this] { timer_loop(); });
  for (int i = 0; i < nworkers; ++i) workers.emplace_back([this, i] { worker_loop(i); });
  for (auto& n : nodes) maybe_schedule(n.get());
  std::optional<double> duration = options.duration ? options.duration : graph.duration;
  std::optional<SteadyClock::time_point> t_end;
  if (duration)
    t_end = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                     std::chrono::duration<double>(*duration));
  {
    std::unique_lock<std::mutex> lock(state_mu);
    for (;;) {
      if (stop_requested) break;
      if (t_end && SteadyClock::now() >= *t_end) {
        if (stop_reason.empty()) stop_reason = "duration reached";
        break;
      }
      lock.unlock();
      bool done = sources_done() && idle();
      lock.lock();
      if (done) {
        if (stop_reason.empty()) stop_reason = "sources finished";
        break;
      }
      state_cv.wait_for(lock, std::chrono::milliseconds(20));
    }
  }
  // Drain: no new timer events; let queued messages be processed, within the drain timeout.
  draining = true;
  stop_all_timers();
  auto drain_end = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                            std::chrono::duration<double>(options.drain_timeout));
  while (!idle() && SteadyClock::now() < drain_end) {
    std::unique_lock<std::mutex> lock(state_mu);
    state_cv.wait_for(lock, std::chrono::milliseconds(5));
  }
  if (!idle())
    log->warn("drain timeout ({} s): stopping with messages still queued", options.drain_timeout);
  {
    std::lock_guard<std::mutex> lock(ready_mu);
    workers_stop = true;
    ready.clear();
  }
  ready_cv.notify_all();
  for (auto& w : workers) w.join();
  workers.clear();
  {
    std::lock_guard<std::mutex> lock(timer_mu);
    timer_stop = true;
  }
  timer_cv.notify_all();
  timer_thread.join();
  result.end_time = wall_now();
}

void ExecutorCore::run_deterministic(RunResult& result) {
  std::optional<double> duration = options.duration ? options.duration : graph.duration;
  std::optional<Nanos> t_end;
  bool first_event = true;
  for (;;) {
    // Everything runnable now, in node order, until nothing is.
    bool progress = true;
    while (progress && !stop_requested) {
      progress = false;
      {
        std::lock_guard<std::mutex> lock(inject_mu);
        for (auto& [n, input, msg] : injected) deliver(n, input, std::move(msg));
        injected.clear();
      }
      for (auto& n : nodes) {
        if (n->busy_until > sim_now) continue;
        if (run_one(n.get(), 0)) progress = true;
      }
    }
    if (stop_requested) {
      if (!draining) {
        draining = true;
        stop_all_timers();
        for (auto& n : nodes) n->finished = true;
        if (failure.empty()) {  // drain what is in flight, timers off
          stop_requested = false;
          continue;
        }
      }
      break;
    }
    // Events at the next time.
    // Timers of non-sources do not keep a finished graph alive.
    bool pending_messages = pending_message_events > 0;
    const bool finished_here = !pending_messages && idle() && (draining || sources_done());
    Nanos t = 0;
    if (StepClock* clock = options.step_clock) {
      // A split graph: every host's executor takes the same next instant (the earliest of
      // all), after receiving what the others sent during this one.
      if (draining) {
        if (stop_reason.empty()) stop_reason = "stop requested";
        break;
      }
      const Nanos next_local = events.empty() ? StepClock::kNoEvent : events.top().t;
      try {
        t = clock->next_step(sim_now, next_local, finished_here);
      } catch (const std::exception& e) {
        fail(std::string("step clock: ") + e.what());
        log->error("{}", failure);
        break;
      }
      if (t == StepClock::kNoEvent) {
        if (stop_reason.empty())
          stop_reason = finished_here ? "every host finished" : "no more events";
        break;
      }
    } else {
      if (finished_here) {
        if (stop_reason.empty()) stop_reason = draining ? "stop requested" : "sources finished";
        break;
      }
      if (events.empty()) {
        if (stop_reason.empty()) stop_reason = "no more events";
        break;
      }
      t = events.top().t;
    }
    if (first_event) {
      first_event = false;
      if (duration) t_end = t + from_seconds(*duration);
    }
    if (t_end && t > *t_end) {
      if (stop_reason.empty()) stop_reason = "duration reached";
      sim_now = *t_end;
      break;
    }
    sim_now = std::max(sim_now, t);
    while (!events.empty() && events.top().t == t) {
      Event e = events.top();
      events.pop();
      if (e.kind != Event::kTimer) --pending_message_events;
      switch (e.kind) {
        case Event::kDeliver:
          emit(e.node, e.index, e.msg);
          break;
        case Event::kWake:
          break;
        case Event::kTimer: {
          NodeRt* n = e.node;
          bool rearm = false;
          {
            std::lock_guard<std::mutex> lock(n->mu);
            TimerRt& tm = n->timers[e.index];
            if (!tm.active || tm.generation != e.generation) break;
            if (!tm.pending) {
              tm.pending = true;
              n->due.push_back(e.index);
            } else {
              ++n->timer_overruns;
            }
            if (tm.period > 0) {
              tm.next += tm.period;
              rearm = true;
            } else {
              tm.active = false;
            }
          }
          if (rearm) arm_timer(n, e.index);
          break;
        }
      }
    }
  }
  result.end_time = sim_now;
}

RunResult ExecutorCore::run() {
  RunResult result;
  if (running.exchange(true)) throw std::logic_error("Executor::run() called twice");
  auto wall0 = SteadyClock::now();
  run_start_steady = steady_now();
  build();
  // start() in graph order; a node that cannot start stops the graph before anything flows,
  // and the nodes started before it are stopped again.
  std::size_t started = 0;
  for (auto& n : nodes) {
    NodeContext ctx(*n);
    try {
      std::lock_guard<Strand> exec(n->exec);
      for (auto& d : n->deadlines) d.arrived(now());  // a deadline counts from start
      n->node->start(ctx);
      ++started;
    } catch (const std::exception& e) {
      fail("node '" + n->spec->id + "' (" + n->spec->type + ") failed to start: " + e.what());
      log->error("{}", failure);
      stop_reason = "start failed";
      stop_all_timers();
      break;
    }
  }
  if (started == nodes.size()) {
    const bool watched = std::any_of(nodes.begin(), nodes.end(),
                                     [](const auto& n) { return n->spec->watchdog.has_value(); });
    if (watched) watchdog_thread = std::thread([this] { watchdog_loop(); });
    if (deterministic())
      run_deterministic(result);
    else
      run_live(result);
    if (watched) {
      {
        std::lock_guard<std::mutex> lock(watch_stop_mu);
        watch_stop = true;
      }
      watch_stop_cv.notify_all();
      watchdog_thread.join();
    }
  }
  if (deterministic() && options.step_clock) options.step_clock->leave();
  // stop() in graph order.
  for (std::size_t i = 0; i < started; ++i) {
    auto& n = nodes[i];
    NodeContext ctx(*n);
    try {
      std::lock_guard<Strand> exec(n->exec);
      n->node->stop(ctx);
    } catch (const std::exception& e) {
      n->logger->error("stop() threw: {}", e.what());
      ++n->errors;
    }
  }
  result.wall_seconds = std::chrono::duration<double>(SteadyClock::now() - wall0).count();
  {
    std::lock_guard<std::mutex> lock(state_mu);
    result.stop_reason = stop_reason;
    if (!failure.empty()) {
      result.ok = false;
      result.error = failure;
    }
  }
  for (auto& n : nodes) {
    std::lock_guard<std::mutex> lock(n->mu);
    if (const std::size_t left = n->inputs->discard_unmatched())
      n->logger->warn("{} message(s) left in exact-stamp groups without a partner at the end: "
                      "counted unmatched", left);
    if (const std::size_t left = n->inputs->discard_left())
      n->logger->warn("{} message(s) still queued when the run ended (drain timeout): counted "
                      "as left at stop", left);
  }
  result.metrics = collect_metrics();
  if (tracing) write_trace();
  return result;
}

std::vector<NodeMetrics> ExecutorCore::collect_metrics() {
  std::vector<NodeMetrics> out;
  for (auto& n : nodes) {
    NodeMetrics m;
    m.id = n->spec->id;
    m.type = n->spec->type;
    const auto& ins = n->type->contract.inputs();
    for (std::size_t i = 0; i < ins.size(); ++i) {
      PortMetrics p;
      p.port = ins[i].name;
      p.received = n->inputs->received(static_cast<int>(i));
      p.dropped = n->inputs->dropped(static_cast<int>(i));
      p.unmatched = n->inputs->unmatched(static_cast<int>(i));
      p.left_at_stop = n->inputs->left_at_stop(static_cast<int>(i));
      p.max_queued = n->inputs->max_queued(static_cast<int>(i));
      p.depth = n->inputs->settings(static_cast<int>(i)).depth;
      p.policy = n->inputs->latest_only(static_cast<int>(i))
                     ? "latest"
                     : to_string(n->inputs->settings(static_cast<int>(i)).policy);
      m.inputs.push_back(p);
    }
    for (std::size_t o = 0; o < n->output_names.size(); ++o) {
      PortMetrics p;
      p.port = n->output_names[o];
      p.published = n->published[o];
      m.outputs.push_back(p);
    }
    m.callbacks = n->hist.count();
    m.errors = n->errors;
    m.p50 = n->hist.quantile(0.5);
    m.p90 = n->hist.quantile(0.9);
    m.p99 = n->hist.quantile(0.99);
    m.max = n->hist.max();
    m.total = n->hist.total();
    for (const auto& [k, v] : n->counters) m.counters[k] = v;
    if (const std::int64_t o = n->timer_overruns.load()) m.counters["timer_overrun"] += o;
    if (const std::int64_t w = n->watchdog_expired.load()) m.counters["watchdog_expired"] += w;
    out.push_back(std::move(m));
  }
  return out;
}

static void json_escape(std::ostream& os, const std::string& s) {
  for (char c : s) {
    if (c == '"' || c == '\\')
      os << '\\' << c;
    else if (static_cast<unsigned char>(c) < 0x20)
      os << ' ';
    else
      os << c;
  }
}

void ExecutorCore::write_trace() {
  std::ofstream os(options.trace_path);
  if (!os) {
    log->error("cannot write trace to '{}'", options.trace_path);
    return;
  }
  os << "{\"displayTimeUnit\":\"ms\",\"traceEvents\":[\n";
  os << "{\"name\":\"process_name\",\"ph\":\"M\",\"pid\":1,\"args\":{\"name\":\"";
  json_escape(os, graph.name);
  os << "\"}}";
  for (const auto& e : trace) {
    const NodeRt& n = *nodes[e.node];
    os << ",\n{\"name\":\"";
    json_escape(os, n.spec->id + ":" + e.trigger);
    os << "\",\"cat\":\"";
    json_escape(os, n.spec->type);
    char buf[96];
    std::snprintf(buf, sizeof buf, "\",\"ph\":\"X\",\"pid\":1,\"tid\":%d,\"ts\":%.3f,\"dur\":%.3f",
                  e.tid + 1, static_cast<double>(e.start) / 1e3, static_cast<double>(e.dur) / 1e3);
    os << buf << ",\"args\":{\"node\":\"";
    json_escape(os, n.spec->id);
    os << "\",\"port\":\"";
    json_escape(os, e.trigger);
    os << "\",\"clock_ns\":" << e.sim << "}}";
  }
  os << "\n]}\n";
  log->info("trace: {} callbacks written to {}", trace.size(), options.trace_path);
}

// ---------------------------------------------------------------------------------------------

static std::string fmt_duration(Nanos ns) {
  char buf[32];
  if (ns < 10'000)
    std::snprintf(buf, sizeof buf, "%lld ns", static_cast<long long>(ns));
  else if (ns < 10'000'000)
    std::snprintf(buf, sizeof buf, "%.1f us", static_cast<double>(ns) / 1e3);
  else if (ns < 10'000'000'000LL)
    std::snprintf(buf, sizeof buf, "%.1f ms", static_cast<double>(ns) / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.2f s", static_cast<double>(ns) / 1e9);
  return buf;
}

std::string format_metrics(const std::vector<NodeMetrics>& metrics) {
  std::ostringstream os;
  char line[512];
  std::snprintf(line, sizeof line, "%-22s %-18s %10s %10s %8s %7s %10s %10s %10s\n", "node", "type",
                "in", "out", "drops", "errors", "p50", "p99", "max");
  os << line;
  for (const auto& m : metrics) {
    std::int64_t in = 0, out = 0, drops = 0;
    for (const auto& p : m.inputs) {
      in += p.received;
      drops += p.dropped + p.unmatched + p.left_at_stop;
    }
    for (const auto& p : m.outputs) out += p.published;
    std::snprintf(line, sizeof line, "%-22s %-18s %10lld %10lld %8lld %7lld %10s %10s %10s\n",
                  m.id.c_str(), m.type.c_str(), static_cast<long long>(in),
                  static_cast<long long>(out), static_cast<long long>(drops),
                  static_cast<long long>(m.errors), fmt_duration(m.p50).c_str(),
                  fmt_duration(m.p99).c_str(), fmt_duration(m.max).c_str());
    os << line;
    for (const auto& p : m.inputs) {
      if (p.dropped == 0 && p.unmatched == 0 && p.left_at_stop == 0) continue;
      std::snprintf(line, sizeof line,
                    "  input %-16s dropped %lld (queue) %lld (unmatched stamp) of %lld\n",
                    p.port.c_str(), static_cast<long long>(p.dropped),
                    static_cast<long long>(p.unmatched), static_cast<long long>(p.received));
      os << line;
      if (p.left_at_stop > 0) {
        std::snprintf(line, sizeof line, "  input %-16s left queued at the end %lld\n",
                      p.port.c_str(), static_cast<long long>(p.left_at_stop));
        os << line;
      }
    }
    for (const auto& [k, v] : m.counters) {
      std::snprintf(line, sizeof line, "  %-40s %lld\n", k.c_str(), static_cast<long long>(v));
      os << line;
    }
  }
  return os.str();
}

std::string format_metrics_json(const RunResult& result,
                                const std::map<std::string, std::string>& labels) {
  nlohmann::ordered_json j;
  for (const auto& [k, v] : labels) j[k] = v;
  j["ok"] = result.ok;
  j["error"] = result.error;
  j["stop_reason"] = result.stop_reason;
  j["wall_seconds"] = result.wall_seconds;
  j["end_time_ns"] = result.end_time;
  auto& nodes = j["nodes"] = nlohmann::ordered_json::array();
  for (const auto& m : result.metrics) {
    nlohmann::ordered_json n;
    n["id"] = m.id;
    n["type"] = m.type;
    n["callbacks"] = m.callbacks;
    n["errors"] = m.errors;
    n["time_ns"] = {
        {"p50", m.p50}, {"p90", m.p90}, {"p99", m.p99}, {"max", m.max}, {"total", m.total}};
    auto& ins = n["inputs"] = nlohmann::ordered_json::array();
    for (const auto& p : m.inputs)
      ins.push_back({{"port", p.port},
                     {"received", p.received},
                     {"dropped", p.dropped},
                     {"unmatched", p.unmatched},
                     {"left_at_stop", p.left_at_stop},
                     {"max_queued", p.max_queued},
                     {"depth", p.depth},
                     {"policy", p.policy}});
    auto& outs = n["outputs"] = nlohmann::ordered_json::array();
    for (const auto& p : m.outputs) outs.push_back({{"port", p.port}, {"published", p.published}});
    auto& counters = n["counters"] = nlohmann::ordered_json::object();
    for (const auto& [k, v] : m.counters) counters[k] = v;
    nodes.push_back(std::move(n));
  }
  // Invalid UTF-8 in a node's error text is replaced, never thrown
  return j.dump(1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

struct Executor::Impl : ExecutorCore {
  using ExecutorCore::ExecutorCore;
};

Executor::Executor(const GraphSpec& graph, const Catalog& catalog, RunOptions options)
    : impl_(std::make_unique<Impl>(graph, catalog, std::move(options))) {}
Executor::~Executor() = default;
RunResult Executor::run() { return impl_->run(); }
void Executor::request_stop(const std::string& reason) { impl_->request_stop(reason); }

void Executor::tap(const std::string& node, const std::string& output,
                   std::function<void(const MessagePtr&)> fn) {
  if (impl_->running) throw std::logic_error("Executor::tap() after run()");
  if (impl_->built) {
    auto it = impl_->by_id.find(node);
    if (it == impl_->by_id.end()) throw std::invalid_argument("tap: no node '" + node + "'");
    int o = it->second->output_index(output);
    if (o < 0)
      throw std::invalid_argument("tap: node '" + node + "' has no output '" + output + "'");
    it->second->taps[o].push_back(std::move(fn));
    return;
  }
  impl_->pending_taps.emplace_back(node, output, std::move(fn));
}

void Executor::bind_remote_client(const std::string& node, const std::string& client,
                                  std::function<CallResult<Message>(MessagePtr, Nanos)> call) {
  impl_->build();
  auto it = impl_->by_id.find(node);
  if (it == impl_->by_id.end())
    throw std::invalid_argument("bind_remote_client: no local node '" + node + "'");
  auto& n = *it->second;
  for (std::size_t k = 0; k < n.client_names.size(); ++k)
    if (n.client_names[k] == client) {
      n.bindings[k].remote = std::move(call);
      return;
    }
  throw std::invalid_argument("bind_remote_client: node '" + node + "' has no client '" + client +
                              "'");
}

CallResult<Message> Executor::call_service(const std::string& node, const std::string& service,
                                           MessagePtr request, Nanos timeout) {
  impl_->build();
  auto it = impl_->by_id.find(node);
  if (it == impl_->by_id.end())
    throw std::invalid_argument("call_service: no local node '" + node + "'");
  const ServiceSpec* svc = it->second->type->contract.find_service(service);
  if (!svc)
    throw std::invalid_argument("call_service: node '" + node + "' serves no '" + service + "'");
  return impl_->call_local(*it->second, *svc, std::move(request), timeout);
}

bool Executor::has_node(const std::string& node) const {
  const_cast<Impl&>(*impl_).build();
  return impl_->by_id.count(node) > 0;
}

Nanos Executor::now() const { return impl_->now(); }

void Executor::inject(const std::string& node, const std::string& input, MessagePtr msg) {
  impl_->build();
  auto it = impl_->by_id.find(node);
  if (it == impl_->by_id.end()) throw std::invalid_argument("inject: no node '" + node + "'");
  int i = it->second->input_index(input);
  if (i < 0)
    throw std::invalid_argument("inject: node '" + node + "' has no input '" + input + "'");
  if (impl_->deterministic()) {
    std::lock_guard<std::mutex> lock(impl_->inject_mu);
    impl_->injected.emplace_back(it->second, i, std::move(msg));
    return;
  }
  impl_->deliver(it->second, i, std::move(msg));
}

}  // namespace dfg
