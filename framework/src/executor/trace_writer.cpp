#include "executor/trace_writer.hpp"

#include <nlohmann/json.hpp>

#include <fstream>

namespace dfg::detail {

namespace {

// Trace times are microseconds; whole nanoseconds print as at most three decimals.
double micros(Nanos ns) { return static_cast<double>(ns) / 1e3; }

// One event a line, so that a long trace is written as it goes, not built as one document first.
// Invalid UTF-8 (a trigger name is the node's own string) is replaced, never thrown.
void put(std::ostream& os, const nlohmann::ordered_json& j) {
  os << j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace

void TraceWriter::add(TraceSpan span) {
  std::lock_guard<std::mutex> lock(mu_);
  spans_.push_back(std::move(span));
}

std::size_t TraceWriter::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return spans_.size();
}

bool TraceWriter::write(const std::string& path, const std::string& graph_name,
                        const std::vector<NodeName>& nodes) const {
  std::ofstream os(path);
  if (!os) return false;
  std::lock_guard<std::mutex> lock(mu_);
  os << "{\"displayTimeUnit\":\"ms\",\"traceEvents\":[\n";
  put(os, {{"name", "process_name"}, {"ph", "M"}, {"pid", 1}, {"args", {{"name", graph_name}}}});
  for (const auto& e : spans_) {
    const NodeName& n = nodes.at(static_cast<std::size_t>(e.node));
    os << ",\n";
    put(os, {{"name", n.id + ":" + e.trigger},
             {"cat", n.type},
             {"ph", "X"},
             {"pid", 1},
             {"tid", e.tid + 1},
             {"ts", micros(e.start)},
             {"dur", micros(e.dur)},
             {"args", {{"node", n.id}, {"port", e.trigger}, {"clock_ns", e.sim}}}});
  }
  os << "\n]}\n";
  os.flush();
  return static_cast<bool>(os);
}

}  // namespace dfg::detail
