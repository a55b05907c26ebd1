// `dfg security topics GRAPH`: what each host of a split graph writes and reads over DDS, in a
// form tools/dds_security/make_security.sh turns into the permissions document.
#include <cstdio>

#include "commands.hpp"
#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"
#ifdef DFG_HAVE_DDS
#include "dfg/dds/host_link.hpp"
#endif

namespace dfg::cli {

#ifdef DFG_HAVE_DDS
int cmd_security_topics(const std::string& graph, const std::vector<std::string>& set) {
  Catalog catalog = Catalog::from_search_path();
  try {
    LoadOptions o;
    o.overrides = set;
    GraphSpec g = load_graph(graph, catalog, o);
    if (g.hosts.empty()) {
      std::fprintf(stderr, "%s declares no hosts: nothing crosses DDS\n", graph.c_str());
      return 1;
    }
    auto hosts = dds::graph_host_settings(g);
    auto topics = dds::graph_topics(g, catalog);
    // One line per fact, words separated by single spaces (topic names have no spaces):
    //   graph NAME / host NAME domain D partitions P1,P2|- / publish HOST TOPIC / subscribe ...
    std::printf("graph %s\n", g.name.c_str());
    for (const auto& [name, s] : hosts) {
      std::string parts;
      for (const auto& p : s.partitions) parts += (parts.empty() ? "" : ",") + p;
      std::printf("host %s domain %d partitions %s\n", name.c_str(), s.domain,
                  parts.empty() ? "-" : parts.c_str());
    }
    for (const auto& [name, t] : topics) {
      for (const auto& x : t.publish) std::printf("publish %s %s\n", name.c_str(), x.c_str());
      for (const auto& x : t.subscribe) std::printf("subscribe %s %s\n", name.c_str(), x.c_str());
    }
    return 0;
  } catch (const GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
  return 1;
}
#else
int cmd_security_topics(const std::string&, const std::vector<std::string>&) {
  std::fprintf(stderr, "dfg was built without Cyclone DDS (cyclonedds-dev): no DDS security\n");
  return 1;
}
#endif

}  // namespace dfg::cli
