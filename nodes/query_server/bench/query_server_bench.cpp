// query_server cost: one collision check (1.0 x 0.5 m at 0.1 m = 50 rays, or a corridor of
// 0.35 m) and the deserialization of a typical 5x5x5 m map, which the server pays once per map
// message.
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <random>

#include "dfg/testing.hpp"
#include "dfg_map_io/bt_check.hpp"
#include "dfg_map_io/octree_bytes.hpp"
#include "query_server.hpp"

namespace {

// A map as the map node publishes it: three clouds of 5000 points (a wall 5 m ahead, two
// pylons at 2.5 and 3.5 m, a floor) from two camera centres each, 5 m rays at 0.1 m, not pruned
// (the map node's lazy updates never prune).
const octomap::OcTree& typical_map() {
  static const octomap::OcTree map = [] {
    octomap::OcTree t(0.1);
    t.setProbHit(1 / (1 + std::exp(-0.4)));
    t.setProbMiss(1 / (1 + std::exp(0.4)));
    t.setClampingThresMin(1 / (1 + std::exp(1.4)));
    t.setClampingThresMax(1 / (1 + std::exp(-1.4)));
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    for (int cloud = 0; cloud < 3; ++cloud) {
      const float dz = 0.2f * cloud;
      octomap::Pointcloud pc;
      for (int i = 0; i < 5000; ++i) {
        double x, y, z;
        if (i % 4 < 2) {
          x = -2.5 + 5 * u(rng), y = -1.5 + 2.5 * u(rng), z = 5;
        } else if (i % 4 == 2) {
          const double th = 3.14159265 * (1 + u(rng));
          const bool first = u(rng) < 0.5;
          x = (first ? -1.0 : 1.2) + 0.3 * std::cos(th), y = -1.5 + 2.5 * u(rng);
          z = (first ? 2.5 : 3.5) + 0.3 * std::sin(th);
        } else {
          x = -2 + 4 * u(rng), y = 1.0, z = 1 + 4 * u(rng);
        }
        pc.push_back(float(x), float(y), float(z) + dz);
      }
      for (float ox : {-0.15f, 0.15f})
        t.insertPointCloud(pc, octomap::point3d(ox, 0, dz), 5.0, true);
      t.updateInnerOccupancy();
    }
    return t;
  }();
  return map;
}

dfg::msg::OccupancyMap map_message() {
  dfg::msg::OccupancyMap m;
  m.stamp = 1;
  m.resolution = 0.1;
  m.data = dfg::map_io::tree_to_bytes(typical_map());
  m.voi_size = {5, 5, 5};
  m.voi_center = {0, 0, 0.4};
  return m;
}

// What the server does with each map message: check every byte, then let octomap read them.
void BM_Deserialize(benchmark::State& state) {
  const auto m = map_message();
  std::size_t nodes = 0;
  for (auto _ : state) nodes = dfg::map_io::tree_from_bytes(m.data)->size();
  state.counters["bytes"] = static_cast<double>(m.data.size());
  state.counters["nodes"] = static_cast<double>(nodes);
}
BENCHMARK(BM_Deserialize)->Unit(benchmark::kMillisecond);

void BM_CheckBytesOnly(benchmark::State& state) {
  const auto m = map_message();
  for (auto _ : state) benchmark::DoNotOptimize(dfg::map_io::check_bt_bytes(m.data).ok);
}
BENCHMARK(BM_CheckBytesOnly)->Unit(benchmark::kMicrosecond);

// The service call through the harness; d_crit in m, unknown-aware mode, and the drone in front
// of the wall (x 0: the wall 4.6 m ahead, nothing closer) or of a pylon (x -1: 1.8 m ahead).
void BM_CollisionCheck(benchmark::State& state) {
  auto r = dfg::testing::NodeRunner::of<dfg::query_server::QueryServer>();
  r.push("map", map_message());
  dfg::msg::Pose p;
  p.T.t = {state.range(2) == 0 ? 0.0 : -1.0, 0, 0.4};
  r.push("pose", p);
  r.step();
  dfg::msg::MapQuery q;
  q.d_crit = static_cast<double>(state.range(0));
  q.unknown_is_unsafe = state.range(1) != 0;
  double hr = 0;
  for (auto _ : state) {
    auto res = r.call<dfg::msg::MapQueryResult>("collision_check", q);
    hr = res->hit_rate;
  }
  state.counters["hit_rate"] = hr;
}
BENCHMARK(BM_CollisionCheck)
    ->ArgNames({"d_crit", "unknown", "pylon"})
    ->Args({2, 0, 0})
    ->Args({5, 0, 0})
    ->Args({5, 1, 0})
    ->Args({2, 0, 1})
    ->Args({2, 1, 1})
    ->Unit(benchmark::kMicrosecond);

// The corridor mode on the same map and poses: radius 0.35 m (body 0.25 + margin 0.1), d_crit
// in m, the drone before the wall or the pylon; beside the rectangle for the same query.
void BM_CorridorCheck(benchmark::State& state) {
  auto r = dfg::testing::NodeRunner::of<dfg::query_server::QueryServer>();
  r.push("map", map_message());
  dfg::msg::Pose p;
  p.T.t = {state.range(1) == 0 ? 0.0 : -1.0, 0, 0.4};
  r.push("pose", p);
  r.step();
  dfg::msg::MapQuery q;
  q.mode = dfg::msg::MapQuery::Mode::kCorridor;
  q.radius = 0.35;
  q.d_crit = static_cast<double>(state.range(0));
  std::int32_t cells = 0, occupied = 0;
  for (auto _ : state) {
    auto res = r.call<dfg::msg::MapQueryResult>("collision_check", q);
    cells = res->cells;
    occupied = res->occupied;
  }
  state.counters["cells"] = cells;
  state.counters["occupied"] = occupied;
}
BENCHMARK(BM_CorridorCheck)
    ->ArgNames({"d_crit", "pylon"})
    ->Args({2, 0})
    ->Args({5, 0})
    ->Args({2, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
