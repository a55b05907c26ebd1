#pragma once
// A thread that runs a function on a fixed period, at absolute deadlines of CLOCK_MONOTONIC, for
// the real-drone nodes' command streams (the AR.Drone's AT commands every 30 ms, the Tello's
// `rc`). The executor's timers deliver a callback only when a worker is free and the node's
// other callbacks (video decoding) are done; under load that stretched the 30 ms AT period to a
// p99 of 59-71 ms (nodes/ar_drone2/README.md). This thread waits for nothing but its deadline.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

#include "dfg/time.hpp"

namespace dfg::drivers {

class PeriodicThread {
 public:
  /// `deadline`: the instant this tick was due (start + k * period, CLOCK_MONOTONIC ns); `now`:
  /// when it runs (>= deadline).
  using Tick = std::function<void(Nanos deadline, Nanos now)>;

  PeriodicThread() = default;
  ~PeriodicThread() { stop(); }
  PeriodicThread(const PeriodicThread&) = delete;
  PeriodicThread& operator=(const PeriodicThread&) = delete;

  /// Starts the thread; the first tick is due at once, the next ones every `period` after it.
  /// Throws std::logic_error when running, std::invalid_argument for a period <= 0.
  void start(Nanos period, Tick tick);
  /// Wakes the thread (it sleeps on a condition variable, not in clock_nanosleep, so that a stop
  /// does not wait for the rest of the period) and joins it; no tick runs after it returns.
  /// Idempotent.
  void stop();
  bool running() const { return thread_.joinable(); }

  /// Deadlines passed over because the previous tick ended after them (the thread did not get
  /// the CPU, or a tick took longer than the period): skipped, never made up in a burst.
  std::uint64_t missed() const;
  std::uint64_t ticks() const;

  /// CLOCK_MONOTONIC in ns (std::chrono::steady_clock on Linux), the clock of the deadlines.
  static Nanos now();

 private:
  void run(Nanos period, Tick tick);

  mutable std::mutex mu_;
  std::condition_variable wake_;
  bool stop_ = false;         // guarded by mu_
  std::uint64_t missed_ = 0;  // guarded by mu_
  std::uint64_t ticks_ = 0;   // guarded by mu_
  std::thread thread_;
};

}  // namespace dfg::drivers
