// bpa cost on 1000 points: a 2 x 1 m wall and a 0.5 m-radius pylon, 1 cm noise, seen from 3 m.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "ball_pivoting_mesher.hpp"
#include "bpa.hpp"
#include "dfg/testing.hpp"
#include "surface_sampler.hpp"

namespace {

dfg::msg::PointCloud scene(int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> nz(0, 0.01);
  dfg::msg::PointCloud c;
  c.stamp = 1;
  c.origins = {{-0.15, 0, 0}, {0.15, 0, 0}};
  for (int i = 0; i < n; ++i) {
    if (i % 2 == 0) {  // wall at z = 4
      c.points.push_back({static_cast<float>(-2 + 2 * u(rng)), static_cast<float>(-0.5 + u(rng)),
                          static_cast<float>(4 + nz(rng))});
    } else {  // pylon, axis along y through (1, *, 3)
      const double th = 2 * 3.14159265358979 * u(rng), r = 0.5 + nz(rng);
      c.points.push_back({static_cast<float>(1 + r * std::cos(th)),
                          static_cast<float>(-0.5 + u(rng)),
                          static_cast<float>(3 + r * std::sin(th))});
    }
  }
  return c;
}

void BM_BallPivotingTriangles(benchmark::State& state) {
  const auto c = scene(static_cast<int>(state.range(0)));
  std::size_t faces = 0;
  for (auto _ : state) {
    auto r = dfg::bpa::ball_pivoting_triangles(c.points, c.origins, 0.3);
    faces = r.triangles.size() / 3;
    benchmark::DoNotOptimize(r);
  }
  state.counters["faces"] = static_cast<double>(faces);
}
BENCHMARK(BM_BallPivotingTriangles)->Arg(1000)->Arg(3000)->Unit(benchmark::kMillisecond);

void BM_SampleFaces(benchmark::State& state) {
  const auto c = scene(1000);
  const auto r = dfg::bpa::ball_pivoting_triangles(c.points, c.origins, 0.3);
  std::vector<dfg::msg::Point3f> out;
  for (auto _ : state) {
    out.clear();
    benchmark::DoNotOptimize(
        dfg::bpa::sample_triangles(c.points, r.triangles, 0.05, 1, 1u << 20, out));
  }
  state.counters["samples"] = static_cast<double>(out.size());
}
BENCHMARK(BM_SampleFaces)->Unit(benchmark::kMillisecond);

// The whole node callback (filtering, mesh, compaction, sampling, publishing) through the harness.
void BM_BpaNode(benchmark::State& state) {
  auto cloud =
      std::make_shared<const dfg::msg::PointCloud>(scene(static_cast<int>(state.range(0))));
  auto r = dfg::testing::NodeRunner::of<dfg::bpa::Bpa>();
  std::size_t points = 0;
  for (auto _ : state) {
    r.push("cloud", cloud);
    r.step();
    points = r.last<dfg::msg::PointCloud>("dense_cloud")->points.size();
    r.clear_outputs();
  }
  state.counters["dense_points"] = static_cast<double>(points);
}
BENCHMARK(BM_BpaNode)->Arg(1000)->Arg(3000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
