#include "dfg/testing.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "input_set.hpp"
#include "node_logger.hpp"
#include "params_resolve.hpp"

namespace dfg::testing {

std::string plugin_file(const std::string& folder) {
  for (const auto& dir : Catalog::default_search_path()) {
    const std::string path = dir + "/libdfg_" + folder + ".so";
    if (FILE* f = std::fopen(path.c_str(), "rb")) {
      std::fclose(f);
      return path;
    }
  }
  return {};
}

namespace {
int index_of(const std::vector<PortSpec>& ports, std::string_view name) {
  for (std::size_t i = 0; i < ports.size(); ++i)
    if (ports[i].name == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

struct NodeRunner::Impl final : Context {
  std::string id;
  std::string type;
  Contract contract;
  std::unique_ptr<Node> node;
  std::unique_ptr<detail::InputSet> inputs;
  std::shared_ptr<spdlog::logger> logger;
  Nanos clock = 0;
  bool started = false, stopped = false, is_finished = false, rethrow_errors = true;
  std::string current_trigger;
  detail::WorkItem item;
  struct Timer {
    Nanos next;
    Nanos period;  // 0: one-shot
  };
  std::map<std::string, Timer, std::less<>> timers;
  std::map<std::string, std::vector<MessagePtr>, std::less<>> published;
  std::map<std::string, std::uint64_t, std::less<>> seqs;
  std::map<std::string, std::function<MessagePtr(const Message&)>, std::less<>> answers;
  std::map<std::string, std::size_t, std::less<>> call_counts;
  std::map<std::string, std::int64_t, std::less<>> counters;
  std::map<std::string, std::vector<Nanos>, std::less<>> observed;  // every value, in order
  std::vector<detail::DeadlineWatch> deadlines;                     // per input

  // --- Context
  const std::string& node_id() const override { return id; }
  std::string_view trigger() const override { return current_trigger; }
  Nanos now() const override { return clock; }
  void every(std::string_view name, Nanos period) override {
    if (period <= 0)
      throw std::invalid_argument("timer '" + std::string(name) + "': period must be > 0");
    if (!is_finished) timers[std::string(name)] = {clock + period, period};
  }
  void at(std::string_view name, Nanos t) override {
    if (!is_finished) timers[std::string(name)] = {std::max(t, clock), 0};
  }
  void cancel(std::string_view name) override {
    auto it = timers.find(name);
    if (it != timers.end()) timers.erase(it);
  }
  void finish() override {
    is_finished = true;
    timers.clear();
  }
  bool finished() const override { return is_finished; }
  void count(std::string_view counter, std::int64_t n) override {
    counters[std::string(counter)] += n;
  }
  void observe(std::string_view name, Nanos value) override {
    observed[std::string(name)].push_back(value);
  }
  bool input_late(std::string_view port) override {
    int i = index_of(contract.inputs(), port);
    if (i < 0)
      throw std::logic_error("node '" + id + "' asks for unknown input '" + std::string(port) +
                             "'");
    bool newly = false;
    const bool late = deadlines[static_cast<std::size_t>(i)].late(clock, newly);
    if (newly) count("deadline_missed_" + std::string(port), 1);
    return late;
  }
  spdlog::logger& log() override { return *logger; }

  MessagePtr input_erased(std::string_view port, std::string_view t) const override {
    int i = index_of(contract.inputs(), port);
    if (i < 0)
      throw std::logic_error("node '" + id + "' reads unknown input '" + std::string(port) + "'");
    if (contract.inputs()[i].type != t)
      throw std::logic_error("node '" + id + "' reads input '" + std::string(port) + "' as " +
                             std::string(t) + ", but it is declared " + contract.inputs()[i].type);
    return i < static_cast<int>(item.msgs.size()) ? item.msgs[i] : nullptr;
  }
  void publish_erased(std::string_view port, std::string_view t, MessagePtr msg,
                      Message* fresh) override {
    const PortSpec* spec = contract.find_output(port);
    if (!spec)
      throw std::logic_error("node '" + id + "' publishes on unknown output '" + std::string(port) +
                             "'");
    if (spec->type != t)
      throw std::logic_error("node '" + id + "' publishes " + std::string(t) + " on output '" +
                             std::string(port) + "', declared " + spec->type);
    if (!msg)
      throw std::logic_error("node '" + id + "' publishes a null message on '" + std::string(port) +
                             "'");
    if (fresh) fresh->seq = ++seqs[std::string(port)];
    published[std::string(port)].push_back(std::move(msg));
  }
  CallResult<Message> call_erased(std::string_view client, std::string_view req_type,
                                  std::string_view rep_type, MessagePtr request, Nanos) override {
    const ServiceSpec* spec = contract.find_client(client);
    if (!spec)
      throw std::logic_error("node '" + id + "' calls unknown client port '" + std::string(client) +
                             "'");
    if (spec->request_type != req_type || spec->reply_type != rep_type)
      throw std::logic_error("node '" + id + "' calls '" + std::string(client) + "' with " +
                             std::string(req_type) + " -> " + std::string(rep_type) +
                             ", declared " + spec->request_type + " -> " + spec->reply_type);
    ++call_counts[std::string(client)];
    CallResult<Message> r;
    auto it = answers.find(client);
    if (it == answers.end()) {
      r.status = CallStatus::kUnavailable;
      r.error = "no server answers '" + std::string(client) + "' in this test";
      return r;
    }
    r.reply = it->second(*request);
    r.status = r.reply ? CallStatus::kOk : CallStatus::kTimeout;
    if (!r.reply) r.error = "no reply (the test answered nothing)";
    return r;
  }

  // --- running
  template <class F>
  void guarded(const std::string& trig, F&& f) {
    current_trigger = trig;
    try {
      f();
    } catch (...) {
      ++counters["errors"];
      current_trigger.clear();
      if (rethrow_errors) throw;
      return;
    }
    current_trigger.clear();
  }
  void ensure_started() {
    if (started) return;
    started = true;
    for (auto& d : deadlines) d.arrived(clock);
    guarded("", [&] { node->start(*this); });
  }
  // Runs one due callback; false when nothing is due at the current time.
  bool run_one() {
    // Timers due now run before inputs that arrived at the same time (executor order too).
    std::string due;
    Nanos due_t = 0;
    for (const auto& [name, t] : timers) {
      if (t.next <= clock && (due.empty() || t.next < due_t)) {
        due = name;
        due_t = t.next;
      }
    }
    if (!due.empty()) {
      auto& t = timers[due];
      if (t.period > 0)
        t.next += t.period;
      else
        timers.erase(due);
      item = {};
      guarded(due, [&] { node->process(*this); });
      return true;
    }
    if (inputs->next(item)) {
      guarded(contract.inputs()[item.trigger].name, [&] { node->process(*this); });
      item = {};
      return true;
    }
    return false;
  }
};

NodeRunner::NodeRunner(const NodeTypeEntry& entry, Value::Map params, std::string id,
                       const NodeEnv& env)
    : impl_(std::make_unique<Impl>()) {
  Contract contract;
  entry.declare(contract);
  init(entry.name, std::move(contract), entry.create, params, std::move(id), env);
}

void NodeRunner::init(std::string type, Contract contract, const NodeMaker& make,
                      const Value::Map& params, std::string id, const NodeEnv& env) {
  impl_->id = std::move(id);
  impl_->type = std::move(type);
  impl_->contract = std::move(contract);
  // Every problem at once, as graph validation reports them, one per line.
  auto problems = impl_->contract.self_check();
  if (!problems.empty()) {
    std::string all = "inconsistent contract of node type '" + impl_->type + "':";
    for (const auto& m : problems) all += "\n  " + m;
    throw std::logic_error(all);
  }
  std::vector<detail::ParamProblem> bad;
  Params p = detail::resolve_params(impl_->contract, params, impl_->id, impl_->type, bad);
  if (!bad.empty()) {
    std::string all = bad.front().message;
    for (std::size_t i = 1; i < bad.size(); ++i) all += "\n" + bad[i].message;
    throw ValueError(all);
  }
  std::vector<QueueSettings> queues;
  for (const auto& in : impl_->contract.inputs()) queues.push_back(in.queue);
  impl_->inputs = std::make_unique<detail::InputSet>(impl_->contract, std::move(queues));
  impl_->deadlines.resize(impl_->contract.inputs().size());
  impl_->logger = detail::make_logger(impl_->id, detail::make_stderr_sink());
  impl_->node = make(p, NodeEnv(env.graph_dir(), env.host(), impl_->logger));
}

NodeRunner NodeRunner::create(const Catalog& catalog, const std::string& type, Value::Map params,
                              std::string id, const NodeEnv& env) {
  const NodeType* t = catalog.find(type);
  if (!t) throw std::invalid_argument("no node type '" + type + "' in the catalog");
  NodeRunner r;
  r.init(t->name, t->contract, t->make, params, std::move(id), env);
  return r;
}

NodeRunner::NodeRunner() : impl_(std::make_unique<Impl>()) {}
NodeRunner::NodeRunner(NodeRunner&&) noexcept = default;
NodeRunner& NodeRunner::operator=(NodeRunner&&) noexcept = default;
NodeRunner::~NodeRunner() = default;

void NodeRunner::start() { impl_->ensure_started(); }

void NodeRunner::stop() {
  impl_->ensure_started();
  if (impl_->stopped) return;
  impl_->stopped = true;
  impl_->guarded("", [&] { impl_->node->stop(*impl_); });
}

void NodeRunner::push_erased(std::string_view port, std::string_view type, MessagePtr msg) {
  impl_->ensure_started();
  int i = index_of(impl_->contract.inputs(), port);
  if (i < 0) throw std::invalid_argument("node has no input '" + std::string(port) + "'");
  if (impl_->contract.inputs()[i].type != type)
    throw std::invalid_argument("input '" + std::string(port) + "' takes " +
                                impl_->contract.inputs()[i].type + ", not " + std::string(type));
  impl_->deadlines[static_cast<std::size_t>(i)].arrived(impl_->clock);
  impl_->inputs->offer(i, std::move(msg));
}

void NodeRunner::set_deadline(std::string_view port, Nanos deadline) {
  int i = index_of(impl_->contract.inputs(), port);
  if (i < 0) throw std::invalid_argument("node has no input '" + std::string(port) + "'");
  if (deadline <= 0)
    throw std::invalid_argument("deadline of '" + std::string(port) + "' must be > 0");
  impl_->deadlines[static_cast<std::size_t>(i)].deadline = deadline;
}

std::size_t NodeRunner::step() {
  impl_->ensure_started();
  std::size_t n = 0;
  while (impl_->run_one()) {
    if (++n > 10'000'000) throw std::runtime_error("step(): node keeps itself busy forever");
  }
  return n;
}

void NodeRunner::advance_to(Nanos t) {
  if (t < impl_->clock)
    throw std::invalid_argument("advance_to(" + std::to_string(to_seconds(t)) +
                                " s): the clock is at " + std::to_string(to_seconds(impl_->clock)) +
                                " s already and never goes back");
  impl_->ensure_started();
  step();
  for (;;) {
    Nanos next = t + 1;
    for (const auto& [name, timer] : impl_->timers) next = std::min(next, timer.next);
    if (next > t) break;
    impl_->clock = std::max(impl_->clock, next);
    step();
  }
  impl_->clock = std::max(impl_->clock, t);
  step();
}

Nanos NodeRunner::now() const { return impl_->clock; }

std::vector<MessagePtr> NodeRunner::outputs_erased(std::string_view port,
                                                   std::string_view type) const {
  const PortSpec* spec = impl_->contract.find_output(port);
  if (!spec) throw std::invalid_argument("node has no output '" + std::string(port) + "'");
  if (spec->type != type)
    throw std::invalid_argument("output '" + std::string(port) + "' emits " + spec->type +
                                ", not " + std::string(type));
  auto it = impl_->published.find(port);
  return it == impl_->published.end() ? std::vector<MessagePtr>{} : it->second;
}

void NodeRunner::clear_outputs() { impl_->published.clear(); }

void NodeRunner::answer_erased(std::string_view client, std::string_view req_type,
                               std::string_view rep_type,
                               std::function<MessagePtr(const Message&)> fn) {
  const ServiceSpec* spec = impl_->contract.find_client(client);
  if (!spec) throw std::invalid_argument("node has no client port '" + std::string(client) + "'");
  if (spec->request_type != req_type || spec->reply_type != rep_type)
    throw std::invalid_argument("client '" + std::string(client) + "' is " + spec->request_type +
                                " -> " + spec->reply_type);
  impl_->answers[std::string(client)] = std::move(fn);
}

std::size_t NodeRunner::calls(std::string_view client) const {
  auto it = impl_->call_counts.find(client);
  return it == impl_->call_counts.end() ? 0 : it->second;
}

CallResult<Message> NodeRunner::call_erased(std::string_view service, std::string_view req_type,
                                            MessagePtr request) {
  impl_->ensure_started();
  const ServiceSpec* spec = impl_->contract.find_service(service);
  if (!spec) throw std::invalid_argument("node serves no '" + std::string(service) + "'");
  if (spec->request_type != req_type)
    throw std::invalid_argument("service '" + std::string(service) + "' takes " +
                                spec->request_type);
  CallResult<Message> r;
  impl_->current_trigger = std::string(service);
  try {
    r.reply = spec->handler(*impl_->node, *impl_, *request);
    r.status = CallStatus::kOk;
  } catch (const std::exception& e) {
    ++impl_->counters["errors"];
    r.status = CallStatus::kServerError;
    r.error = e.what();
  }
  impl_->current_trigger.clear();
  return r;
}

std::vector<Nanos> NodeRunner::observed(std::string_view name) const {
  auto it = impl_->observed.find(name);
  return it == impl_->observed.end() ? std::vector<Nanos>{} : it->second;
}

std::int64_t NodeRunner::counter(std::string_view name) const {
  const auto& ins = impl_->contract.inputs();
  if (name.rfind("drops.", 0) == 0) {
    int i = index_of(ins, name.substr(6));
    if (i >= 0) return impl_->inputs->dropped(i);
  }
  if (name.rfind("unmatched.", 0) == 0) {
    int i = index_of(ins, name.substr(10));
    if (i >= 0) return impl_->inputs->unmatched(i);
  }
  auto it = impl_->counters.find(name);
  if (it != impl_->counters.end()) return it->second;
  // Not raised (yet): 0 only for a name that exists, so that a misspelt one fails the test.
  const std::string_view late = "deadline_missed_";
  const bool known =
      name == "errors" ||
      (name.rfind(late, 0) == 0 && index_of(ins, name.substr(late.size())) >= 0) ||
      std::any_of(impl_->contract.counters().begin(), impl_->contract.counters().end(),
                  [&](const CounterSpec& c) { return c.name == name; });
  if (known) return 0;
  std::string raised, declared;
  for (const auto& [k, _] : impl_->counters) raised += (raised.empty() ? "" : ", ") + k;
  for (const auto& c : impl_->contract.counters())
    declared += (declared.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument(
      "counter '" + std::string(name) + "': node '" + impl_->id +
      "' has not raised it and does not declare it (Contract::counter); raised so far: " +
      (raised.empty() ? "(none)" : raised) +
      "; declared: " + (declared.empty() ? "(none)" : declared) +
      "; from the harness: errors, drops.<input>, unmatched.<input>, deadline_missed_<input>");
}

bool NodeRunner::finished() const { return impl_->is_finished; }
const Contract& NodeRunner::contract() const { return impl_->contract; }
Node& NodeRunner::node() { return *impl_->node; }
void NodeRunner::rethrow(bool on) { impl_->rethrow_errors = on; }

}  // namespace dfg::testing
