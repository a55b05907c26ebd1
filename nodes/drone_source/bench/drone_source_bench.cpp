// drone_source benchmark: a whole simulated second of the node (10 frames, 170 navdata, ground
// truth) through the harness. The renderer's own benchmarks are libs/sim/bench (bench_lib_sim).
#include <benchmark/benchmark.h>

#include "dfg/testing.hpp"
#include "dfg_msg/image.hpp"
#include "drone_source.hpp"

using namespace dfg::drone_source;

// One simulated second of the default node: how much faster than real time a flight runs.
static void BM_SimulatedSecond(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto r = dfg::testing::NodeRunner::of<DroneSource>();
    r.start();
    state.ResumeTiming();
    r.advance_to(dfg::from_seconds(1.0));
    benchmark::DoNotOptimize(r.outputs<dfg::msg::Image>("image").size());
  }
  state.counters["x_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatedSecond)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
