#pragma once
// Recording the edges of a running graph into an MCAP file, and replaying a recording into a
// graph in place of some of its nodes.
//
// Recording adds one sink node (id "__record", type "dfg.record") to the graph, wired to every
// recorded output with a blocking queue: it writes each message with log_time = the executor's
// clock when the message arrived (simulated time under the deterministic clock) and
// publish_time = the message's stamp. One channel per output, topic "node/port".
//
// Replay turns each replaced node into a source of type "dfg.replay.N" with the same id and
// the recorded outputs: its timers fire at the recorded log times (deterministic clock: two
// replays of one file give identical outputs) or at the recorded pace on the wall clock
// (speed > 0), and publish the decoded messages (stamps and sequence numbers as recorded).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"
#include "dfg/record/mcap.hpp"

namespace dfg::record {

struct RecordOptions {
  std::vector<std::string> edges;  ///< "node/port" outputs to record; empty: every output
  McapWriterOptions mcap;
  std::string clock = "wall";      ///< "wall" or "deterministic": stored in the file's metadata
};

class Recording {
 public:
  /// Adds the recorder to `graph` and its node type to `catalog`; creates the file. Throws
  /// std::runtime_error for an unknown edge, a type that has no codec (named explicitly), or
  /// a file that cannot be written. One Recording per process at a time.
  Recording(GraphSpec& graph, Catalog& catalog, const std::string& path, RecordOptions options);
  ~Recording();
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  /// Finishes the file (summary, footer). Also done by the destructor.
  void close();
  std::uint64_t messages() const;
  std::uint64_t bytes() const;
  const std::vector<std::string>& topics() const { return topics_; }
  /// Outputs left out because their type cannot be serialized (no DDS codec).
  const std::vector<std::string>& skipped() const { return skipped_; }

  struct State;  // internal (shared with the recorder node)

 private:
  std::shared_ptr<State> state_;
  std::vector<std::string> topics_, skipped_;
};

struct ReplayOptions {
  std::vector<std::string> replace;  ///< node ids whose recorded outputs are replayed
  double speed = 0;                  ///< 0: as fast as possible (deterministic clock); else x recorded pace (wall clock)
  bool loop = false;                 ///< start over at the end (the run then ends by --duration or Ctrl-C)
};

struct ReplayProgress {
  std::atomic<std::uint64_t> published{0};
  std::uint64_t total = 0;  ///< messages of the replayed channels in one pass
  std::atomic<std::int64_t> time{0};  ///< recorded log time reached (ns, relative to the first)
  std::int64_t span = 0;    ///< recorded log time span of one pass (ns)
};

class Replay {
 public:
  /// Opens the recording (throws McapError) and rewires `graph` (throws std::runtime_error
  /// naming what does not fit: an unknown node, an edge whose channel is not in the file, a
  /// replaced node that serves others). Registers the replay node types in `catalog`.
  Replay(const std::string& path, GraphSpec& graph, Catalog& catalog, ReplayOptions options);
  ~Replay();
  Replay(const Replay&) = delete;
  Replay& operator=(const Replay&) = delete;

  /// The clock to run under: deterministic at max speed, wall otherwise.
  ClockKind clock() const;
  const ReplayProgress& progress() const;
  const McapReader& reader() const;

  struct State;  // internal (shared with the replay nodes)

 private:
  std::shared_ptr<State> state_;
};

}  // namespace dfg::record
