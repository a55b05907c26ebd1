// dfg: list node types, validate, draw and run graph files.
#include <CLI/CLI.hpp>

#include <string>

#include "commands.hpp"
#include "dfg/version.hpp"
#include "record_commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dfg: typed dataflow graphs (validate, inspect and run YAML graph files)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("dfg ") + dfg::kVersion);

  std::string type, graph, format = "dot";
  bool json = false;
  std::vector<std::string> set;
  dfg::cli::RunArgs run;

  auto* nodes = app.add_subcommand(
      "nodes", "list node types on the plugin path with their ports and parameters");
  nodes->add_option("type", type, "show one node type");
  nodes->add_flag("--json", json, "machine-readable output");

  auto* validate =
      app.add_subcommand("validate", "check a graph file; prints every error as file:line:col");
  validate->add_option("graph", graph, "graph file")->required();
  validate->add_option("--set", set, "override a parameter: node.param=value (repeatable)");
  std::string validate_host;
  validate->add_option("--host", validate_host,
                       "only what this host runs: its nodes, and its end of the edges that cross "
                       "to it (the other hosts' plugins need not be installed)");

  auto* draw = app.add_subcommand("graph", "print the wiring with port types");
  draw->add_option("graph", graph, "graph file")->required();
  draw->add_option("--format", format, "dot or mermaid")->check(CLI::IsMember({"dot", "mermaid"}));
  draw->add_option("--set", set, "override a parameter: node.param=value");

  auto* schemac = app.add_subcommand(
      "schema",
      "print a JSON Schema for graph files with every node type's parameters and ports (for "
      "editors: yaml-language-server)");

  auto* runc = app.add_subcommand(
      "run", "run a graph until its sources finish, --duration passes, or Ctrl-C");
  runc->add_option("graph", run.graph, "graph file")->required();
  runc->add_option("--set", run.set, "override a parameter: node.param=value (repeatable)");
  runc->add_option("--trace", run.trace, "write a Chrome trace-event JSON of every callback");
  runc->add_option("--duration", run.duration,
                   "seconds to run (simulated seconds under the deterministic clock)");
  runc->add_option("--clock", run.clock, "wall or deterministic (default: the graph file's)")
      ->check(CLI::IsMember({"wall", "deterministic"}));
  runc->add_option("--workers", run.workers, "worker threads (default: one per core)");
  runc->add_flag("--quiet", run.quiet, "no metrics table at exit");
  runc->add_option("--host", run.host,
                   "run only this host's nodes; edges to other hosts travel over DDS");
  runc->add_option("--record", run.record,
                   "record the outputs into this MCAP file (with --host: this host's nodes')");
  runc->add_option("--edges", run.record_edges, "with --record: only these outputs, node/port,...")
      ->delimiter(',');
  runc->add_option("--compression", run.record_compression, "with --record: zstd (default) or none")
      ->check(CLI::IsMember({"zstd", "none"}));
  runc->add_option("--metrics", run.metrics,
                   "write the metrics (per node and port, counters, the outcome) as JSON into this "
                   "file at exit, and every --metrics-every seconds during the run (replaced "
                   "atomically: a killed run leaves its last complete figures)");
  runc->add_option("--expose", run.expose,
                   "publish these outputs (node/port,...) on DDS for `dfg topic echo|hz`, as the "
                   "graph file's expose: does (only edges that cross hosts are on DDS otherwise)")
      ->delimiter(',');
  runc->add_option("--metrics-every", run.metrics_every,
                   "seconds between two writes of --metrics during the run (default 2; 0: only "
                   "at exit)");

  std::string view_port;
  auto* view_opt =
      runc->add_option("--view", view_port,
                       "serve a live view on this port (default 8765) for Foxglove or Lichtblick "
                       "(Foxglove WebSocket protocol; with --host: this host's nodes)")
          ->expected(0, 1);
  runc->add_option("--view-address", run.view_address,
                   "address the view listens on (default 127.0.0.1: this machine only; 0.0.0.0: "
                   "every interface)");
  runc->add_option("--view-wait", run.view_wait,
                   "seconds to wait for a view client before the graph starts (default 0)")
      ->check(CLI::Range(0.0, 3600.0));
  runc->add_option("--jpeg-quality", run.jpeg_quality,
                   "JPEG quality of the view's images and of a view recording (default 75)")
      ->check(CLI::Range(1, 100));
  runc->add_option("--profile", run.record_profile,
                   "with --record: dfg (default; the dfg types, for dfg replay) or view (ROS 2 "
                   "types that Foxglove and Lichtblick display: JPEG images, clouds, map, poses)")
      ->check(CLI::IsMember({"dfg", "view"}));

  dfg::cli::LaunchArgs launch;
  auto* launchc = app.add_subcommand(
      "launch", "run every host of a split graph as its own process on this machine");
  launchc->add_option("graph", launch.graph, "graph file")->required();
  launchc->add_option("--set", launch.set, "override a parameter: node.param=value (repeatable)");
  launchc->add_option("--duration", launch.duration, "seconds to run");
  launchc->add_option("--hosts", launch.hosts, "only these hosts (default: every declared host)");
  launchc->add_option("--restart", launch.restart,
                      "restart this host's process when it fails (repeatable)");
  launchc->add_option("--max-restarts", launch.max_restarts,
                      "restarts per host before giving up (default 3)");
  launchc
      ->add_option("--restart-delay", launch.restart_delay,
                   "seconds between a host's failure and its restart (default 0)")
      ->check(CLI::Range(0.0, 3600.0));
  launchc->add_flag("--stop-on-failure", launch.stop_on_failure,
                    "a host that fails (and is not restarted) stops every other host; by default "
                    "they run on");
  launchc->add_flag("--quiet", launch.quiet, "pass --quiet to every host");
  launchc->add_option("--record", launch.record,
                      "each host records its nodes' outputs into RECORD-<host>.mcap");
  launchc->add_option("--metrics", launch.metrics,
                      "each host writes its metrics JSON into METRICS-<host>.json at exit");
  launchc->add_option("--view", launch.view_port,
                      "each host serves a live view: the k-th declared host on PORT + k");
  launchc
      ->add_option("--clock", launch.clock,
                   "wall or deterministic (default: the graph file's); deterministic: the hosts "
                   "advance together")
      ->check(CLI::IsMember({"wall", "deterministic"}));

  dfg::cli::TopicArgs topic;
  auto* topicc = app.add_subcommand(
      "topic", "look at the DDS topics of a running graph (crossing edges, exposed outputs)");
  topicc->require_subcommand(1);
  auto* tlist = topicc->add_subcommand("list", "topics with their types, writers and readers");
  auto* techo = topicc->add_subcommand("echo", "print the samples of one topic");
  auto* thz = topicc->add_subcommand("hz", "measure the rate of one topic");
  for (auto* c : {tlist, techo, thz}) {
    if (c != tlist)
      c->add_option("topic", topic.topic, "topic name, e.g. dfg/source/image")->required();
    c->add_option("--graph", topic.graph, "join with the DDS settings of this graph file's host");
    c->add_option("--host", topic.host, "which host's settings (default: the graph's first)");
    c->add_option("--domain", topic.domain, "DDS domain id (default: the graph's, else 0)");
  }
  tlist->add_option("--wait", topic.wait, "seconds to wait for discovery (default 1.5)");
  techo->add_option("--count", topic.count, "stop after this many samples");
  for (auto* c : {techo, thz})
    c->add_option("--duration", topic.duration, "stop after this many seconds");
  thz->add_option("--window", topic.window, "seconds per report (default 1)");
  for (auto* c : {tlist, techo, thz})
    c->add_option("--partition", topic.partition,
                  "DDS partition (default: the graph host's, else none)");

  auto* securityc =
      app.add_subcommand("security", "DDS Security of a split graph (tools/dds_security/)");
  securityc->require_subcommand(1);
  auto* stopics =
      securityc->add_subcommand("topics", "the DDS topics each host publishes and subscribes");
  stopics->add_option("graph", graph, "graph file")->required();
  stopics->add_option("--set", set, "override a parameter: node.param=value");

  dfg::cli::register_record_commands(app);

  CLI11_PARSE(app, argc, argv);
  if (int rc = dfg::cli::run_record_commands(); rc >= 0) return rc;
  if (*nodes) return dfg::cli::cmd_nodes(type, json);
  if (*schemac) return dfg::cli::cmd_schema();
  if (*validate) return dfg::cli::cmd_validate(graph, set, validate_host);
  if (*draw) return dfg::cli::cmd_graph(graph, format, set);
  if (*runc) {
    if (view_opt->count() > 0) {
      run.view = true;
      if (!view_port.empty()) {
        try {
          std::size_t used = 0;
          run.view_port = std::stoi(view_port, &used);
          if (used != view_port.size() || run.view_port < 0 || run.view_port > 65535)
            throw std::out_of_range(view_port);
        } catch (const std::exception&) {
          std::fprintf(stderr, "error: --view: a port from 0 to 65535, not '%s'\n",
                       view_port.c_str());
          return 2;
        }
      }
    }
    return dfg::cli::cmd_run(run);
  }
  if (*launchc) return dfg::cli::cmd_launch(launch, argv[0]);
  if (*stopics) return dfg::cli::cmd_security_topics(graph, set);
  if (*topicc) {
    topic.action = *tlist ? "list" : *techo ? "echo" : "hz";
    return dfg::cli::cmd_topic(topic);
  }
  return 2;
}
