#pragma once
// NodeEnv: what a node may know of where it runs, handed to its constructor.
//
// A node type whose class has a constructor `Node(const Params&, const NodeEnv&)` gets it; one
// with only `explicit Node(const Params&)` is constructed as before (DFG_TYPE picks whichever
// the class has, see plugin.hpp):
//
//   Offset(const dfg::Params& p, const dfg::NodeEnv& env)
//       : table_(load_table(env.resolve_path(p.get<std::string>("table")))) {}
//
// The executor makes one per node instance; dfg::testing::NodeRunner takes one (NodeRunner::of).
#include <memory>
#include <string>

namespace spdlog {
class logger;
}  // namespace spdlog

namespace dfg {

class NodeEnv {
 public:
  /// No graph file (a node made by hand): relative paths are the working directory's, no host,
  /// the logger of the framework's default sink under the name "node".
  NodeEnv();
  /// `graph_dir`: the folder of the graph file ("" for none; a relative folder stays relative to
  /// the working directory). `host`: the graph host the node runs on ("" when the graph declares
  /// no hosts). `logger`: the node's own (the one its Context::log() returns); null: as above.
  NodeEnv(std::string graph_dir, std::string host, std::shared_ptr<spdlog::logger> logger);
  ~NodeEnv();
  NodeEnv(const NodeEnv&);
  NodeEnv& operator=(const NodeEnv&);

  /// The folder of the graph file the node comes from (of the top graph file, also for a node of
  /// an included subgraph: as the command line sees it). "" when there is none.
  const std::string& graph_dir() const;
  /// The graph host (`host:` of the node) this node runs on; "" when the graph has no hosts.
  const std::string& host() const;
  /// The node's logger, the same as Context::log(): usable in the constructor already.
  spdlog::logger& log() const;

  /// Where a path parameter points: "" and absolute paths as they are; a relative path in the
  /// graph file's folder when a file or folder of that name exists there, else relative to the
  /// working directory (returned as given, whether it exists or not, so that the node's own
  /// "cannot open" error names it). `~` is not expanded.
  std::string resolve_path(const std::string& path) const;

 private:
  std::string graph_dir_;
  std::string host_;
  std::shared_ptr<spdlog::logger> logger_;
};

}  // namespace dfg
