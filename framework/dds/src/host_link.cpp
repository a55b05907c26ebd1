#include "dfg/dds/host_link.hpp"

#include <spdlog/logger.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "dfg/dds/codec.hpp"
#include "dfg/dds/endpoint.hpp"
#include "dfg/dds/participant.hpp"
#include "dfg/dds/service.hpp"
#include "dfg/node.hpp"
#include "step_clock.hpp"

namespace dfg::dds {

namespace {

std::string where(const SourceLocation& w) {
  return w.file.empty()
             ? std::string()
             : w.file + ":" + std::to_string(w.line) + ":" + std::to_string(w.column) + ": ";
}

bool best_effort_ok(const EdgeSpec& e) {
  // A camera image on an edge that only wants the newest frame may be lost on the way.
  return e.type == "dfg.msg.Image" && e.queue.depth == 1 && e.queue.policy != QueuePolicy::kBlock;
}

/// QoS for a set of edges sharing one topic.
TopicQos qos_of(const std::vector<const EdgeSpec*>& edges, const HostSettings& s) {
  TopicQos q;
  q.reliable = false;
  q.depth = 1;
  for (const EdgeSpec* e : edges) {
    if (!best_effort_ok(*e)) q.reliable = true;
    q.depth = std::max(q.depth, e->queue.depth);
    if (e->queue.policy == QueuePolicy::kBlock) q.keep_all = true;
    if (e->deadline) q.deadline = q.deadline ? std::min(*q.deadline, *e->deadline) : *e->deadline;
  }
  if (!q.reliable) q.depth = 1;
  q.max_blocking = from_seconds(s.max_blocking_time);
  return q;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

struct HostLink::Impl {
  // The executor is built before attach() creates the DDS entities, so it gets this proxy.
  struct ClockProxy final : StepClock {
    std::unique_ptr<DdsStepClock> real;
    Nanos next_step(Nanos done, Nanos next_local, bool finished) override {
      if (!real) throw std::runtime_error("HostLink::attach() was not called");
      return real->next_step(done, next_local, finished);
    }
    void leave() override {
      if (real) real->leave();
    }
  };
  bool lockstep = false;
  ClockProxy clock;
  GraphSpec* graph = nullptr;
  Catalog* catalog = nullptr;
  std::string host;
  HostSettings settings;
  std::shared_ptr<spdlog::logger> log;
  std::unique_ptr<Stats> stats;
  std::unique_ptr<Participant> participant;
  std::vector<std::unique_ptr<Publisher>> writers;
  std::vector<std::unique_ptr<Subscriber>> readers;
  std::vector<std::unique_ptr<ServiceClient>> clients;
  std::vector<std::unique_ptr<ServiceServer>> servers;
  std::vector<LinkEndpoint> endpoints;
  std::atomic<bool> running{false}, interrupted{false};
  bool local_sources = false, remote_inputs = false, crosses = false;
  bool attached = false, closed = false;
  std::mutex mu;

  bool local(const std::string& node) const {
    const NodeSpec* n = graph->find(node);
    return n && n->host == host;
  }

  void on_start() {
    running.store(true);
    for (auto& r : readers) r->resume();
    for (auto& s : servers) s->resume();
  }
  void on_stop() {
    running.store(false);
    for (auto& r : readers) r->pause();
    for (auto& s : servers) s->pause();
  }
  /// Every remote producer (and remote client) this host had matched has gone.
  bool remote_done() const {
    bool any = false;
    for (const auto& r : readers) {
      if (r->ever_matched() == 0 || r->matched() > 0) return false;
      any = true;
    }
    for (const auto& s : servers) {
      if (s->ever_matched() == 0 || s->matched() > 0) return false;
      any = true;
    }
    return any;
  }
  void close();

  // attach(), step by step
  using PortEdges = std::map<std::pair<std::string, std::string>, std::vector<const EdgeSpec*>>;
  struct CrossEdges {
    PortEdges out, in;  // by producing node/port: edges leaving this host, edges entering it
  };
  DdsStepClock* make_step_clock();
  CrossEdges cross_edges() const;
  void add_writers(Executor& ex, const PortEdges& out_edges, DdsStepClock* clock);
  void add_readers(Executor& ex, const PortEdges& in_edges, DdsStepClock* clock,
                   std::map<int, const Subscriber*>& clock_readers);
  void add_ros2_mirrors(Executor& ex);
  void add_services(Executor& ex, DdsStepClock* clock);
  void wait_for_peers();
  void log_endpoints() const;

  // The other end's type, learned over DDS: a host checks only its own end of a crossing edge
  // (LoadOptions::host), and a reader and a writer of different types never match, which
  // alone would look like a host that is not there. The builtin publication and subscription
  // topics say which type the other hosts use on each of this host's topics.
  struct Mismatch {
    std::string topic, ours, theirs, peer;
  };
  std::vector<Mismatch> type_mismatches();
  std::string describe(const Mismatch& m) const;
  dds_entity_t builtin_writers = 0,
               builtin_readers = 0;         // readers of DCPSPublication/-Subscription
  std::set<std::string> mismatch_reported;  // topics already logged
};

namespace {

/// The bookkeeping node "dds.link" (see host_link.hpp). Its type is registered by its HostLink
/// (Catalog::add_in_process), whose maker hands each node the link it belongs to.
class LinkNode final : public Node {
 public:
  static Contract contract(bool source) {
    Contract c;
    if (source)
      c.doc("DDS host link: ends once the remote producers have gone; reports transport counters")
          .source();
    else
      c.doc("DDS host link: reports transport counters");
    c.param<bool>("poll", true, "internal: poll the link (counters, remote producers)");
    c.param<bool>("lockstep", false,
                  "internal: the step clock ends the run, not the remote producers");
    return c;
  }
  LinkNode(const Params& p, std::shared_ptr<HostLink::Impl> impl)
      : poll_(p.get<bool>("poll")), lockstep_(p.get<bool>("lockstep")), impl_(std::move(impl)) {
    if (!impl_) throw std::runtime_error("the DDS host link of this node has been destroyed");
  }

  void start(Context& ctx) override {
    impl_->on_start();
    if (lockstep_) {
      // Under the step clock the run ends when every host has finished; polling would only
      // add instants. The counters are reported at stop().
      ctx.finish();
      return;
    }
    if (poll_) ctx.every("poll", from_millis(100));
  }
  void process(Context& ctx) override {
    report(ctx);
    if (++polls_ % 10 == 0) check_types(ctx);
    if (!ctx.finished() && impl_->remote_done()) {
      // Let the last samples through before ending.
      if (done_polls_ < 3 && ++done_polls_ == 3) {
        if (impl_->local_sources) {
          // A host with sources of its own (the drone) never ends because the others went
          // away: its sources decide, and this node goes on polling (counters, their return).
          ctx.log().warn("the remote producers have gone: this host runs on with its own sources");
        } else {
          ctx.log().info("the remote producers have gone: this host is done");
          ctx.finish();
        }
      }
    } else {
      if (done_polls_ >= 3 && impl_->local_sources) ctx.log().info("the remote producers are back");
      done_polls_ = 0;
    }
  }
  void stop(Context& ctx) override {
    impl_->on_stop();
    report(ctx);
  }

 private:
  void report(Context& ctx) {
    for (const auto& [k, v] : impl_->stats->snapshot()) {
      auto& last = last_[k];
      if (v != last) ctx.count(k, v - last);
      last = v;
    }
  }
  // Once a second: a remote end of another type (it never matches) is an error, logged once
  // per topic and counted, and the link goes on (the other topics may be fine).
  void check_types(Context& ctx) {
    for (const auto& m : impl_->type_mismatches()) {
      if (!impl_->mismatch_reported.insert(m.topic).second) continue;
      ctx.log().error("{}", impl_->describe(m));
      ctx.count("dds_type_mismatch/" + m.topic);
    }
  }
  bool poll_, lockstep_;
  std::shared_ptr<HostLink::Impl> impl_;
  std::map<std::string, std::int64_t> last_;
  int done_polls_ = 0;
  int polls_ = 0;
};

}  // namespace

// ---------------------------------------------------------------------------------------------

std::map<std::string, HostSettings> graph_host_settings(const GraphSpec& graph) {
  SettingsSource source;
  // Relative security paths are the graph file's (as `include:` paths are).
  source.base_dir = std::filesystem::path(graph.file).parent_path().string();
  source.where = [&graph](const std::string& path) {
    auto it = graph.host_where.find(path);
    return it == graph.host_where.end() ? std::string() : where(it->second);
  };
  std::map<std::string, HostSettings> out;
  for (const auto& [name, v] : graph.hosts) out.emplace(name, parse_host_settings(name, v, source));
  return out;
}

std::map<std::string, HostTopics> graph_topics(const GraphSpec& graph, const Catalog& catalog) {
  std::map<std::string, HostTopics> out;
  auto hosts = graph_host_settings(graph);
  for (const auto& [name, _] : hosts) out[name];
  auto host_of = [&](const std::string& node) {
    const NodeSpec* n = graph.find(node);
    return n ? n->host : std::string();
  };
  // As HostLink::attach: a topic per producing port with a consumer on another host.
  for (const auto& e : graph.edges) {
    std::string from = host_of(e.from_node), to = host_of(e.to_node);
    if (from == to || from.empty() || to.empty()) continue;
    std::string t = topic_name(e.from_node, e.from_port);
    out[from].publish.insert(t);
    out[to].subscribe.insert(t);
  }
  for (const auto& n : graph.nodes) {
    auto h = hosts.find(n.host);
    if (h == hosts.end() || !h->second.ros2_compatible) continue;
    const NodeType* t = catalog.find(n.type);
    if (!t) continue;
    for (const auto& o : t->contract.outputs())
      if (find_ros2_codec(o.type)) out[n.host].publish.insert(topic_name(n.id, o.name, true));
  }
  for (const auto& c : graph.clients) {
    std::string cl = host_of(c.client_node), sv = host_of(c.server_node);
    if (cl == sv || cl.empty() || sv.empty()) continue;
    std::string req = service_topic(c.server_node, c.service, "request");
    std::string rep = service_topic(c.server_node, c.service, "reply");
    out[cl].publish.insert(req);
    out[cl].subscribe.insert(rep);
    out[sv].subscribe.insert(req);
    out[sv].publish.insert(rep);
  }
  return out;
}

HostLink::HostLink(GraphSpec& graph, Catalog& catalog, const std::string& host, LinkOptions options)
    : impl_(std::make_shared<Impl>()) {
  Impl& I = *impl_;
  I.graph = &graph;
  I.catalog = &catalog;
  I.host = host;
  if (graph.hosts.empty())
    throw std::invalid_argument(
        graph.file + ": the graph declares no hosts (add `hosts:` and `host:` to its nodes)");
  auto hosts = graph_host_settings(graph);
  if (!hosts.count(host)) {
    std::string known;
    for (const auto& [h, _] : hosts) known += (known.empty() ? "" : ", ") + h;
    throw std::invalid_argument(graph.file + ": no host '" + host +
                                "' (the graph declares: " + known + ")");
  }
  I.settings = hosts.at(host);
  I.lockstep = options.lockstep;
  auto sink = options.log_sink;
  if (!sink) {
    auto s = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    s->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
    sink = s;
  }
  I.log = std::make_shared<spdlog::logger>("dds", sink);
  I.log->set_level(spdlog::level::info);
  I.stats = std::make_unique<Stats>(I.log);

  // Check what crosses: a codec for every type, one domain on both ends.
  auto peer_domain = [&](const std::string& other, const SourceLocation& w) {
    const HostSettings& o = hosts.at(other);
    if (o.domain != I.settings.domain)
      throw std::invalid_argument(where(w) + "hosts '" + host + "' (domain " +
                                  std::to_string(I.settings.domain) + ") and '" + other +
                                  "' (domain " + std::to_string(o.domain) +
                                  ") exchange messages but are in different DDS domains");
  };
  for (const auto& e : graph.edges) {
    const NodeSpec* from = graph.find(e.from_node);
    const NodeSpec* to = graph.find(e.to_node);
    if (!from || !to || from->host == to->host || (from->host != host && to->host != host))
      continue;
    I.crosses = true;
    if (to->host == host) I.remote_inputs = true;
    peer_domain(from->host == host ? to->host : from->host, e.where);
    if (!find_codec(e.type))
      throw std::invalid_argument(where(e.where) + "edge " + e.from_node + "/" + e.from_port +
                                  " -> " + e.to_node + "/" + e.to_port + " crosses hosts but " +
                                  e.type + " has no DDS codec (libs/msg/dds/src)");
  }
  for (const auto& c : graph.clients) {
    const NodeSpec* cl = graph.find(c.client_node);
    const NodeSpec* sv = graph.find(c.server_node);
    if (!cl || !sv || cl->host == sv->host || (cl->host != host && sv->host != host)) continue;
    I.crosses = true;
    if (sv->host == host) I.remote_inputs = true;
    peer_domain(cl->host == host ? sv->host : cl->host, c.where);
    for (const auto& ty : {c.request_type, c.reply_type})
      if (!find_codec(ty))
        throw std::invalid_argument(where(c.where) + "service " + c.server_node + "/" + c.service +
                                    " crosses hosts but " + ty + " has no DDS codec");
  }
  for (const auto& n : graph.nodes) {
    if (n.host != host) continue;
    const NodeType* t = catalog.find(n.type);
    if (t && t->contract.is_source()) I.local_sources = true;
  }
  I.lockstep = I.lockstep && I.crosses;  // a host on its own needs no common clock

  // The bookkeeping node, of a type of this link's own: its maker hands the node this link
  // (weakly held, so that the catalog does not keep the link alive). One type name per host, so
  // that links of different hosts can share a catalog (tests run several in one process).
  bool source = !I.local_sources && I.remote_inputs;
  const std::string type = std::string(source ? "dds_link" : "dds_link_passive") + "." + host;
  std::weak_ptr<Impl> weak = impl_;
  if (!catalog.add_in_process(
          type, LinkNode::contract(source),
          [weak](const Params& p, const NodeEnv&) -> std::unique_ptr<Node> {
            return std::make_unique<LinkNode>(p, weak.lock());
          },
          "dfg_dds"))
    throw std::invalid_argument("cannot register the DDS link's node type '" + type +
                                "': " + catalog.failures().back().reason);
  NodeSpec spec;
  spec.id = kNodeId;
  spec.host = host;
  spec.type = type;
  // A host without sources or remote producers ends when its own timers stop: no polling timer.
  bool poll = source || I.local_sources;
  spec.params = Params{{"poll", Value(poll)}, {"lockstep", Value(I.lockstep)}};
  spec.where = SourceLocation{"<dds>", 0, 0};
  graph.nodes.push_back(std::move(spec));
}

HostLink::~HostLink() { close(); }

// attach(): the DDS entities of this host, in the order they must exist. The executor is built
// (its nodes constructed) but not running; every reader and server starts paused until the link
// node's start().
void HostLink::attach(Executor& ex) {
  Impl& I = *impl_;
  if (I.attached) throw std::logic_error("HostLink::attach() twice");
  I.attached = true;
  I.participant = std::make_unique<Participant>(I.settings, "dfg:" + I.graph->name + ":" + I.host);
  I.builtin_writers = dds_create_reader(I.participant->handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION,
                                        nullptr, nullptr);
  I.builtin_readers = dds_create_reader(I.participant->handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION,
                                        nullptr, nullptr);
  DdsStepClock* clock = I.lockstep ? I.make_step_clock() : nullptr;
  const Impl::CrossEdges cross = I.cross_edges();
  std::map<int, const Subscriber*> clock_readers;  // the step clock's topic index -> reader
  I.add_writers(ex, cross.out, clock);
  I.add_readers(ex, cross.in, clock, clock_readers);
  if (I.settings.ros2_compatible) I.add_ros2_mirrors(ex);
  I.add_services(ex, clock);
  I.wait_for_peers();
  // A peer that is there with another type: the graph's two ends disagree; nothing would flow.
  const auto mismatches = I.type_mismatches();
  if (!mismatches.empty()) {
    std::string all;
    for (const auto& m : mismatches) all += (all.empty() ? "" : "; ") + I.describe(m);
    throw std::runtime_error(all);
  }
  if (clock) {
    clock->attach(ex, clock_readers);
    I.log->info("step clock: waiting for every host of the graph");
    if (clock->wait_for_peers(I.interrupted)) I.log->info("step clock: every host is there");
  }
  I.log_endpoints();
}

// The step clock among the hosts that exchange anything (each of them runs with lockstep).
DdsStepClock* HostLink::Impl::make_step_clock() {
  const GraphSpec& g = *graph;
  std::set<std::string> hosts;
  std::map<std::string, std::string> topics;  // every cross-host topic of the graph -> writer
  // the hosts that exchange anything take part (each of them runs with lockstep)
  for (const auto& e : g.edges) {
    const NodeSpec* from = g.find(e.from_node);
    const NodeSpec* to = g.find(e.to_node);
    if (!from || !to || from->host == to->host) continue;
    topics[topic_name(e.from_node, e.from_port)] = from->host;
    hosts.insert(from->host);
    hosts.insert(to->host);
  }
  for (const auto& c : g.clients) {
    const NodeSpec* cl = g.find(c.client_node);
    const NodeSpec* sv = g.find(c.server_node);
    if (!cl || !sv || cl->host == sv->host) continue;
    hosts.insert(cl->host);
    hosts.insert(sv->host);
  }
  clock.real = std::make_unique<DdsStepClock>(
      *participant, g.name, host, std::vector<std::string>(hosts.begin(), hosts.end()),
      std::vector<std::pair<std::string, std::string>>(topics.begin(), topics.end()), log);
  return clock.real.get();
}

HostLink::Impl::CrossEdges HostLink::Impl::cross_edges() const {
  CrossEdges c;
  for (const auto& e : graph->edges) {
    bool from_here = local(e.from_node), to_here = local(e.to_node);
    if (from_here && !to_here) c.out[{e.from_node, e.from_port}].push_back(&e);
    if (to_here && !from_here) c.in[{e.from_node, e.from_port}].push_back(&e);
  }
  return c;
}

// Writers: one per local output port that feeds another host.
void HostLink::Impl::add_writers(Executor& ex, const PortEdges& out_edges, DdsStepClock* clock) {
  for (const auto& [port, edges] : out_edges) {
    const Codec& codec = *find_codec(edges.front()->type);
    std::string topic = topic_name(port.first, port.second);
    TopicQos q = qos_of(edges, settings);
    if (clock) {  // the step clock counts every message: none may be lost or overwritten
      q.reliable = true;
      q.keep_all = true;
    }
    auto pub = std::make_unique<Publisher>(*participant, topic, codec, q, stats.get());
    Publisher* p = pub.get();
    const int index = clock ? clock->topic_index(topic) : -1;
    ex.tap(port.first, port.second, [p, clock, index](const MessagePtr& m) {
      if (p->publish(*m) && clock && index >= 0) clock->count_sent(index);
    });
    std::string peers;
    for (const EdgeSpec* e : edges)
      peers += (peers.empty() ? "" : ", ") + e->to_node + "/" + e->to_port;
    endpoints.push_back(
        {LinkEndpoint::Kind::kWriter, topic, edges.front()->type, peers, q.reliable});
    writers.push_back(std::move(pub));
  }
}

// Readers: one per remote output port feeding nodes here; each sample goes to all of them.
void HostLink::Impl::add_readers(Executor& ex, const PortEdges& in_edges, DdsStepClock* clock,
                                 std::map<int, const Subscriber*>& clock_readers) {
  for (const auto& [port, edges] : in_edges) {
    const Codec& codec = *find_codec(edges.front()->type);
    std::string topic = topic_name(port.first, port.second);
    TopicQos q = qos_of(edges, settings);
    if (clock) {
      q.reliable = true;
      q.keep_all = true;
    }
    std::vector<std::pair<std::string, std::string>> targets;
    for (const EdgeSpec* e : edges) targets.emplace_back(e->to_node, e->to_port);
    Impl* ip = this;
    Executor* exp = &ex;
    auto sub = std::make_unique<Subscriber>(
        *participant, topic, codec, q,
        [ip, exp, targets, clock](MessagePtr m) {
          if (clock) {  // delivered at the next round, at the instant it was sent
            clock->receive(targets, std::move(m));
            return;
          }
          if (!ip->running.load()) return;
          for (const auto& [node, input] : targets) exp->inject(node, input, m);
        },
        stats.get(), /*paused=*/true);
    if (clock) clock_readers[clock->topic_index(topic)] = sub.get();
    endpoints.push_back({LinkEndpoint::Kind::kReader, topic, edges.front()->type,
                         port.first + "/" + port.second, q.reliable});
    readers.push_back(std::move(sub));
  }
}

// ROS 2 mirrors of the local outputs whose types have a ROS 2 message.
void HostLink::Impl::add_ros2_mirrors(Executor& ex) {
  const GraphSpec& g = *graph;
  for (const auto& n : g.nodes) {
    if (n.host != host) continue;
    const NodeType* t = catalog->find(n.type);
    if (!t) continue;
    for (const auto& o : t->contract.outputs()) {
      const Codec* rc = find_ros2_codec(o.type);
      if (!rc) continue;
      TopicQos q;
      q.reliable = true;
      q.depth = (o.type == "dfg.msg.Image" || o.type == "dfg.msg.PointCloud") ? 1 : 10;
      q.max_blocking = from_seconds(settings.max_blocking_time);
      std::string topic = topic_name(n.id, o.name, /*ros2=*/true);
      auto pub = std::make_unique<Publisher>(*participant, topic, *rc, q, stats.get());
      Publisher* p = pub.get();
      ex.tap(n.id, o.name, [p](const MessagePtr& m) {
        if (p->matched() > 0) p->publish(*m);  // no serialization while nobody listens
      });
      endpoints.push_back(
          {LinkEndpoint::Kind::kRos2Mirror, topic, rc->descriptor()->m_typename, "ROS 2", true});
      writers.push_back(std::move(pub));
    }
  }
}

// Services: a client proxy per remote server a local client calls, a server per local service
// that a remote client calls.
void HostLink::Impl::add_services(Executor& ex, DdsStepClock* clock) {
  const GraphSpec& g = *graph;
  std::set<std::pair<std::string, std::string>> served;
  for (const auto& c : g.clients) {
    bool client_here = local(c.client_node), server_here = local(c.server_node);
    if (client_here == server_here) continue;
    // The binding's types: the loader took them from this host's end (LoadOptions::host).
    const Codec& req = *find_codec(c.request_type);
    const Codec& rep = *find_codec(c.reply_type);
    std::string topic = service_topic(c.server_node, c.service, "request");
    if (client_here) {
      auto client = std::make_unique<ServiceClient>(*participant, c.server_node, c.service, req,
                                                    rep, stats.get());
      ServiceClient* cp = client.get();
      const bool lockstep = clock != nullptr;
      ex.bind_remote_client(
          c.client_node, c.client_port, [cp, lockstep](MessagePtr request, Nanos timeout) {
            // Under the step clock simulated time stands still during a call; the server answers
            // between its instants, however long that takes on the wall clock.
            return cp->call(request,
                            lockstep ? std::max<Nanos>(timeout, from_seconds(90)) : timeout);
          });
      endpoints.push_back({LinkEndpoint::Kind::kClient, topic,
                           c.request_type + " -> " + c.reply_type, c.server_node + "/" + c.service,
                           true});
      clients.push_back(std::move(client));
    } else if (served.insert({c.server_node, c.service}).second) {
      Executor* exp = &ex;
      std::string node = c.server_node, service = c.service;
      auto server = std::make_unique<ServiceServer>(
          *participant, c.server_node, c.service, req, rep,
          [exp, node, service, clock](MessagePtr request, Nanos timeout) {
            if (clock)  // served on the executor's thread between two instants
              return clock->serve(
                  [=] { return exp->call_service(node, service, request, timeout); });
            return exp->call_service(node, service, request, timeout);
          },
          stats.get(), /*paused=*/true);
      endpoints.push_back({LinkEndpoint::Kind::kServer, topic,
                           c.request_type + " -> " + c.reply_type,
                           c.client_node + "/" + c.client_port, true});
      servers.push_back(std::move(server));
    }
  }
}

// Before anything runs: give the other hosts' readers and servers time to appear, so that the
// first messages are not written to nobody (a volatile topic keeps nothing for late joiners).
void HostLink::Impl::wait_for_peers() {
  if (settings.wait_for_peers > 0 && (!writers.empty() || !clients.empty())) {
    auto end =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(settings.wait_for_peers);
    auto all_there = [&] {
      for (const auto& w : writers)
        if (w->matched() == 0 && !w->codec().ros2()) return false;
      for (const auto& c : clients)
        if (c->servers() == 0) return false;
      return true;
    };
    // A peer of another type never matches: the caller reports it as soon as it is seen
    // rather than after the whole wait (checked every 100 ms; it reads the builtin topics).
    int polls = 0;
    auto disagreeing_peer = [&] { return ++polls % 10 == 0 && !type_mismatches().empty(); };
    while (!all_there() && !interrupted.load() && std::chrono::steady_clock::now() < end &&
           !disagreeing_peer())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!type_mismatches().empty()) {
      // The other host checks once a second: stay long enough for it to see this end too.
      const auto grace = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
      while (!interrupted.load() && std::chrono::steady_clock::now() < grace)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      return;
    }
    if (interrupted.load())
      log->info("interrupted while waiting for peers");
    else if (!all_there())
      log->warn(
          "not every remote reader or server appeared within {} s (wait_for_peers): starting "
          "anyway",
          settings.wait_for_peers);
    else
      std::this_thread::sleep_for(
          std::chrono::milliseconds(20));  // the readers' side of the match settles
  }
}

std::vector<HostLink::Impl::Mismatch> HostLink::Impl::type_mismatches() {
  std::vector<Mismatch> out;
  if (builtin_writers <= 0 || builtin_readers <= 0) return out;
  // This host's unmatched endpoints by topic, with their wire type (matched ones agree).
  std::map<std::string, std::string> our_readers, our_writers;
  for (const auto& r : readers)
    if (r->matched() == 0) our_readers[r->topic()] = r->codec().descriptor()->m_typename;
  for (const auto& w : writers)
    if (w->matched() == 0 && !w->codec().ros2())
      our_writers[w->topic()] = w->codec().descriptor()->m_typename;
  if (our_readers.empty() && our_writers.empty()) return out;
  dds_guid_t self;
  dds_get_guid(participant->handle(), &self);
  constexpr int kMax = 256;
  void* samples[kMax];
  dds_sample_info_t infos[kMax];
  for (int pass = 0; pass < 2; ++pass) {
    // remote writers against our readers, remote readers against our writers
    const dds_entity_t rd = pass == 0 ? builtin_writers : builtin_readers;
    const auto& ours = pass == 0 ? our_readers : our_writers;
    if (ours.empty()) continue;
    std::fill(std::begin(samples), std::end(samples), nullptr);
    const int n = dds_read(rd, samples, infos, kMax, kMax);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (std::memcmp(e->participant_key.v, self.v, sizeof self.v) == 0 || !e->topic_name ||
          !e->type_name)
        continue;
      auto it = ours.find(e->topic_name);
      if (it == ours.end() || it->second == e->type_name) continue;
      out.push_back({it->first, it->second, e->type_name, pass == 0 ? "writer" : "reader"});
    }
    if (n > 0) dds_return_loan(rd, samples, n);
  }
  return out;
}

std::string HostLink::Impl::describe(const Mismatch& m) const {
  auto dfg_type = [](const std::string& wire) {
    const Codec* c = find_codec_by_wire_type(wire);
    return c ? std::string(c->type_name()) : wire;
  };
  // The edges of this host on that topic, by name, so that the message points at the graph.
  std::string edges;
  for (const auto& e : graph->edges)
    if (topic_name(e.from_node, e.from_port) == m.topic && (local(e.from_node) || local(e.to_node)))
      edges += (edges.empty() ? "" : ", ") + e.from_node + "/" + e.from_port + " -> " + e.to_node +
               "/" + e.to_port;
  return "edge " + edges + " (topic " + m.topic + "): this host (" + host + ") " +
         (m.peer == "writer" ? "reads " : "writes ") + dfg_type(m.ours) + ", but a " + m.peer +
         " on another host " + (m.peer == "writer" ? "writes " : "reads ") + dfg_type(m.theirs) +
         ": the two ends of the edge disagree (check each host with `dfg validate GRAPH --host H`, "
         "the whole graph on a machine with every node with `dfg validate GRAPH`)";
}

void HostLink::Impl::log_endpoints() const {
  static const char* kKind[] = {"writes", "reads", "mirrors", "calls", "serves"};
  for (const auto& e : endpoints)
    log->info("{} {} ({}{}) {} {}", kKind[static_cast<int>(e.kind)], e.topic, e.type,
              e.reliable ? "" : ", best effort",
              e.kind == LinkEndpoint::Kind::kReader ? "from" : "for", e.peer);
  auto join = [](const std::vector<std::string>& v, const char* none) {
    std::string p;
    for (const auto& x : v) p += (p.empty() ? "" : " ") + x;
    return p.empty() ? std::string(none) : p;
  };
  log->info("host '{}' on DDS domain {}, partition {} (interface {}, peers {}), security {}", host,
            settings.domain, join(settings.partitions, "default"),
            settings.interface.empty() ? "auto" : settings.interface, join(settings.peers, "none"),
            settings.security.enabled() ? "on (" + settings.security.identity_certificate + ")"
                                        : std::string("off"));
}

void HostLink::Impl::close() {
  std::lock_guard<std::mutex> lock(mu);
  if (closed) return;
  closed = true;
  running.store(false);
  clock.leave();  // calls waiting for this host are answered; no new ones are served
  for (auto& r : readers) r->pause();
  // Let the remote readers acknowledge what was written (reliable topics), within ack_timeout.
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(settings.ack_timeout);
  for (auto& w : writers) {
    if (w->matched() == 0) continue;
    auto left =
        std::chrono::duration_cast<std::chrono::nanoseconds>(end - std::chrono::steady_clock::now())
            .count();
    if (left <= 0 || !w->wait_for_acks(left)) {
      log->warn("{}: not every reader acknowledged within {} s", w->topic(), settings.ack_timeout);
      break;
    }
  }
  clients.clear();
  servers.clear();
  readers.clear();
  writers.clear();
  clock.real.reset();
  if (builtin_writers > 0) dds_delete(builtin_writers);
  if (builtin_readers > 0) dds_delete(builtin_readers);
  builtin_writers = builtin_readers = 0;
  participant.reset();  // deletes the participant (and the domain with the last one)
}

void HostLink::close() { impl_->close(); }
void HostLink::interrupt() { impl_->interrupted.store(true); }
const HostSettings& HostLink::settings() const { return impl_->settings; }
const std::vector<LinkEndpoint>& HostLink::endpoints() const { return impl_->endpoints; }
std::map<std::string, std::int64_t> HostLink::counters() const { return impl_->stats->snapshot(); }
bool HostLink::crosses() const { return impl_->crosses; }
StepClock* HostLink::step_clock() { return impl_->lockstep ? &impl_->clock : nullptr; }

}  // namespace dfg::dds
