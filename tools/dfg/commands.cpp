#include "commands.hpp"

#include <pthread.h>
#include <signal.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include <spdlog/sinks/stdout_color_sinks.h>

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"
#ifdef DFG_HAVE_DDS
#include "dfg/dds/host_link.hpp"
#endif
#ifdef DFG_HAVE_RECORD
#include "dfg/record/record.hpp"
#endif

namespace dfg::cli {

namespace {

void print_failures(const Catalog& catalog) {
  for (const auto& f : catalog.failures())
    std::fprintf(stderr, "warning: plugin %s: %s\n", f.path.c_str(), f.reason.c_str());
}

std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

std::string range_text(const ParamSpec& p) {
  std::string r;
  if (p.min || p.max) {
    r = " [" + (p.min ? Value(*p.min).to_string() : std::string("-inf")) + ", " +
        (p.max ? Value(*p.max).to_string() : std::string("inf")) + "]";
  }
  if (!p.choices.empty()) {
    r += " {";
    for (std::size_t i = 0; i < p.choices.size(); ++i) r += (i ? "|" : "") + p.choices[i];
    r += "}";
  }
  return r;
}

void print_type(const NodeType& t) {
  const Contract& c = t.contract;
  std::printf("%s%s\n  %s\n  plugin: %s\n", t.name.c_str(), c.is_source() ? "  (source)" : "",
              c.doc().c_str(), t.plugin.c_str());
  if (!c.inputs().empty()) {
    std::printf("  inputs:\n");
    for (const auto& p : c.inputs())
      std::printf("    %-18s %-26s queue %d %s%s  %s\n", p.name.c_str(), p.type.c_str(),
                  p.queue.depth, to_string(p.queue.policy), p.optional ? ", optional" : "",
                  p.doc.c_str());
  }
  if (!c.sync_groups().empty()) {
    std::printf("  sync:\n");
    for (const auto& g : c.sync_groups()) {
      std::string members;
      for (const auto& i : g.inputs) members += (members.empty() ? "" : ", ") + i;
      std::printf("    %-12s %s\n", to_string(g.policy), members.c_str());
    }
  }
  if (!c.outputs().empty()) {
    std::printf("  outputs:\n");
    for (const auto& p : c.outputs())
      std::printf("    %-18s %-26s %s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str());
  }
  if (!c.services().empty()) {
    std::printf("  services:\n");
    for (const auto& s : c.services())
      std::printf("    %-18s %s -> %s  %s\n", s.name.c_str(), s.request_type.c_str(),
                  s.reply_type.c_str(), s.doc.c_str());
  }
  if (!c.clients().empty()) {
    std::printf("  clients:\n");
    for (const auto& s : c.clients())
      std::printf("    %-18s %s -> %s  %s\n", s.name.c_str(), s.request_type.c_str(),
                  s.reply_type.c_str(), s.doc.c_str());
  }
  if (!c.params().empty()) {
    std::printf("  parameters:\n");
    for (const auto& p : c.params())
      std::printf("    %-22s %-15s = %-14s%s  %s\n", p.name.c_str(), ParamSpec::type_name(p.type),
                  p.default_value.to_string().c_str(), range_text(p).c_str(), p.doc.c_str());
  }
}

void print_type_json(const NodeType& t, bool last) {
  const Contract& c = t.contract;
  std::printf("  {\"type\": %s, \"doc\": %s, \"source\": %s, \"plugin\": %s,\n",
              json_str(t.name).c_str(), json_str(c.doc()).c_str(), c.is_source() ? "true" : "false",
              json_str(t.plugin).c_str());
  auto ports = [](const char* key, const std::vector<PortSpec>& ps) {
    std::printf("   %s: [", json_str(key).c_str());
    for (std::size_t i = 0; i < ps.size(); ++i)
      std::printf("%s{\"name\": %s, \"type\": %s, \"optional\": %s}", i ? ", " : "",
                  json_str(ps[i].name).c_str(), json_str(ps[i].type).c_str(),
                  ps[i].optional ? "true" : "false");
    std::printf("],\n");
  };
  ports("inputs", c.inputs());
  ports("outputs", c.outputs());
  auto services = [](const char* key, const std::vector<ServiceSpec>& ss) {
    std::printf("   %s: [", json_str(key).c_str());
    for (std::size_t i = 0; i < ss.size(); ++i)
      std::printf("%s{\"name\": %s, \"request\": %s, \"reply\": %s}", i ? ", " : "",
                  json_str(ss[i].name).c_str(), json_str(ss[i].request_type).c_str(),
                  json_str(ss[i].reply_type).c_str());
    std::printf("],\n");
  };
  services("services", c.services());
  services("clients", c.clients());
  std::printf("   \"params\": [");
  for (std::size_t i = 0; i < c.params().size(); ++i) {
    const auto& p = c.params()[i];
    std::printf("%s{\"name\": %s, \"type\": %s, \"default\": %s, \"doc\": %s}", i ? ", " : "",
                json_str(p.name).c_str(), json_str(ParamSpec::type_name(p.type)).c_str(),
                json_str(p.default_value.to_string()).c_str(), json_str(p.doc).c_str());
  }
  std::printf("]}%s\n", last ? "" : ",");
}

bool load(const std::string& path, const std::vector<std::string>& set, const Catalog& catalog,
          GraphSpec& out) {
  export_graph_dir(path);
  try {
    LoadOptions o;
    o.overrides = set;
    out = load_graph(path, catalog, o);
    return true;
  } catch (const GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    std::fprintf(stderr, "%zu error%s in %s\n", e.diagnostics().size(),
                 e.diagnostics().size() == 1 ? "" : "s", path.c_str());
    return false;
  }
}

}  // namespace

void export_graph_dir(const std::string& graph_path) {
  // Nodes that take file parameters (scenes, datasets, calibrations) resolve relative paths
  // against the graph file's folder first; the command tells them where that is. An explicit
  // DFG_GRAPH_DIR from the user wins.
  auto slash = graph_path.rfind('/');
  std::string dir = slash == std::string::npos ? std::string(".") : graph_path.substr(0, slash);
  setenv("DFG_GRAPH_DIR", dir.c_str(), 0);
}

int cmd_nodes(const std::string& type, bool json) {
  Catalog catalog = Catalog::from_search_path();
  print_failures(catalog);
  if (!type.empty()) {
    const NodeType* t = catalog.find(type);
    if (!t) {
      std::string near;
      for (const auto& n : catalog.nearest(type)) near += (near.empty() ? "" : ", ") + n;
      std::fprintf(stderr, "unknown node type '%s'%s\n", type.c_str(),
                   near.empty() ? "" : (" (nearest: " + near + ")").c_str());
      return 1;
    }
    if (json) {
      std::printf("[\n");
      print_type_json(*t, true);
      std::printf("]\n");
    } else {
      print_type(*t);
    }
    return 0;
  }
  if (json) std::printf("[\n");
  std::size_t i = 0;
  for (const auto& [name, t] : catalog.types()) {
    if (json)
      print_type_json(t, ++i == catalog.types().size());
    else {
      print_type(t);
      std::printf("\n");
    }
  }
  if (json) std::printf("]\n");
  if (catalog.types().empty()) {
    std::fprintf(stderr, "no node types found; search path:");
    for (const auto& d : Catalog::default_search_path()) std::fprintf(stderr, " %s", d.c_str());
    std::fprintf(stderr, "\n");
    return 1;
  }
  return 0;
}

int cmd_validate(const std::string& graph, const std::vector<std::string>& set) {
  Catalog catalog = Catalog::from_search_path();
  GraphSpec g;
  if (!load(graph, set, catalog, g)) return 1;
  print_failures(catalog);
#ifdef DFG_HAVE_DDS
  // The hosts' DDS settings too: a missing security file is reported here, with its line.
  try {
    dds::graph_host_settings(g);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
#endif
  std::printf("%s: ok (%zu nodes, %zu edges, %zu service clients)\n", graph.c_str(), g.nodes.size(),
              g.edges.size(), g.clients.size());
  return 0;
}

int cmd_graph(const std::string& graph, const std::string& format,
              const std::vector<std::string>& set) {
  Catalog catalog = Catalog::from_search_path();
  GraphSpec g;
  if (!load(graph, set, catalog, g)) return 1;
  std::fputs((format == "mermaid" ? to_mermaid(g) : to_dot(g)).c_str(), stdout);
  return 0;
}

int cmd_run(const RunArgs& args) {
  tune_process_allocator();
  // SIGINT/SIGTERM go to one thread that asks the executor to drain and stop; a second one
  // ends the process at once. Blocked here so that no worker thread receives them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);  // internal: "the run is over"
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  Catalog catalog = Catalog::from_search_path();
  GraphSpec g;
  if (!load(args.graph, args.set, catalog, g)) return 1;
  // Opened before the run: a path that cannot be written is an error now, not after the flight.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> metrics_file(nullptr, &std::fclose);
  if (!args.metrics.empty()) {
    metrics_file.reset(std::fopen(args.metrics.c_str(), "w"));
    if (!metrics_file) {
      std::fprintf(stderr, "error: cannot write the metrics to '%s': %s\n", args.metrics.c_str(),
                   std::strerror(errno));
      return 1;
    }
  }
  RunOptions o;
  if (args.duration > 0) o.duration = args.duration;
  if (!args.clock.empty())
    o.clock = args.clock == "deterministic" ? ClockKind::kDeterministic : ClockKind::kWall;
  o.trace_path = args.trace;
  o.workers = args.workers;
  o.host = args.host;
  // One sink for the executor's and the transport's loggers, so that their lines interleave.
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  sink->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
  o.log_sink = sink;
  int status = 0;
  try {
#ifdef DFG_HAVE_DDS
    std::unique_ptr<dds::HostLink> link;
    if (!args.host.empty()) {
      dds::LinkOptions lo;
      lo.log_sink = sink;
      // Under the deterministic clock the hosts take the same simulated instants together
      // (framework/dds/src/step_clock.hpp): every host of the graph must run so.
      lo.lockstep = o.clock.value_or(g.clock) == ClockKind::kDeterministic;
      link = std::make_unique<dds::HostLink>(g, catalog, args.host, lo);
      o.step_clock = link->step_clock();  // nullptr unless lockstep and crossing
    }
#else
    if (!args.host.empty()) {
      std::fprintf(
          stderr,
          "error: --host needs the DDS transport, which this dfg was built without (install "
          "cyclonedds-dev and cyclonedds-tools, then rebuild)\n");
      return 1;
    }
#endif
#ifdef DFG_HAVE_RECORD
    std::unique_ptr<record::Recording> recording;
    if (!args.record.empty()) {
      record::RecordOptions ro;
      ro.edges = args.record_edges;
      ro.mcap.compression = args.record_compression == "none" ? "" : args.record_compression;
      ro.clock = o.clock.value_or(g.clock) == ClockKind::kDeterministic ? "deterministic" : "wall";
      ro.host = args.host;
      recording = std::make_unique<record::Recording>(g, catalog, args.record, ro);
      for (const auto& s : recording->skipped())
        std::fprintf(stderr, "note: not recorded (no DDS codec): %s\n", s.c_str());
    }
#else
    if (!args.record.empty()) {
      std::fprintf(
          stderr,
          "error: --record needs MCAP recording, which this dfg was built without (install "
          "cyclonedds-dev and libzstd-dev, then rebuild)\n");
      return 1;
    }
#endif
    Executor ex(g, catalog, o);
#ifdef DFG_HAVE_RECORD
    if (recording) recording->attach(ex);
#endif
#ifdef DFG_HAVE_DDS
    dds::HostLink* lp = link.get();
#else
    void* lp = nullptr;
#endif
    std::thread watcher([&ex, lp, signals] {
      int sig = 0;
      int count = 0;
      for (;;) {
        if (sigwait(&signals, &sig) != 0 || sig == SIGUSR1) return;
        if (++count == 1) {
          std::fprintf(stderr,
                       "\n%s: stopping (draining in-flight messages; again to quit at once)\n",
                       sig == SIGINT ? "SIGINT" : "SIGTERM");
#ifdef DFG_HAVE_DDS
          if (lp) lp->interrupt();  // a wait for peers in attach() ends
#else
          (void)lp;
#endif
          ex.request_stop(sig == SIGINT ? "SIGINT" : "SIGTERM");
        } else {
          std::_Exit(130);
        }
      }
    });
    struct StopWatcher {
      std::thread& t;
      ~StopWatcher() {
        pthread_kill(t.native_handle(), SIGUSR1);
        t.join();
      }
    } stop_watcher{watcher};
#ifdef DFG_HAVE_DDS
    if (link) link->attach(ex);
#endif
    RunResult r = ex.run();
#ifdef DFG_HAVE_DDS
    if (link) link->close();  // acknowledgements awaited, every DDS entity deleted
#endif
#ifdef DFG_HAVE_RECORD
    if (recording) {
      recording->close(r.end_time);
      if (!args.quiet)
        std::fprintf(stderr, "recorded %llu messages on %zu channels into %s (%.1f MB)\n",
                     static_cast<unsigned long long>(recording->messages()),
                     recording->topics().size(), args.record.c_str(),
                     static_cast<double>(recording->bytes()) / 1e6);
    }
#endif
    if (!args.quiet) {
      std::fprintf(
          stderr, "\n%s%s%s: %s after %.2f s (%s clock)\n", g.name.c_str(),
          args.host.empty() ? "" : " host ", args.host.c_str(), r.stop_reason.c_str(),
          r.wall_seconds,
          (o.clock.value_or(g.clock) == ClockKind::kDeterministic ? "deterministic" : "wall"));
      std::fputs(format_metrics(r.metrics).c_str(), stderr);
    }
    if (metrics_file) {
      const std::map<std::string, std::string> labels{
          {"graph", g.name},
          {"host", args.host},
          {"clock",
           o.clock.value_or(g.clock) == ClockKind::kDeterministic ? "deterministic" : "wall"}};
      const std::string text = format_metrics_json(r, labels);
      const bool written =
          std::fwrite(text.data(), 1, text.size(), metrics_file.get()) == text.size();
      if (std::fclose(metrics_file.release()) != 0 || !written) {
        std::fprintf(stderr, "error: cannot write the metrics to '%s'\n", args.metrics.c_str());
        status = 1;
      }
    }
    if (!r.ok) {
      std::fprintf(stderr, "error: %s\n", r.error.c_str());
      status = 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    status = 1;
    if (metrics_file) {  // the run did not start or end normally: say so, with no nodes
      RunResult failed;
      failed.ok = false;
      failed.error = e.what();
      failed.stop_reason = "error";
      const std::string text =
          format_metrics_json(failed, {{"graph", g.name}, {"host", args.host}});
      std::fwrite(text.data(), 1, text.size(), metrics_file.get());
    }
  }
  return status;
}

}  // namespace dfg::cli
