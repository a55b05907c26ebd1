// The deterministic scheduler: one thread, a discrete-event loop in simulated time. Runnable
// nodes run in graph order until none is, then the clock jumps to the next event (a delivery
// held back by the latency model, a timer, a wake-up); a split graph agrees on that instant with
// the other hosts through the StepClock.
#include <algorithm>
#include <mutex>

#include "executor/executor_core.hpp"
#include "executor/node_rt.hpp"

namespace dfg::detail {

void ExecutorCore::run_deterministic(RunResult& result) {
  std::optional<double> duration = options.duration ? options.duration : graph.duration;
  std::optional<Nanos> t_end;
  bool first_event = true;
  for (;;) {
    // Everything runnable now, in node order, until nothing is.
    bool progress = true;
    while (progress && !stop_requested) {
      progress = false;
      {
        std::lock_guard<std::mutex> lock(inject_mu);
        for (auto& [n, input, msg] : injected) deliver(n, input, std::move(msg));
        injected.clear();
      }
      for (auto& n : nodes) {
        if (n->busy_until > sim_now) continue;
        if (run_one(n.get(), 0)) progress = true;
      }
    }
    if (stop_requested) {
      if (!draining) {
        draining = true;
        stop_all_timers();
        for (auto& n : nodes) n->finished = true;
        if (failure.empty()) {  // drain what is in flight, timers off
          stop_requested = false;
          continue;
        }
      }
      break;
    }
    // Events at the next time.
    // Timers of non-sources do not keep a finished graph alive.
    bool pending_messages = pending_message_events > 0;
    const bool finished_here = !pending_messages && idle() && (draining || sources_done());
    Nanos t = 0;
    if (StepClock* clock = options.step_clock) {
      // A split graph: every host's executor takes the same next instant (the earliest of
      // all), after receiving what the others sent during this one.
      if (draining) {
        if (stop_reason.empty()) stop_reason = "stop requested";
        break;
      }
      const Nanos next_local = events.empty() ? StepClock::kNoEvent : events.top().t;
      try {
        t = clock->next_step(sim_now, next_local, finished_here);
      } catch (const std::exception& e) {
        fail(std::string("step clock: ") + e.what());
        log->error("{}", failure);
        break;
      }
      if (t == StepClock::kNoEvent) {
        if (stop_reason.empty())
          stop_reason = finished_here ? "every host finished" : "no more events";
        break;
      }
    } else {
      if (finished_here) {
        if (stop_reason.empty()) stop_reason = draining ? "stop requested" : "sources finished";
        break;
      }
      if (events.empty()) {
        if (stop_reason.empty()) stop_reason = "no more events";
        break;
      }
      t = events.top().t;
    }
    if (first_event) {
      first_event = false;
      if (duration) t_end = t + from_seconds(*duration);
    }
    if (t_end && t > *t_end) {
      if (stop_reason.empty()) stop_reason = "duration reached";
      sim_now = *t_end;
      break;
    }
    sim_now = std::max(sim_now, t);
    while (!events.empty() && events.top().t == t) {
      Event e = events.top();
      events.pop();
      if (e.kind != Event::kTimer) --pending_message_events;
      switch (e.kind) {
        case Event::kDeliver:
          emit(e.node, e.index, e.msg);
          break;
        case Event::kWake:
          break;
        case Event::kTimer: {
          NodeRt* n = e.node;
          bool rearm = false;
          {
            std::lock_guard<std::mutex> lock(n->mu);
            TimerRt& tm = n->timers[e.index];
            if (!tm.active || tm.generation != e.generation) break;
            if (!tm.pending) {
              tm.pending = true;
              n->due.push_back(e.index);
            } else {
              ++n->timer_overruns;
            }
            if (tm.period > 0) {
              tm.next += tm.period;
              rearm = true;
            } else {
              tm.active = false;
            }
          }
          if (rearm) arm_timer(n, e.index);
          break;
        }
      }
    }
  }
  result.end_time = sim_now;
}

}  // namespace dfg::detail
