#pragma once
// What the kernel says about this process (Linux /proc/self): resident memory, its peak, the
// virtual size, open file descriptors and threads.
#include <cstdint>
#include <optional>
#include <string>

namespace dfg::resource_monitor {

struct ProcessStats {
  std::int64_t rss_kb = 0;       ///< VmRSS: resident set
  std::int64_t rss_peak_kb = 0;  ///< VmHWM: the resident set's high-water mark
  std::int64_t vm_kb = 0;        ///< VmSize: virtual memory
  std::int64_t threads = 0;      ///< Threads
  std::int64_t fds = 0;          ///< entries of /proc/self/fd (the one used to list them left out)
};

/// Reads /proc/self/status and /proc/self/fd. Returns nullopt and says why in `error` where
/// they cannot be read (no /proc).
std::optional<ProcessStats> read_process_stats(std::string* error = nullptr);

/// The fields of a /proc/PID/status text (for tests): nullopt when one is missing.
std::optional<ProcessStats> parse_status(const std::string& text);

}  // namespace dfg::resource_monitor
