// One 640x360 frame through the depth filter: the update of every seed of its reference frames
// (an epipolar search and the Gaussian x Beta update each) in the main graph's scene, with
// frames rendered by the simulator at true poses, 2 m and 1 m before the pylons. The filter is
// warmed up over a few frames so that its references carry seeds of a realistic age (wide and
// narrow search intervals mixed).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "depth_filter.hpp"
#include "dfg/testing.hpp"
#include "test/sim_frames.hpp"

using namespace dfg;
using namespace dfg::depth_filter::testing;

namespace {

// The sway of the tests, starting `ahead` m forward of the scene's start (the pylons are 2 m
// ahead of it; the benchmark's argument is in cm).
sim::Rigid pose_of(int k, double ahead) {
  const double t = 0.1 * k;
  return camera_at({ahead + 0.05 * t, 0.12 * std::sin(2 * M_PI * t / 3.1),
                    1.0 + 0.15 * std::sin(2 * M_PI * t / 2.3)});
}

void BM_FrameUpdate(benchmark::State& state) {
  SimCamera cam(pylons_scene());
  const double ahead = static_cast<double>(state.range(0)) / 100.0;
  std::vector<msg::KeyImage> frames;
  for (int k = 0; k < 40; ++k)
    frames.push_back(cam.render(pose_of(k, ahead), from_seconds(0.1) * (k + 1), k + 1).frame);
  std::size_t seeds = 0, iterations = 0;
  double candidates = 0, searches = 0;
  for (auto _ : state) {
    // A fresh filter every 40 frames (outside the timing), warmed up over 8 frames.
    state.PauseTiming();
    auto r = testing::NodeRunner::of<depth_filter::DepthFilter>(
        {{"threads", static_cast<int>(state.range(1))}});
    for (int k = 0; k < 8; ++k) {
      r.push("frame", frames[static_cast<std::size_t>(k)]);
      r.step();
    }
    state.ResumeTiming();
    for (std::size_t k = 8; k < frames.size(); ++k) {
      r.push("frame", frames[k]);
      r.step();
    }
    state.PauseTiming();
    seeds += r.node_as<depth_filter::DepthFilter>().seed_count();
    candidates += static_cast<double>(r.counter("search_candidates"));
    for (const char* c :
         {"search_found", "search_behind", "search_out_of_view", "search_edge_parallel",
          "search_warp_degenerate", "search_no_match", "search_ambiguous"})
      searches += static_cast<double>(r.counter(c));
    ++iterations;
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(frames.size() - 8));
  state.counters["seeds_left"] = static_cast<double>(seeds) / static_cast<double>(iterations);
  state.counters["candidates_per_search"] = candidates / searches;
  state.counters["searches_per_frame"] = searches / static_cast<double>(iterations * frames.size());
  state.counters["ms_per_frame"] = benchmark::Counter(
      static_cast<double>(frames.size() - 8) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
// 2 m and 1 m before the pylons (the flight's costly frames are the near ones: long segments),
// on one thread and on two (the node's `threads`; the same points either way)
BENCHMARK(BM_FrameUpdate)
    ->Args({0, 1})
    ->Args({100, 1})
    ->Args({0, 2})
    ->Args({100, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
BENCHMARK_MAIN();
