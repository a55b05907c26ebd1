// The metrics of a run as text: the table `dfg run` prints and the JSON of `--metrics`.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>

#include "dfg/executor.hpp"

namespace dfg {

static std::string fmt_duration(Nanos ns) {
  char buf[32];
  if (ns < 10'000)
    std::snprintf(buf, sizeof buf, "%lld ns", static_cast<long long>(ns));
  else if (ns < 10'000'000)
    std::snprintf(buf, sizeof buf, "%.1f us", static_cast<double>(ns) / 1e3);
  else if (ns < 10'000'000'000LL)
    std::snprintf(buf, sizeof buf, "%.1f ms", static_cast<double>(ns) / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.2f s", static_cast<double>(ns) / 1e9);
  return buf;
}

std::string format_metrics(const std::vector<NodeMetrics>& metrics) {
  std::ostringstream os;
  char line[512];
  std::snprintf(line, sizeof line, "%-22s %-18s %10s %10s %8s %7s %10s %10s %10s\n", "node", "type",
                "in", "out", "drops", "errors", "p50", "p99", "max");
  os << line;
  for (const auto& m : metrics) {
    std::int64_t in = 0, out = 0, drops = 0;
    for (const auto& p : m.inputs) {
      in += p.received;
      drops += p.dropped + p.unmatched + p.left_at_stop;
    }
    for (const auto& p : m.outputs) out += p.published;
    std::snprintf(line, sizeof line, "%-22s %-18s %10lld %10lld %8lld %7lld %10s %10s %10s\n",
                  m.id.c_str(), m.type.c_str(), static_cast<long long>(in),
                  static_cast<long long>(out), static_cast<long long>(drops),
                  static_cast<long long>(m.errors), fmt_duration(m.p50).c_str(),
                  fmt_duration(m.p99).c_str(), fmt_duration(m.max).c_str());
    os << line;
    for (const auto& p : m.inputs) {
      if (p.dropped == 0 && p.unmatched == 0 && p.left_at_stop == 0) continue;
      std::snprintf(line, sizeof line,
                    "  input %-16s dropped %lld (queue) %lld (unmatched stamp) of %lld\n",
                    p.port.c_str(), static_cast<long long>(p.dropped),
                    static_cast<long long>(p.unmatched), static_cast<long long>(p.received));
      os << line;
      if (p.left_at_stop > 0) {
        std::snprintf(line, sizeof line, "  input %-16s left queued at the end %lld\n",
                      p.port.c_str(), static_cast<long long>(p.left_at_stop));
        os << line;
      }
    }
    for (const auto& [k, v] : m.counters) {
      std::snprintf(line, sizeof line, "  %-40s %lld\n", k.c_str(), static_cast<long long>(v));
      os << line;
    }
    for (const auto& [k, o] : m.observed) {
      std::snprintf(line, sizeof line, "  %-40s n %lld  p50 %s  p90 %s  p99 %s  max %s\n",
                    k.c_str(), static_cast<long long>(o.count), fmt_duration(o.p50).c_str(),
                    fmt_duration(o.p90).c_str(), fmt_duration(o.p99).c_str(),
                    fmt_duration(o.max).c_str());
      os << line;
    }
  }
  return os.str();
}

std::string format_metrics_json(const RunResult& result,
                                const std::map<std::string, std::string>& labels) {
  nlohmann::ordered_json j;
  for (const auto& [k, v] : labels) j[k] = v;
  j["ok"] = result.ok;
  j["error"] = result.error;
  j["stop_reason"] = result.stop_reason;
  j["wall_seconds"] = result.wall_seconds;
  j["end_time_ns"] = result.end_time;
  auto& nodes = j["nodes"] = nlohmann::ordered_json::array();
  for (const auto& m : result.metrics) {
    nlohmann::ordered_json n;
    n["id"] = m.id;
    n["type"] = m.type;
    n["callbacks"] = m.callbacks;
    n["errors"] = m.errors;
    n["time_ns"] = {
        {"p50", m.p50}, {"p90", m.p90}, {"p99", m.p99}, {"max", m.max}, {"total", m.total}};
    auto& ins = n["inputs"] = nlohmann::ordered_json::array();
    for (const auto& p : m.inputs)
      ins.push_back({{"port", p.port},
                     {"received", p.received},
                     {"dropped", p.dropped},
                     {"unmatched", p.unmatched},
                     {"left_at_stop", p.left_at_stop},
                     {"max_queued", p.max_queued},
                     {"depth", p.depth},
                     {"policy", p.policy}});
    auto& outs = n["outputs"] = nlohmann::ordered_json::array();
    for (const auto& p : m.outputs) outs.push_back({{"port", p.port}, {"published", p.published}});
    auto& counters = n["counters"] = nlohmann::ordered_json::object();
    for (const auto& [k, v] : m.counters) counters[k] = v;
    auto& observed = n["observed"] = nlohmann::ordered_json::object();
    for (const auto& [k, o] : m.observed)
      observed[k] = {{"count", o.count},
                     {"p50_ns", o.p50},
                     {"p90_ns", o.p90},
                     {"p99_ns", o.p99},
                     {"max_ns", o.max}};
    nodes.push_back(std::move(n));
  }
  // Invalid UTF-8 in a node's error text is replaced, never thrown
  return j.dump(1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace dfg
