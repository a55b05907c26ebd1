#include "executor/node_context.hpp"

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "executor/executor_core.hpp"
#include "executor/node_rt.hpp"

namespace dfg::detail {

NodeContext::NodeContext(NodeRt& n) : n_(n) {}

const std::string& NodeContext::node_id() const { return n_.spec->id; }

std::string_view NodeContext::trigger() const { return n_.trigger; }

Nanos NodeContext::now() const { return n_.ex->now(); }

void NodeContext::every(std::string_view name, Nanos period) {
  if (period <= 0)
    throw std::invalid_argument("timer '" + std::string(name) + "': period must be > 0");
  set_timer(name, now() + period, period);
}

void NodeContext::at(std::string_view name, Nanos t) { set_timer(name, std::max(t, now()), 0); }

void NodeContext::cancel(std::string_view name) {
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

void NodeContext::finish() {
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

bool NodeContext::finished() const { return n_.finished; }

bool NodeContext::input_late(std::string_view port) {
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

void NodeContext::count(std::string_view counter, std::int64_t k) {
  auto it = n_.counters.find(counter);
  if (it == n_.counters.end())
    n_.counters.emplace(std::string(counter), k);
  else
    it->second += k;
}

void NodeContext::observe(std::string_view name, Nanos value) {
  auto it = n_.observed.find(name);
  if (it == n_.observed.end()) it = n_.observed.emplace(std::string(name), Histogram{}).first;
  it->second.add(value);
}

spdlog::logger& NodeContext::log() { return *n_.logger; }

MessagePtr NodeContext::input_erased(std::string_view port, std::string_view t) const {
  int i = n_.input_index(port);
  if (i < 0)
    throw std::logic_error("node '" + n_.spec->id + "' reads unknown input '" + std::string(port) +
                           "'");
  if (n_.type->contract.inputs()[i].type != t)
    throw std::logic_error("node '" + n_.spec->id + "' reads input '" + std::string(port) +
                           "' as " + std::string(t) + ", declared " +
                           n_.type->contract.inputs()[i].type);
  return i < static_cast<int>(n_.item.msgs.size()) ? n_.item.msgs[i] : nullptr;
}

void NodeContext::publish_erased(std::string_view port, std::string_view t, MessagePtr msg,
                                 Message* fresh) {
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

void NodeContext::set_timer(std::string_view name, Nanos t, Nanos period) {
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

}  // namespace dfg::detail
