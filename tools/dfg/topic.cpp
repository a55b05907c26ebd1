// `dfg topic list|echo|hz`: look at the DDS topics of a running split graph.
#include <signal.h>

#include <atomic>
#include <cstdio>

#include "commands.hpp"
#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"
#ifdef DFG_HAVE_DDS
#include "dfg/dds/host_link.hpp"
#include "dfg/dds/inspect.hpp"
#endif

namespace dfg::cli {

#ifdef DFG_HAVE_DDS
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

int cmd_topic(const TopicArgs& a) {
  dds::HostSettings s = dds::parse_host_settings("observer", Value());
  if (!a.graph.empty()) {
    Catalog catalog = Catalog::from_search_path();
    GraphSpec g;
    try {
      g = load_graph(a.graph, catalog);
      auto hosts = dds::graph_host_settings(g);
      if (hosts.empty()) {
        std::fprintf(stderr, "%s declares no hosts\n", a.graph.c_str());
        return 1;
      }
      std::string h = a.host.empty() ? hosts.begin()->first : a.host;
      if (!hosts.count(h)) {
        std::fprintf(stderr, "%s declares no host '%s'\n", a.graph.c_str(), h.c_str());
        return 1;
      }
      s = hosts.at(h);
    } catch (const GraphError& e) {
      for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
      return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 1;
    }
  }
  if (a.domain >= 0) s.domain = a.domain;
  if (!a.partition.empty()) s.partitions = {a.partition};
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  try {
    if (a.action == "list") {
      auto topics = dds::list_topics(s, a.wait);
      std::printf("%-34s %-40s %-32s %4s %4s  %s\n", "topic", "DDS type", "dfg type", "pub", "sub",
                  "writers / readers");
      for (const auto& t : topics) {
        std::string w, r;
        for (const auto& x : t.writers_from) w += (w.empty() ? "" : ", ") + x;
        for (const auto& x : t.readers_from) r += (r.empty() ? "" : ", ") + x;
        std::printf("%-34s %-40s %-32s %4d %4d  %s / %s\n", t.name.c_str(), t.type.c_str(),
                    t.dfg_type.empty() ? "?" : t.dfg_type.c_str(), t.publishers, t.subscribers,
                    w.empty() ? "-" : w.c_str(), r.empty() ? "-" : r.c_str());
      }
      if (topics.empty())
        std::fprintf(stderr, "no topics found on domain %d within %.1f s\n", s.domain, a.wait);
      return 0;
    }
    dds::WatchOptions o;
    o.count = a.count;
    o.duration = a.duration;
    o.window = a.window;
    o.stop = &g_stop;
    return a.action == "echo" ? dds::echo_topic(s, a.topic, o, stdout)
                              : dds::hz_topic(s, a.topic, o, stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
#else
int cmd_topic(const TopicArgs&) {
  std::fprintf(
      stderr,
      "error: this dfg was built without the DDS transport (cyclonedds-dev, cyclonedds-tools)\n");
  return 1;
}
#endif

}  // namespace dfg::cli
