#pragma once
// Exposure: outputs published on DDS for inspection with `dfg topic echo|hz|list`, though no
// edge crosses hosts there. The graph file's `expose: [node/port, ...]` and `dfg run --expose`
// name them (GraphSpec::expose). Without them only the edges that cross hosts are on DDS.
//
//   Exposure exposure(g, "drone");   // the host this process runs ("" when it runs them all)
//   Executor ex(g, catalog, o);
//   exposure.attach(ex);             // a participant, a writer per output, taps
//   ex.run();
//   exposure.close();
//
// Each output is written on its edge's topic name ("dfg/<node>/<port>"), so `dfg topic` finds
// it where it would find the edge if it crossed hosts. A message is serialized only while a
// reader is matched: exposing costs nothing while nobody looks. Outputs of another host's nodes
// are that host's to expose; an output that crosses to another host is on DDS already (its
// HostLink writer), and is not written twice.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dfg/dds/host_link.hpp"
#include "dfg/executor.hpp"
#include "dfg/graph.hpp"

namespace spdlog::sinks {
class sink;
}

namespace dfg::dds {

class Exposure {
 public:
  /// Joins with `host`'s DDS settings (domain, partitions, security), or the defaults when the
  /// graph declares no hosts or `host` is "". Throws std::invalid_argument naming the output
  /// (and its place) when its type has no DDS codec.
  Exposure(const GraphSpec& graph, const std::string& host,
           std::shared_ptr<spdlog::sinks::sink> log_sink = {});
  ~Exposure();
  Exposure(const Exposure&) = delete;
  Exposure& operator=(const Exposure&) = delete;

  /// Creates the participant and a writer per exposed output of this host, and taps `ex`
  /// (built from the same graph, not yet running). Nothing to expose here: creates nothing.
  void attach(Executor& ex);
  /// Deletes every DDS entity (after ex.run()).
  void close();

  /// The writers attach() created (kind kWriter, peer "inspection").
  const std::vector<LinkEndpoint>& endpoints() const;
  /// The outputs that were named but are not written by this process, each with the reason.
  const std::vector<std::string>& left_out() const;
  /// Write failures, e.g. "dds_write_failed/dfg/gate/key_image": 1.
  std::map<std::string, std::int64_t> counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dfg::dds
