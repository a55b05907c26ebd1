#pragma once
// The `dfg` command's subcommands, callable from tests.
#include <string>
#include <vector>

namespace dfg::cli {

struct RunArgs {
  std::string graph;
  std::vector<std::string> set;
  std::string trace;
  double duration = 0;  // 0: as the graph file says
  std::string clock;    // "", "wall", "deterministic"
  int workers = 0;
  bool quiet = false;
};

int cmd_nodes(const std::string& type, bool json);
int cmd_validate(const std::string& graph, const std::vector<std::string>& set);
int cmd_graph(const std::string& graph, const std::string& format, const std::vector<std::string>& set);
int cmd_run(const RunArgs& args);

}  // namespace dfg::cli
