#pragma once
// Graph files: loading, validation, and the validated graph.
//
// A graph file (YAML) is checked first against schemas/graph.schema.json, then against the
// contracts of the node types it names. Every problem found is reported, each with the file,
// line and column it comes from; nothing runs unless the graph is clean.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dfg/contract.hpp"
#include "dfg/plugin.hpp"
#include "dfg/time.hpp"
#include "dfg/value.hpp"

namespace dfg {

struct SourceLocation {
  std::string file;  ///< as given (relative paths stay relative), "<command line>" for --set
  int line = 0;      ///< 1-based; 0 when unknown
  int column = 0;    ///< 1-based
};

struct Diagnostic {
  SourceLocation where;
  std::string message;
  std::string str() const;  ///< "file:line:col: message"
};

/// Thrown by load_graph() with every problem found.
class GraphError : public std::runtime_error {
 public:
  explicit GraphError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

enum class ErrorPolicy {
  kStop,  ///< a callback that throws stops the graph (exit status non-zero)
  kDrop,  ///< the message is dropped, counted in the node's "errors", and the graph goes on
};
enum class ClockKind {
  kWall,           ///< live: timers and now() follow the system clock
  kDeterministic,  ///< discrete-event simulated time; reruns are identical
};

/// How a node's outputs are delayed in simulated time (deterministic clock only).
struct LatencyModel {
  enum class Kind { kNone, kFixed, kMeasured } kind = Kind::kNone;
  Nanos fixed = 0;
};

struct NodeSpec {
  std::string id;  ///< unique; nodes of a subgraph get "<include id>.<id>"
  std::string type;
  std::string host;  ///< "" when the graph declares no hosts
  /// Resolved: defaults filled in, every value checked (another host's node under
  /// LoadOptions::host: as written, unchecked).
  Params params;
  LatencyModel latency;
  ErrorPolicy on_error = ErrorPolicy::kStop;
  /// Graph file `watchdog: S`: a callback (process) running longer than this (wall time) is
  /// reported by name as hung, and counted "watchdog_expired"; the graph runs on.
  std::optional<Nanos> watchdog;
  SourceLocation where;
};

struct EdgeSpec {
  std::string from_node, from_port;
  std::string to_node, to_port;
  std::string type;  ///< message type name
  QueueSettings queue;
  std::optional<Nanos> deadline;  ///< expected maximum gap between messages, if given
  SourceLocation where;
};

/// An output published on DDS for inspection (`dfg topic echo|hz`) although it need not cross
/// hosts: the graph file's `expose:` and `dfg run --expose`.
struct ExposedOutput {
  std::string node, port;
  std::string type;  ///< message type name
  SourceLocation where;
};

struct ClientBinding {
  std::string client_node, client_port;
  std::string server_node, service;
  /// The service's message types ("" only between two other hosts under LoadOptions::host).
  std::string request_type, reply_type;
  SourceLocation where;
};

struct GraphSpec {
  std::string name;
  std::string file;
  std::string description;
  Value::Map hosts;  ///< host name -> its settings (empty: one implicit host)
  /// Where each host setting is written, by dotted path ("drone", "drone.security.governance"),
  /// so that the transport's errors about a setting can name its line.
  std::map<std::string, SourceLocation> host_where;
  std::vector<NodeSpec> nodes;
  std::vector<EdgeSpec> edges;
  std::vector<ClientBinding> clients;
  std::vector<ExposedOutput> expose;  ///< each output once, in the order given
  ClockKind clock = ClockKind::kWall;
  ErrorPolicy on_error = ErrorPolicy::kStop;
  std::optional<double> duration;  ///< seconds, from the file (the command line may override)

  const NodeSpec* find(const std::string& id) const;
};

struct LoadOptions {
  /// "node.param=value" (value in YAML syntax); the last '.' separates node id and parameter.
  std::vector<std::string> overrides;
  /// Nodes that the caller replaces after loading (`dfg replay --replace`: their outputs come
  /// from a recording, their inputs, clients and parameters are dropped). Their required inputs
  /// may stay unwired and their parameters are not checked, so that a placeholder such as
  /// `camera: {type: drone_source}` validates; everything else is checked as usual.
  std::vector<std::string> replaced;
  /// Outputs to expose (`dfg run --expose`), "node/port" with flat node ids, added to the graph
  /// file's `expose:` list and checked as it is.
  std::vector<std::string> expose;
  /// Load the part of the graph that host `host` runs (`dfg run --host`): the nodes of other
  /// hosts are only named, their types are not looked up in the catalog (so a host needs the
  /// plugins of its own nodes only, and loads no others) and their parameters are not checked;
  /// an edge that crosses to or from this host takes its type and queue from this host's end,
  /// the other host checks its own end. Edges between two other hosts keep an empty type. ""
  /// (the default): every node is checked.
  std::string host;
};

/// Loads, flattens (includes), validates. Throws GraphError listing every problem.
GraphSpec load_graph(const std::string& path, const Catalog& catalog,
                     const LoadOptions& options = {});
/// The same for a graph held in a string (`name` is used as the file name in diagnostics).
GraphSpec load_graph_text(const std::string& text, const std::string& name, const Catalog& catalog,
                          const LoadOptions& options = {});

/// The JSON Schema (draft 7) that every graph file is checked against before the contracts
/// (schemas/graph.schema.json, compiled into the library). `dfg schema` extends it with the
/// node types' parameters and ports.
const char* graph_file_schema();

/// The wiring as Graphviz dot or Mermaid, with message types on the edges.
std::string to_dot(const GraphSpec& g);
std::string to_mermaid(const GraphSpec& g);

}  // namespace dfg
