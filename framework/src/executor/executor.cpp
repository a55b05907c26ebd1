// The executor (see executor_core.hpp for its parts and locks): building the node instances,
// message flow, service calls, run control, the watchdog and the public Executor.
#include "dfg/executor.hpp"

#include <malloc.h>
#include <spdlog/logger.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include "dfg/node.hpp"
#include "dfg/node_env.hpp"
#include "executor/executor_core.hpp"
#include "executor/node_context.hpp"
#include "executor/node_rt.hpp"
#include "node_logger.hpp"

namespace dfg {

void tune_process_allocator() {
  // Image-sized blocks (hundreds of KB) would otherwise be mmap'ed and unmapped per message,
  // and the heap top trimmed after every free: both cost page faults on the next message.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

namespace detail {

namespace {

// The folder of the graph file as NodeEnv::graph_dir() gives it: "." for a file named without
// one, "" when the graph has no file.
std::string graph_folder(const std::string& file) {
  if (file.empty()) return "";
  const std::string dir = std::filesystem::path(file).parent_path().string();
  return dir.empty() ? "." : dir;
}

}  // namespace

ExecutorCore::ExecutorCore(const GraphSpec& g, const Catalog& c, RunOptions o)
    : graph(g), catalog(c), options(std::move(o)), clock_kind(options.clock.value_or(g.clock)) {
  sink = options.log_sink ? options.log_sink : detail::make_stderr_sink();
  log = detail::make_logger("dfg", sink);
  tracing = !options.trace_path.empty();
}

ExecutorCore::~ExecutorCore() = default;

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
  // Construct the nodes (parameters were checked by the loader), each with its environment.
  const std::string graph_dir = graph_folder(graph.file);
  for (auto& n : nodes) {
    try {
      n->node = n->type->make(n->spec->params, NodeEnv(graph_dir, n->spec->host, n->logger));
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
  if (tracing) trace.add({n->index, n->trigger, t0 - run_start_steady, dur, now(), tid});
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
  if (tracing) trace.add({s.index, svc->name, t0 - run_start_steady, dur, now(), -1});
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

RunResult ExecutorCore::run() {
  RunResult result;
  if (running.exchange(true)) throw std::logic_error("Executor::run() called twice");
  auto wall0 = SteadyClock::now();
  run_start_steady = steady_now();
  build();
  nodes_built.store(true, std::memory_order_release);  // metrics_now() may read them from now on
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
      n->logger->warn(
          "{} message(s) left in exact-stamp groups without a partner at the end: "
          "counted unmatched",
          left);
    if (const std::size_t left = n->inputs->discard_left())
      n->logger->warn(
          "{} message(s) still queued when the run ended (drain timeout): counted "
          "as left at stop",
          left);
  }
  result.metrics = collect_metrics();
  if (tracing) write_trace();
  return result;
}

// The caller holds n.exec, or the run is over (every thread that runs callbacks has ended).
NodeMetrics ExecutorCore::node_metrics(NodeRt& n) {
  NodeMetrics m;
  m.id = n.spec->id;
  m.type = n.spec->type;
  {
    std::lock_guard<std::mutex> lock(n.mu);  // the input queues' figures
    const auto& ins = n.type->contract.inputs();
    for (std::size_t i = 0; i < ins.size(); ++i) {
      const int k = static_cast<int>(i);
      PortMetrics p;
      p.port = ins[i].name;
      p.received = n.inputs->received(k);
      p.dropped = n.inputs->dropped(k);
      p.unmatched = n.inputs->unmatched(k);
      p.left_at_stop = n.inputs->left_at_stop(k);
      p.max_queued = n.inputs->max_queued(k);
      p.depth = n.inputs->settings(k).depth;
      p.policy = n.inputs->latest_only(k) ? "latest" : to_string(n.inputs->settings(k).policy);
      m.inputs.push_back(p);
    }
  }
  for (std::size_t o = 0; o < n.output_names.size(); ++o) {
    PortMetrics p;
    p.port = n.output_names[o];
    p.published = n.published[o];
    m.outputs.push_back(p);
  }
  m.callbacks = n.hist.count();
  m.errors = n.errors;
  m.p50 = n.hist.quantile(0.5);
  m.p90 = n.hist.quantile(0.9);
  m.p99 = n.hist.quantile(0.99);
  m.max = n.hist.max();
  m.total = n.hist.total();
  for (const auto& [k, v] : n.counters) m.counters[k] = v;
  for (const auto& [k, h] : n.observed)
    m.observed[k] = {h.count(), h.quantile(0.5), h.quantile(0.9), h.quantile(0.99), h.max()};
  if (const std::int64_t o = n.timer_overruns.load()) m.counters["timer_overrun"] += o;
  if (const std::int64_t w = n.watchdog_expired.load()) m.counters["watchdog_expired"] += w;
  return m;
}

std::vector<NodeMetrics> ExecutorCore::collect_metrics() {
  std::vector<NodeMetrics> out;
  for (auto& n : nodes) out.push_back(node_metrics(*n));
  return out;
}

std::vector<NodeMetrics> ExecutorCore::metrics_now() {
  if (!nodes_built.load(std::memory_order_acquire)) return {};
  std::lock_guard<std::mutex> lock(snapshot_mu);
  snapshot.resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    NodeRt& n = *nodes[i];
    // On the node's strand, between two of its callbacks. A node inside a long callback (a slow
    // or hung one) keeps its previous figures rather than blocking the caller.
    std::unique_lock<Strand> exec(n.exec, std::defer_lock);
    if (exec.try_lock_for(std::chrono::milliseconds(20))) {
      snapshot[i] = node_metrics(n);
    } else if (snapshot[i].id.empty()) {
      snapshot[i].id = n.spec->id;
      snapshot[i].type = n.spec->type;
    }
  }
  return snapshot;
}

void ExecutorCore::write_trace() {
  std::vector<TraceWriter::NodeName> names;
  for (const auto& n : nodes) names.push_back({n->spec->id, n->spec->type});
  if (!trace.write(options.trace_path, graph.name, names)) {
    log->error("cannot write trace to '{}'", options.trace_path);
    return;
  }
  log->info("trace: {} callbacks written to {}", trace.size(), options.trace_path);
}

}  // namespace detail

struct Executor::Impl : detail::ExecutorCore {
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

std::vector<NodeMetrics> Executor::metrics_now() { return impl_->metrics_now(); }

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
