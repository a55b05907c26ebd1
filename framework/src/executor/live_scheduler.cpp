// The live scheduler: nodes run on a pool of worker threads, timers fire from a timer thread on
// the wall clock; the calling thread watches for the end (sources done and idle, duration, stop)
// and drains.
#include <algorithm>
#include <chrono>
#include <mutex>
#include <thread>

#include "executor/executor_core.hpp"
#include "executor/node_rt.hpp"

namespace dfg::detail {

void ExecutorCore::maybe_schedule(NodeRt* n) {
  if (deterministic()) return;
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(n->mu);
    if (!n->scheduled && n->has_work_locked()) {
      n->scheduled = true;
      wake = true;
    }
  }
  if (wake) {
    {
      std::lock_guard<std::mutex> lock(ready_mu);
      ready.push_back(n);
    }
    ready_cv.notify_one();
  }
}

void ExecutorCore::worker_loop(int tid) {
  for (;;) {
    NodeRt* n = nullptr;
    {
      std::unique_lock<std::mutex> lock(ready_mu);
      ready_cv.wait(lock, [&] { return workers_stop || !ready.empty(); });
      if (workers_stop || ready.empty()) return;  // stopping
      n = ready.front();
      ready.pop_front();
    }
    // A small budget per turn keeps busy nodes from starving others while amortizing the
    // ready-queue hand-off across bursts.
    // (Stopping ends the turn: a node with a backlog would otherwise hold the run past its drain
    // timeout, 32 callbacks at a time, until its queue was empty.)
    for (int k = 0; k < 32 && !workers_stop; ++k)
      if (!run_one(n, tid)) break;
    bool again = false;
    {
      std::lock_guard<std::mutex> lock(n->mu);
      again = !workers_stop && n->has_work_locked();
      if (!again) n->scheduled = false;
    }
    if (again) {
      {
        std::lock_guard<std::mutex> lock(ready_mu);
        ready.push_back(n);
      }
      ready_cv.notify_one();
    } else if (watching_idle.load()) {
      state_cv.notify_all();  // the monitor is waiting for idleness
    }
  }
}

void ExecutorCore::timer_loop() {
  std::unique_lock<std::mutex> lock(timer_mu);
  for (;;) {
    if (timer_stop) return;
    if (timer_queue.empty()) {
      timer_cv.wait(lock);
      continue;
    }
    TimerEntry top = timer_queue.top();
    Nanos now_s = steady_now();
    if (top.due_steady > now_s) {
      timer_cv.wait_for(lock, std::chrono::nanoseconds(top.due_steady - now_s));
      continue;
    }
    timer_queue.pop();
    lock.unlock();
    NodeRt* n = top.node;
    bool rearm = false;
    {
      std::lock_guard<std::mutex> nl(n->mu);
      TimerRt& t = n->timers[top.timer];
      if (t.active && t.generation == top.generation) {
        if (!t.pending) {
          t.pending = true;
          n->due.push_back(top.timer);
        } else {
          ++n->timer_overruns;  // the node is behind: skip, never pile up
        }
        if (t.period > 0) {
          t.next += t.period;
          Nanos wn = wall_now();
          if (t.next < wn - t.period) t.next = wn;  // far behind: resume the cadence from now
          rearm = true;
        } else {
          t.active = false;
        }
      }
    }
    if (rearm) arm_timer(n, top.timer);
    maybe_schedule(n);
    lock.lock();
  }
}

void ExecutorCore::run_live(RunResult& result) {
  int nworkers = options.workers > 0
                     ? options.workers
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  timer_thread = std::thread([this] { timer_loop(); });
  for (int i = 0; i < nworkers; ++i) workers.emplace_back([this, i] { worker_loop(i); });
  for (auto& n : nodes) maybe_schedule(n.get());
  std::optional<double> duration = options.duration ? options.duration : graph.duration;
  std::optional<SteadyClock::time_point> t_end;
  if (duration)
    t_end = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                     std::chrono::duration<double>(*duration));
  {
    std::unique_lock<std::mutex> lock(state_mu);
    for (;;) {
      if (stop_requested) break;
      if (t_end && SteadyClock::now() >= *t_end) {
        if (stop_reason.empty()) stop_reason = "duration reached";
        break;
      }
      lock.unlock();
      // watching_idle before idle(): a worker that goes idle after idle() looked at its node
      // sees the flag and wakes the monitor (both seq_cst; the node's mutex orders the rest).
      bool sources = sources_done();
      if (sources) watching_idle = true;
      bool done = sources && idle();
      lock.lock();
      if (done) {
        if (stop_reason.empty()) stop_reason = "sources finished";
        break;
      }
      state_cv.wait_for(lock, std::chrono::milliseconds(20));
    }
  }
  // Drain: no new timer events; let queued messages be processed, within the drain timeout.
  draining = true;
  watching_idle = true;
  stop_all_timers();
  auto drain_end = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                            std::chrono::duration<double>(options.drain_timeout));
  while (!idle() && SteadyClock::now() < drain_end) {
    std::unique_lock<std::mutex> lock(state_mu);
    state_cv.wait_for(lock, std::chrono::milliseconds(5));
  }
  if (!idle())
    log->warn("drain timeout ({} s): stopping with messages still queued", options.drain_timeout);
  {
    std::lock_guard<std::mutex> lock(ready_mu);
    workers_stop = true;
    ready.clear();
  }
  ready_cv.notify_all();
  for (auto& w : workers) w.join();
  workers.clear();
  {
    std::lock_guard<std::mutex> lock(timer_mu);
    timer_stop = true;
  }
  timer_cv.notify_all();
  timer_thread.join();
  result.end_time = wall_now();
}

}  // namespace dfg::detail
