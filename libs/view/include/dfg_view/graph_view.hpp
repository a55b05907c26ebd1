#pragma once
// The view of a running graph: every output of this host's nodes whose type has a view
// (output_view.hpp), plus the pipeline's metrics (/dfg/metrics, dfg_msgs/msg/Metrics, once a
// second of wall time), fed to a sink (the live server or a recording).
//
// Live (`asynchronous`): an executor tap hands the message pointer (no copy) to the view's own
// thread, and only when one of the output's channels is wanted; that thread converts (JPEG,
// map cells) and writes. At most `queue` messages wait; beyond that the oldest is dropped and
// counted, so a slow conversion or client never slows the graph, and the graph's outputs are
// those of a run without the view. A pose output is handed over even unwatched, so that its
// path is whole when a client subscribes late (a pointer push per pose).
//
// Recording (synchronous): the tap converts on the publishing thread, so that the file holds
// every message (and a deterministic run writes the same file every time).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dfg/executor.hpp"
#include "dfg/graph.hpp"
#include "dfg/plugin.hpp"
#include "dfg_view/output_view.hpp"
#include "dfg_view/view_sink.hpp"

namespace dfg::view {

struct GraphViewOptions {
  ViewOptions view;
  bool asynchronous = true;
  std::size_t queue = 64;
  Nanos metrics_period = 1'000'000'000;  ///< wall time; 0: no metrics channel
  std::string host;                      ///< "": every node; else this host's nodes only
};

struct GraphViewStats {
  std::uint64_t converted = 0;  ///< messages converted (each may feed several channels)
  std::uint64_t dropped = 0;    ///< handed over but dropped: the view's queue was full
  std::uint64_t failed = 0;     ///< could not be converted (bad bytes); see last_error
  std::string last_error;
};

class GraphView {
 public:
  /// Adds the channels to `sink` (which must outlive this). Throws std::runtime_error when
  /// nothing of the graph can be viewed.
  GraphView(const GraphSpec& graph, const Catalog& catalog, ViewSink& sink,
            GraphViewOptions options = {});
  ~GraphView();
  GraphView(const GraphView&) = delete;
  GraphView& operator=(const GraphView&) = delete;

  /// Taps the outputs and starts the view's thread (asynchronous). Call before ex.run().
  void attach(Executor& ex);
  /// Stops the thread (messages still queued are dropped, not counted). Idempotent.
  void close();

  /// "node/port (type)" of each output without a view.
  const std::vector<std::string>& not_viewed() const { return not_viewed_; }
  std::size_t channels() const;
  GraphViewStats stats() const;

 private:
  struct State;
  std::shared_ptr<State> state_;
  std::vector<std::string> not_viewed_;
};

}  // namespace dfg::view
