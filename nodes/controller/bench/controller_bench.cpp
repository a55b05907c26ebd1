// Cost of one control tick, through the node harness (so it includes publishing the command
// and the harness's bookkeeping; the map query is answered at once by a trivial function).
#include <benchmark/benchmark.h>

#include <optional>

#include "controller.hpp"
#include "dfg/testing.hpp"
#include "dfg_msg/control.hpp"

using dfg::msg::MapQuery;
using dfg::msg::MapQueryResult;
using dfg::msg::VelocityCommand;
using dfg::testing::NodeRunner;

namespace {
void answer(NodeRunner& r, double hit_rate) {
  r.answer<MapQuery, MapQueryResult>(
      "map", [hit_rate](const MapQuery& q) -> std::optional<MapQueryResult> {
        MapQueryResult m;
        m.stamp = m.query_stamp = q.stamp;
        m.hit_rate = q.alpha == 0.0 ? hit_rate : 0.0;  // forward blocked by `hit_rate`, sides free
        m.map_empty = false;
        m.map_stamp = q.stamp - dfg::from_millis(100);
        m.map_age = dfg::from_millis(100);
        return m;
      });
}

// Autonomous controller, all directions free: the average tick over whole cycles (baseline,
// decision query, forward step) with per-tick monitoring of the forward motion.
void BM_AutonomousTick(benchmark::State& state) {
  auto r = NodeRunner::of<dfg::controller::Controller>(
      {{"mode", "autonomous"}, {"check_during_motion", state.range(0) != 0}});
  answer(r, 0.0);
  const dfg::Nanos period = dfg::from_millis(100);
  std::int64_t n = 0;
  for (auto _ : state) {
    r.advance(period);
    if (++n % 1024 == 0) r.clear_outputs();
  }
  state.counters["queries_per_tick"] = static_cast<double>(r.calls("map")) / static_cast<double>(n);
}
BENCHMARK(BM_AutonomousTick)->Arg(0)->Arg(1)->ArgName("monitor");

// Autonomous decision with forward blocked: forward + one side query in one tick.
void BM_AutonomousEvasionDecision(benchmark::State& state) {
  auto r = NodeRunner::of<dfg::controller::Controller>({{"mode", "autonomous"},
                                                        {"baseline_amplitude", 0.0},
                                                        {"evade_distance", 0.05},
                                                        {"check_during_motion", false}});
  answer(r, 0.5);
  const dfg::Nanos period = dfg::from_millis(100);
  std::int64_t n = 0;
  for (auto _ : state) {
    r.advance(period);  // every tick is a decision (the evasion step lasts one tick)
    if (++n % 1024 == 0) r.clear_outputs();
  }
  state.counters["queries_per_tick"] = static_cast<double>(r.calls("map")) / static_cast<double>(n);
}
BENCHMARK(BM_AutonomousEvasionDecision);

// Assisted controller: one operator command and one checked tick.
void BM_AssistedTick(benchmark::State& state) {
  auto r = NodeRunner::of<dfg::controller::Controller>({{"mode", "assisted"}});
  answer(r, 0.0);
  const dfg::Nanos period = dfg::from_millis(100);
  std::int64_t n = 0;
  VelocityCommand c;
  c.vx = 0.5;
  c.vy = 0.1;
  for (auto _ : state) {
    c.stamp = r.now() + 1;
    r.push("operator_cmd", c);
    r.advance(period);
    if (++n % 1024 == 0) r.clear_outputs();
  }
}
BENCHMARK(BM_AssistedTick);
}  // namespace

BENCHMARK_MAIN();
