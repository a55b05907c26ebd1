#pragma once
// resource_monitor: samples the resources of the process it runs in (resident memory and its
// peak, virtual size, open file descriptors, threads) every `period_s` of the graph's clock,
// into a CSV file and the run's metrics. A soak run puts one on each host: memory that keeps
// growing after warm-up, or a descriptor or thread count that climbs, is a leak.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

#include "dfg/node.hpp"
#include "process_stats.hpp"

namespace dfg::resource_monitor {

class ResourceMonitor final : public Node {
 public:
  static void declare(Contract& c);
  explicit ResourceMonitor(const Params& p);
  ~ResourceMonitor() override;
  void start(Context& ctx) override;
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

 private:
  void sample(Context& ctx);
  Nanos period_;
  std::string path_;
  std::FILE* file_ = nullptr;
  std::chrono::steady_clock::time_point t0_;
  bool warned_ = false;
  std::int64_t samples_ = 0;
  ProcessStats first_, last_, max_;
};

}  // namespace dfg::resource_monitor
