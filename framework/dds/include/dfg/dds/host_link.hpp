#pragma once
// HostLink: runs one host of a split graph. `dfg run GRAPH --host H` does, in this order:
//
//   GraphSpec g = load_graph(...);
//   dfg::dds::HostLink link(g, catalog, "H");     // adds its bookkeeping node "dds.link" to g
//   RunOptions o; o.host = "H";
//   Executor ex(g, catalog, o);
//   link.attach(ex);                               // DDS entities, taps, injects, clients
//   ex.run();
//   link.close();                                  // waits for acknowledgements, deletes all
//
// Every edge whose producer runs here and whose consumer runs on another host becomes a DDS
// writer fed by Executor::tap(); every edge the other way a reader whose samples go to
// Executor::inject(). The topic is named after the producing port ("dfg/source/image"), so all
// consumers of one port share it. Service clients whose server is remote are bound with
// Executor::bind_remote_client (request/reply topics, see service.hpp); local servers with
// remote clients are served through Executor::call_service.
//
// QoS from the edge: reliable, KEEP_LAST of the edge's queue depth (KEEP_ALL for policy block),
// except an Image edge with queue 1 (not block), which is best effort depth 1; a deadline where
// the edge gives one (its misses are counted "dds_deadline_missed/<topic>" and logged).
//
// The "dds.link" node: samples are injected only between its start() and stop(), so no node sees
// a message before its own start(). On a host without sources of its own, it is a source that
// finishes once every remote producer it had matched has gone (the producing host ended), so
// the consumer host ends after its producers; otherwise the host's sources decide. It adds the
// transport's counters (drops by reason, deadline misses) to the run's metrics.
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "dfg/dds/settings.hpp"
#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"

namespace spdlog {
class logger;
}
namespace spdlog::sinks {
class sink;
}

namespace dfg::dds {

struct LinkOptions {
  std::shared_ptr<spdlog::sinks::sink> log_sink;  ///< default: stderr
  /// Run under the distributed deterministic clock: give step_clock() to the executor
  /// (RunOptions::step_clock, clock deterministic); every host of the graph must do the same.
  bool lockstep = false;
};

/// What a link created, for humans and tests.
struct LinkEndpoint {
  enum class Kind { kWriter, kReader, kRos2Mirror, kClient, kServer } kind;
  std::string topic, type;
  std::string peer;  ///< consumers (writers) / producer (readers) / server (clients) as node/port
  bool reliable = true;
};

class HostLink {
 public:
  /// Throws std::invalid_argument when the graph declares no hosts or not `host`, or when a
  /// type crossing hosts has no codec.
  HostLink(GraphSpec& graph, Catalog& catalog, const std::string& host, LinkOptions options = {});
  ~HostLink();
  HostLink(const HostLink&) = delete;
  HostLink& operator=(const HostLink&) = delete;

  /// Creates the DDS entities for `ex` (constructed from the same graph with RunOptions::host
  /// = host). Call before ex.run().
  void attach(Executor& ex);
  /// After ex.run(): waits (ack_timeout) for remote readers to acknowledge, deletes every entity.
  void close();
  /// Ends a wait for peers in attach() early (from a signal-handling thread). Thread-safe.
  void interrupt();

  const HostSettings& settings() const;
  const std::vector<LinkEndpoint>& endpoints() const;
  /// The transport's counters (e.g. "dds_dropped_nan/dfg/pose/pose": 2).
  std::map<std::string, std::int64_t> counters() const;
  /// Whether this host crosses to another at all.
  bool crosses() const;
  /// With LinkOptions::lockstep: the clock for RunOptions::step_clock (valid while this link
  /// lives); nullptr otherwise. See src/step_clock.hpp for the protocol.
  StepClock* step_clock();

  /// The id of the bookkeeping node added to the graph.
  static constexpr const char* kNodeId = "dds.link";

  struct Impl;  ///< host_link.cpp

 private:
  std::shared_ptr<Impl> impl_;
};

/// The settings of every host the graph declares (for tools: `dfg topic` joins a graph's domain).
/// Relative security paths are resolved against the graph file's folder; errors name the line.
std::map<std::string, HostSettings> graph_host_settings(const GraphSpec& graph);

/// The DDS topics a host writes and reads when it runs its part of `graph` (what its DDS
/// Security permissions must grant, see tools/dds_security/): edges to and from other hosts,
/// ROS 2 mirrors, service requests and replies. The same topics HostLink::attach creates.
struct HostTopics {
  std::set<std::string> publish, subscribe;
};
std::map<std::string, HostTopics> graph_topics(const GraphSpec& graph, const Catalog& catalog);

}  // namespace dfg::dds
