#include "dfg/dds/exposure.hpp"

#include <spdlog/logger.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <stdexcept>

#include "dfg/dds/codec.hpp"
#include "dfg/dds/endpoint.hpp"
#include "dfg/dds/participant.hpp"

namespace dfg::dds {

namespace {

std::string where(const SourceLocation& w) {
  return w.file.empty() || w.line == 0
             ? (w.file.empty() ? std::string() : w.file + ": ")
             : w.file + ":" + std::to_string(w.line) + ":" + std::to_string(w.column) + ": ";
}

/// Large messages keep only the newest sample for a late or slow reader; the others a few.
int history_depth(const std::string& type) {
  for (const char* big : {"dfg.msg.Image", "dfg.msg.PointCloud", "dfg.msg.Mesh",
                          "dfg.msg.OccupancyMap", "dfg.msg.KeyImage"})
    if (type == big) return 1;
  return 10;
}

}  // namespace

struct Exposure::Impl {
  struct Output {
    std::string node, port, type;
    const Codec* codec = nullptr;
  };
  std::vector<Output> outputs;  // what this process writes
  std::vector<std::string> left_out;
  HostSettings settings;
  std::string participant_name;
  std::shared_ptr<spdlog::logger> log;
  std::unique_ptr<Stats> stats;
  std::unique_ptr<Participant> participant;
  std::vector<std::unique_ptr<Publisher>> writers;
  std::vector<LinkEndpoint> endpoints;
};

Exposure::Exposure(const GraphSpec& graph, const std::string& host,
                   std::shared_ptr<spdlog::sinks::sink> log_sink)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  if (!log_sink) {
    auto s = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    s->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
    log_sink = s;
  }
  I.log = std::make_shared<spdlog::logger>("dds", log_sink);
  I.stats = std::make_unique<Stats>(I.log);
  const bool split = !host.empty() && !graph.hosts.empty();
  I.settings = split ? graph_host_settings(graph).at(host) : parse_host_settings("local", Value());
  I.participant_name = "dfg:" + graph.name + ":" + (host.empty() ? "local" : host) + ":expose";
  for (const auto& x : graph.expose) {
    const std::string ref = x.node + "/" + x.port;
    const NodeSpec* n = graph.find(x.node);
    if (!n) continue;  // the loader checked it
    if (split && n->host != host) {
      I.left_out.push_back(ref + ": node '" + x.node + "' runs on host '" + n->host + "'");
      continue;
    }
    std::string crosses;
    if (split)
      for (const auto& e : graph.edges) {
        if (e.from_node != x.node || e.from_port != x.port) continue;
        const NodeSpec* to = graph.find(e.to_node);
        if (to && to->host != n->host) crosses = to->host;
      }
    if (!crosses.empty()) {
      I.left_out.push_back(ref + ": on DDS already (it crosses to host '" + crosses + "')");
      continue;
    }
    const Codec* codec = find_codec(x.type);
    if (!codec)
      throw std::invalid_argument(where(x.where) + "cannot expose " + ref + ": " + x.type +
                                  " has no DDS codec (libs/msg/dds/src)");
    I.outputs.push_back({x.node, x.port, x.type, codec});
  }
}

Exposure::~Exposure() { close(); }

void Exposure::attach(Executor& ex) {
  Impl& I = *impl_;
  for (const auto& s : I.left_out) I.log->info("not exposed here: {}", s);
  if (I.outputs.empty()) return;
  I.participant = std::make_unique<Participant>(I.settings, I.participant_name);
  for (const auto& o : I.outputs) {
    TopicQos q;
    q.reliable = true;  // matches reliable and best-effort readers alike
    q.depth = history_depth(o.type);
    q.max_blocking = from_seconds(I.settings.max_blocking_time);
    const std::string topic = topic_name(o.node, o.port);
    auto pub = std::make_unique<Publisher>(*I.participant, topic, *o.codec, q, I.stats.get());
    Publisher* p = pub.get();
    ex.tap(o.node, o.port, [p](const MessagePtr& m) {
      if (p->matched() > 0) p->publish(*m);  // no serialization while nobody looks
    });
    I.endpoints.push_back({LinkEndpoint::Kind::kWriter, topic, o.type, "inspection", true});
    I.log->info("exposes {} ({}) for inspection on DDS domain {}", topic, o.type,
                I.settings.domain);
    I.writers.push_back(std::move(pub));
  }
}

void Exposure::close() {
  Impl& I = *impl_;
  I.writers.clear();
  I.participant.reset();
}

const std::vector<LinkEndpoint>& Exposure::endpoints() const { return impl_->endpoints; }
const std::vector<std::string>& Exposure::left_out() const { return impl_->left_out; }
std::map<std::string, std::int64_t> Exposure::counters() const { return impl_->stats->snapshot(); }

}  // namespace dfg::dds
