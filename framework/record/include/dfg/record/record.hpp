#pragma once
// Recording the edges of a running graph into an MCAP file, and replaying a recording into a
// graph in place of some of its nodes.
//
// Recording taps the recorded outputs of an executor (Executor::tap): each message is written
// when the executor delivers it, in delivery order, with log_time = the executor's clock then
// (simulated time under the deterministic clock) and publish_time = the message's stamp. One
// channel per output, topic "node/port". The graph itself is not changed, and a recording
// never holds a producer back beyond the time to serialize its message.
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

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"
#include "dfg/record/mcap.hpp"

namespace dfg::record {

struct RecordOptions {
  std::vector<std::string> edges;  ///< "node/port" outputs to record; empty: every output
  McapWriterOptions mcap;
  std::string clock = "wall";  ///< "wall" or "deterministic": stored in the file's metadata
  /// Record only the outputs of this host's nodes (`dfg run --host`); "" records every node.
  std::string host;
};

class Recording {
 public:
  /// Chooses the channels from `graph` and creates the file. Throws std::runtime_error for an
  /// unknown edge, an edge of another host's node, a type that has no codec (when named
  /// explicitly; skipped() otherwise), or McapError for a file that cannot be written.
  Recording(const GraphSpec& graph, const Catalog& catalog, const std::string& path,
            RecordOptions options);
  ~Recording();
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  /// Taps the chosen outputs of `executor` (built from the same graph); call before run().
  /// The executor must not outlive this Recording's use of it: close() before destroying it.
  void attach(Executor& executor);

  /// Finishes the file (summary, footer). Also done by the destructor. `end_time` (the run's
  /// RunResult::end_time, on the executor's clock) is stored so that a replay runs until the
  /// same instant, not only until the last message (timers of other nodes fire up to it).
  void close(Nanos end_time = 0);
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
  double speed =
      0;  ///< 0: as fast as possible (deterministic clock); else x recorded pace (wall clock)
  bool loop = false;  ///< start over at the end (the run then ends by --duration or Ctrl-C)
};

struct ReplayProgress {
  std::atomic<std::uint64_t> published{0};
  std::uint64_t total = 0;            ///< messages of the replayed channels in one pass
  std::atomic<std::int64_t> time{0};  ///< recorded log time reached (ns, relative to the first)
  std::int64_t span = 0;              ///< recorded log time span of one pass (ns)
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
