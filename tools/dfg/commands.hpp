#pragma once
// The `dfg` command's subcommands, callable from tests.
#include <string>
#include <vector>

namespace dfg {
class Catalog;
struct GraphSpec;
struct LoadOptions;
}  // namespace dfg

namespace dfg::cli {

struct RunArgs {
  std::string graph;
  std::vector<std::string> set;
  std::string trace;
  double duration = 0;  // 0: as the graph file says
  std::string clock;    // "", "wall", "deterministic"
  int workers = 0;
  bool quiet = false;
  std::string host;    // "": every node in this process; else only this host's, DDS to the others
  std::string record;  // MCAP file to record into ("": no recording)
  std::vector<std::string> record_edges;    // node/port outputs to record (default: every output)
  std::string record_compression = "zstd";  // or "none"
  std::string metrics;              // write the metrics as JSON into this file at exit ("": none)
  double metrics_every = 2;         // and every so many seconds during the run (<= 0: only at exit)
  std::vector<std::string> expose;  // node/port outputs published on DDS for `dfg topic`
  std::string record_profile = "dfg";  // "dfg" (dfg types, for dfg replay) or "view" (ROS 2)
  bool view = false;                   // serve the live view (Foxglove WebSocket protocol)
  int view_port = 8765;                // 0: any free port (printed)
  std::string view_address = "127.0.0.1";
  double view_wait = 0;   // seconds to wait for a view client before the graph starts
  int jpeg_quality = 75;  // images of the view and of a view recording
};

struct LaunchArgs {
  std::string graph;
  std::vector<std::string> set;
  double duration = 0;
  std::vector<std::string> hosts;    // default: every host the graph declares
  std::vector<std::string> restart;  // hosts whose process is restarted when it fails
  int max_restarts = 3;
  double restart_delay = 0;      // seconds between a host's failure and its restart
  bool stop_on_failure = false;  // a host that fails for good stops the others (default: go on)
  std::string record;            // each host records its nodes' outputs into RECORD-<host>.mcap
  std::string clock;             // "", "wall", "deterministic": passed to every host
  bool quiet = false;
  std::string metrics;  // each host writes its metrics JSON into METRICS-<host>.json
  int view_port = -1;   // >= 0: each host serves a live view, the k-th declared host on PORT + k
};

struct TopicArgs {
  std::string action;  // list, echo, hz
  std::string topic;
  std::string graph;  // join with this graph's host settings (optional)
  std::string host;   // which host's settings (default: the first declared)
  int domain = -1;    // overrides
  double wait = 1.5;  // list: discovery time
  int count = 0;      // echo
  double duration = 0;
  double window = 1.0;    // hz
  std::string partition;  // join this DDS partition (default: the graph host's, else none)
};

/// Loads a graph file with its --set overrides; prints every diagnostic (file:line:col) and
/// returns false when it has errors.
bool load_graph_file(const std::string& path, const std::vector<std::string>& set,
                     const Catalog& catalog, GraphSpec& out);
/// The same with every load option (`dfg run`: --host, --expose).
bool load_graph_file(const std::string& path, const LoadOptions& options, const Catalog& catalog,
                     GraphSpec& out);

int cmd_nodes(const std::string& type, bool json);
/// `dfg schema`: the graph file's JSON Schema with every node type's parameters and ports.
int cmd_schema();
/// Warns (stderr) about each plugin the catalog could not load.
void print_failures(const Catalog& catalog);
/// `host` non-empty: what that host runs only (LoadOptions::host), with on-demand plugins.
int cmd_validate(const std::string& graph, const std::vector<std::string>& set,
                 const std::string& host = "");
int cmd_graph(const std::string& graph, const std::string& format,
              const std::vector<std::string>& set);
int cmd_run(const RunArgs& args);
int cmd_launch(const LaunchArgs& args, const std::string& self_exe);
int cmd_topic(const TopicArgs& args);
/// `dfg security topics`: the topics each host publishes and subscribes (for permissions).
int cmd_security_topics(const std::string& graph, const std::vector<std::string>& set);

}  // namespace dfg::cli
