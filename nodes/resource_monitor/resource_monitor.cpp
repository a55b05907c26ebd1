#include "resource_monitor.hpp"

#include <spdlog/logger.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace dfg::resource_monitor {

void ResourceMonitor::declare(Contract& c) {
  c.doc(
      "Samples this process's resident memory, file descriptors and threads every period "
      "(CSV and counters): leaks show in soak runs");
  c.param<double>("period_s", 1.0, "sampling period on the graph's clock (s)").range(0.001, 3600.0);
  c.param<std::string>("file", "",
                       "CSV file: clock_s, wall_s, rss_kb, rss_peak_kb, vm_kb, fds, threads ('' "
                       "for the counters only)");
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"fds_first", "fds_max", "rss_first_kb", "rss_last_kb", "rss_max_kb",
                           "samples", "threads_first", "threads_max", "unreadable"})
    c.counter(name);
}

ResourceMonitor::ResourceMonitor(const Params& p)
    : period_(from_seconds(p.get<double>("period_s"))), path_(p.get<std::string>("file")) {}

ResourceMonitor::~ResourceMonitor() {
  if (file_) std::fclose(file_);
}

void ResourceMonitor::start(Context& ctx) {
  if (!path_.empty()) {
    file_ = std::fopen(path_.c_str(), "w");
    if (!file_) throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
    std::fprintf(file_, "clock_s,wall_s,rss_kb,rss_peak_kb,vm_kb,fds,threads\n");
  }
  t0_ = std::chrono::steady_clock::now();
  sample(ctx);  // the state before the graph's first messages
  ctx.every("sample", period_);
}

void ResourceMonitor::process(Context& ctx) {
  if (ctx.trigger() == "sample") sample(ctx);
}

void ResourceMonitor::sample(Context& ctx) {
  std::string why;
  const auto s = read_process_stats(&why);
  if (!s) {
    ctx.count("unreadable");
    if (!warned_) ctx.log().warn("cannot sample this process: {}", why);
    warned_ = true;
    return;
  }
  if (samples_ == 0) first_ = max_ = *s;
  ++samples_;
  last_ = *s;
  max_.rss_kb = std::max(max_.rss_kb, s->rss_kb);
  max_.rss_peak_kb = std::max(max_.rss_peak_kb, s->rss_peak_kb);
  max_.vm_kb = std::max(max_.vm_kb, s->vm_kb);
  max_.fds = std::max(max_.fds, s->fds);
  max_.threads = std::max(max_.threads, s->threads);
  if (file_) {
    // wall_s: steady time since start(); the graph's clock may be simulated (deterministic)
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::fprintf(file_, "%.3f,%.3f,%lld,%lld,%lld,%lld,%lld\n", to_seconds(ctx.now()), wall,
                 static_cast<long long>(s->rss_kb), static_cast<long long>(s->rss_peak_kb),
                 static_cast<long long>(s->vm_kb), static_cast<long long>(s->fds),
                 static_cast<long long>(s->threads));
    std::fflush(file_);  // readable while the run goes on
  }
}

void ResourceMonitor::stop(Context& ctx) {
  sample(ctx);
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (samples_ == 0) return;
  // Counters are sums; each of these is counted once, at the end.
  ctx.count("samples", samples_);
  ctx.count("rss_first_kb", first_.rss_kb);
  ctx.count("rss_last_kb", last_.rss_kb);
  ctx.count("rss_max_kb", max_.rss_kb);
  ctx.count("fds_first", first_.fds);
  ctx.count("fds_max", max_.fds);
  ctx.count("threads_first", first_.threads);
  ctx.count("threads_max", max_.threads);
  ctx.log().info(
      "resources: rss {} -> {} kB (max {}), fds {} -> {} (max {}), threads {} -> {} (max {})",
      first_.rss_kb, last_.rss_kb, max_.rss_kb, first_.fds, last_.fds, max_.fds, first_.threads,
      last_.threads, max_.threads);
}

}  // namespace dfg::resource_monitor

DFG_NODE(dfg::resource_monitor::ResourceMonitor, "resource_monitor")
