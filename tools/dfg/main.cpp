// dfg: list node types, validate, draw and run graph files.
#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dfg: typed dataflow graphs (validate, inspect and run YAML graph files)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "dfg 0.1.0");

  std::string type, graph, format = "dot";
  bool json = false;
  std::vector<std::string> set;
  dfg::cli::RunArgs run;

  auto* nodes = app.add_subcommand("nodes", "list node types on the plugin path with their ports and parameters");
  nodes->add_option("type", type, "show one node type");
  nodes->add_flag("--json", json, "machine-readable output");

  auto* validate = app.add_subcommand("validate", "check a graph file; prints every error as file:line:col");
  validate->add_option("graph", graph, "graph file")->required();
  validate->add_option("--set", set, "override a parameter: node.param=value (repeatable)");

  auto* draw = app.add_subcommand("graph", "print the wiring with port types");
  draw->add_option("graph", graph, "graph file")->required();
  draw->add_option("--format", format, "dot or mermaid")->check(CLI::IsMember({"dot", "mermaid"}));
  draw->add_option("--set", set, "override a parameter: node.param=value");

  auto* runc = app.add_subcommand("run", "run a graph until its sources finish, --duration passes, or Ctrl-C");
  runc->add_option("graph", run.graph, "graph file")->required();
  runc->add_option("--set", run.set, "override a parameter: node.param=value (repeatable)");
  runc->add_option("--trace", run.trace, "write a Chrome trace-event JSON of every callback");
  runc->add_option("--duration", run.duration, "seconds to run (simulated seconds under the deterministic clock)");
  runc->add_option("--clock", run.clock, "wall or deterministic (default: the graph file's)")
      ->check(CLI::IsMember({"wall", "deterministic"}));
  runc->add_option("--workers", run.workers, "worker threads (default: one per core)");
  runc->add_flag("--quiet", run.quiet, "no metrics table at exit");

  CLI11_PARSE(app, argc, argv);
  if (*nodes) return dfg::cli::cmd_nodes(type, json);
  if (*validate) return dfg::cli::cmd_validate(graph, set);
  if (*draw) return dfg::cli::cmd_graph(graph, format, set);
  if (*runc) return dfg::cli::cmd_run(run);
  return 2;
}
