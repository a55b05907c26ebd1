// PeriodicThread: ticks on the absolute grid start + k * period, never before their deadline, an
// overrun skips the passed deadlines instead of catching up, stop() wakes and joins. No bound on
// how late a tick may be (that depends on the machine's load: nodes/ar_drone2/README.md has the
// measured figures); only what holds on any machine.
#include "dfg_drivers/periodic_thread.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

using dfg::Nanos;
using dfg::drivers::PeriodicThread;

namespace {

struct Tick {
  Nanos deadline, now, end;
};

class Recorder {
 public:
  void add(const Tick& t) {
    std::lock_guard<std::mutex> lock(mu_);
    ticks_.push_back(t);
  }
  std::vector<Tick> ticks() const {
    std::lock_guard<std::mutex> lock(mu_);
    return ticks_;
  }
  /// Waits (without a deadline that could fail on a slow machine: ctest's timeout is the bound)
  /// until `n` ticks ran.
  void wait_for(std::size_t n) const {
    while (ticks().size() < n) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

 private:
  mutable std::mutex mu_;
  std::vector<Tick> ticks_;
};

}  // namespace

TEST(PeriodicThread, TicksOnTheAbsoluteGridAndNeverEarly) {
  constexpr Nanos kPeriod = dfg::from_millis(5);
  Recorder rec;
  PeriodicThread t;
  const Nanos before = PeriodicThread::now();
  t.start(kPeriod, [&](Nanos deadline, Nanos now) { rec.add({deadline, now, 0}); });
  EXPECT_TRUE(t.running());
  rec.wait_for(20);
  t.stop();
  EXPECT_FALSE(t.running());
  const auto ticks = rec.ticks();
  ASSERT_GE(ticks.size(), 20u);
  EXPECT_GE(ticks[0].deadline, before);  // the first is due at start
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    EXPECT_GE(ticks[i].now, ticks[i].deadline) << i;
    // on the grid of the first deadline, whatever the delays were (skipped ones included)
    EXPECT_EQ((ticks[i].deadline - ticks[0].deadline) % kPeriod, 0) << i;
    if (i > 0) {
      EXPECT_GT(ticks[i].deadline, ticks[i - 1].deadline) << i;
    }
  }
  // every deadline from the first to the last either ran or was counted as missed (missed()
  // may also hold deadlines after the last tick, skipped when it ended late)
  const auto span =
      static_cast<std::uint64_t>((ticks.back().deadline - ticks[0].deadline) / kPeriod + 1);
  EXPECT_LE(span, t.ticks() + t.missed());
  EXPECT_GE(span, t.ticks());
  EXPECT_EQ(t.ticks(), ticks.size());
  // no tick after stop() returned
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(rec.ticks().size(), ticks.size());
}

TEST(PeriodicThread, AnOverrunSkipsThePassedDeadlinesInsteadOfABurst) {
  constexpr Nanos kPeriod = dfg::from_millis(4);
  Recorder rec;
  PeriodicThread t;
  t.start(kPeriod, [&](Nanos deadline, Nanos now) {
    if (rec.ticks().size() == 3)  // one tick takes 3.5 periods
      std::this_thread::sleep_for(std::chrono::nanoseconds(kPeriod * 7 / 2));
    rec.add({deadline, now, PeriodicThread::now()});
  });
  rec.wait_for(6);
  t.stop();
  const auto ticks = rec.ticks();
  // at least the 3 deadlines inside the long tick were skipped (more if the machine was busy)
  EXPECT_GE(t.missed(), 3u);
  // the tick after the long one is due after it ended: the passed deadlines are not made up
  EXPECT_GT(ticks[4].deadline, ticks[3].end);
  EXPECT_GE(ticks[4].deadline - ticks[3].deadline, 4 * kPeriod);
  for (std::size_t i = 1; i < ticks.size(); ++i)
    EXPECT_EQ((ticks[i].deadline - ticks[0].deadline) % kPeriod, 0) << i;
}

TEST(PeriodicThread, StopWakesTheThreadInsteadOfWaitingOutThePeriod) {
  PeriodicThread t;
  Recorder rec;
  t.start(dfg::from_seconds(3600), [&](Nanos d, Nanos n) { rec.add({d, n, 0}); });
  rec.wait_for(1);  // the first tick is due at once
  const auto t0 = std::chrono::steady_clock::now();
  t.stop();
  // an hour's period: a stop that slept it out would hit ctest's timeout long before
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
  EXPECT_EQ(rec.ticks().size(), 1u);
  t.stop();  // idempotent
}

TEST(PeriodicThread, BadUseIsRefused) {
  PeriodicThread t;
  EXPECT_THROW(t.start(0, [](Nanos, Nanos) {}), std::invalid_argument);
  EXPECT_THROW(t.start(-5, [](Nanos, Nanos) {}), std::invalid_argument);
  t.start(dfg::from_millis(10), [](Nanos, Nanos) {});
  EXPECT_THROW(t.start(dfg::from_millis(10), [](Nanos, Nanos) {}), std::logic_error);
  t.stop();
  // startable again after a stop
  Recorder rec;
  t.start(dfg::from_millis(10), [&](Nanos d, Nanos n) { rec.add({d, n, 0}); });
  rec.wait_for(1);
  t.stop();
}
