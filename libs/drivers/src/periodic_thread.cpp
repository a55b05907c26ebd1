#include "dfg_drivers/periodic_thread.hpp"

#include <chrono>
#include <stdexcept>

namespace dfg::drivers {

Nanos PeriodicThread::now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void PeriodicThread::start(Nanos period, Tick tick) {
  if (period <= 0) throw std::invalid_argument("PeriodicThread: period must be > 0");
  if (thread_.joinable()) throw std::logic_error("PeriodicThread: started twice");
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = false;
    missed_ = 0;
    ticks_ = 0;
  }
  thread_ = std::thread(&PeriodicThread::run, this, period, std::move(tick));
}

void PeriodicThread::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

std::uint64_t PeriodicThread::missed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return missed_;
}

std::uint64_t PeriodicThread::ticks() const {
  std::lock_guard<std::mutex> lock(mu_);
  return ticks_;
}

void PeriodicThread::run(Nanos period, Tick tick) {
  using Clock = std::chrono::steady_clock;
  Nanos deadline = now();
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    // An absolute deadline: libstdc++ waits for a steady_clock time point with
    // pthread_cond_clockwait(CLOCK_MONOTONIC), so neither the time a tick took nor a late wake-up
    // shifts the ones after it (a relative sleep of `period` would add every delay to the
    // schedule). With the predicate it returns only at the deadline or on stop().
    if (wake_.wait_until(lock, Clock::time_point(std::chrono::nanoseconds(deadline)),
                         [this] { return stop_; }))
      return;
    ++ticks_;
    lock.unlock();
    tick(deadline, now());
    const Nanos end = now();
    lock.lock();
    deadline += period;
    if (deadline <= end) {  // late by a period or more: the passed deadlines are skipped
      const Nanos k = (end - deadline) / period + 1;
      missed_ += static_cast<std::uint64_t>(k);
      deadline += k * period;
    }
  }
}

}  // namespace dfg::drivers
