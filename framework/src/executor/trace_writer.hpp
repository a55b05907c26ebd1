#pragma once
// The trace of a run (`dfg run --trace`, RunOptions::trace_path): one span per callback,
// collected from every worker thread and written at the end as Chrome trace-event JSON (loads in
// chrome://tracing and Perfetto).
#include <mutex>
#include <string>
#include <vector>

#include "dfg/time.hpp"

namespace dfg::detail {

struct TraceSpan {
  int node;             // index into the names given to write()
  std::string trigger;  // input port, timer or service name
  Nanos start, dur;     // steady clock, start relative to the run's start
  Nanos sim;            // the executor's clock when it ran
  int tid;              // worker thread, -1: a service call in the caller's thread
};

class TraceWriter {
 public:
  struct NodeName {
    std::string id, type;
  };

  void add(TraceSpan span);  // thread-safe
  std::size_t size() const;

  // Writes the spans as {"displayTimeUnit": "ms", "traceEvents": [...]}: the process named after
  // the graph, then one complete event ("ph": "X") per span, named `node:trigger`, times in
  // microseconds. Returns false when the file cannot be written.
  bool write(const std::string& path, const std::string& graph_name,
             const std::vector<NodeName>& nodes) const;

 private:
  mutable std::mutex mu_;
  std::vector<TraceSpan> spans_;
};

}  // namespace dfg::detail
