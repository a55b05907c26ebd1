// map cost: one semi-dense cloud of 5000 points (a wall 5 m ahead, two pylons at 2.5 and 3.5 m,
// a floor) seen from two camera centres 0.3 m apart: 2 x 5000 rays of up to 5 m at 0.1 m,
// cropped to 5x5x5 m around the drone before each insert. The drone moves back and forth by
// 0.2 m between clouds so that the crop has work and the map is in a steady state.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "dfg/testing.hpp"
#include "dfg_map_io/octree_bytes.hpp"
#include "local_octree.hpp"
#include "map.hpp"

namespace {

dfg::msg::PointCloud scene(int n, double dz) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> nz(0, 0.01);
  dfg::msg::PointCloud c;
  c.origins = {{-0.15, 0, dz}, {0.15, 0, dz}};
  for (int i = 0; i < n; ++i) {
    double x, y, z;
    switch (i % 4) {
      case 0:  // wall, x in [-2.5, 2.5], y in [-1.5, 1.0] (y down), z = 5
      case 1:
        x = -2.5 + 5 * u(rng), y = -1.5 + 2.5 * u(rng), z = 5 + nz(rng);
        break;
      case 2: {  // pylons of radius 0.3 m at (-1, *, 2.5) and (1.2, *, 3.5), their front halves
        const double th = 3.14159265 * (1 + u(rng));
        const bool first = u(rng) < 0.5;
        x = (first ? -1.0 : 1.2) + 0.3 * std::cos(th), y = -1.5 + 2.5 * u(rng);
        z = (first ? 2.5 : 3.5) + 0.3 * std::sin(th);
        break;
      }
      default:  // floor 1 m below the camera, z in [1, 5]
        x = -2 + 4 * u(rng), y = 1.0 + nz(rng), z = 1 + 4 * u(rng);
    }
    c.points.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(z + dz)});
  }
  return c;
}

octomap::Pointcloud to_octomap(const dfg::msg::PointCloud& c) {
  octomap::Pointcloud p;
  for (const auto& q : c.points) p.push_back(q.x, q.y, q.z);
  return p;
}

std::vector<octomap::point3d> origins(const dfg::msg::PointCloud& c) {
  std::vector<octomap::point3d> o;
  for (const auto& v : c.origins) o.emplace_back(float(v.x), float(v.y), float(v.z));
  return o;
}

dfg::map::LocalOcTree make_tree() {
  dfg::map::LocalOcTree t(0.1);
  t.setProbHit(1 / (1 + std::exp(-0.4)));
  t.setProbMiss(1 / (1 + std::exp(0.4)));
  t.setClampingThresMin(1 / (1 + std::exp(1.4)));
  t.setClampingThresMax(1 / (1 + std::exp(-1.4)));
  return t;
}

dfg::map::InsertMethod method_of(std::int64_t arg) {
  return arg == 0   ? dfg::map::InsertMethod::kInsertPointCloud
         : arg == 1 ? dfg::map::InsertMethod::kBatch
                    : dfg::map::InsertMethod::kGrid;
}
const char* method_name(std::int64_t arg) {
  return arg == 0 ? "insert_point_cloud" : arg == 1 ? "batch" : "grid";
}

// crop + insert, as the node does per cloud; method 0: insertPointCloud, 1: batch, 2: grid
void BM_CropAndInsert(benchmark::State& state) {
  const auto method = method_of(state.range(0));
  const auto c0 = scene(static_cast<int>(state.range(1)), 0.0),
             c1 = scene(static_cast<int>(state.range(1)), 0.2);
  const auto p0 = to_octomap(c0), p1 = to_octomap(c1);
  const auto o0 = origins(c0), o1 = origins(c1);
  auto t = make_tree();
  int k = 0;
  auto once = [&] {
    const bool odd = (k++ & 1) != 0;
    const float z = odd ? 0.2f : 0.0f;
    t.crop(octomap::point3d(-2.5f, -2.5f, z - 2.5f), octomap::point3d(2.5f, 2.5f, z + 2.5f));
    t.insert_cloud(odd ? p1 : p0, odd ? o1 : o0, 5.0, method);
  };
  for (int i = 0; i < 6; ++i) once();  // steady state
  for (auto _ : state) once();
  state.counters["nodes"] = static_cast<double>(t.size());
}
BENCHMARK(BM_CropAndInsert)
    ->ArgNames({"method", "points"})
    ->Args({0, 5000})
    ->Args({1, 5000})
    ->Args({2, 5000})
    ->Args({0, 2500})
    ->Args({1, 2500})
    ->Args({2, 2500})
    ->Unit(benchmark::kMillisecond);

void BM_Crop(benchmark::State& state) {
  const auto c0 = scene(5000, 0.0), c1 = scene(5000, 0.2);
  auto t = make_tree();
  for (int i = 0; i < 6; ++i) {
    const auto& c = (i & 1) ? c1 : c0;
    t.insert_cloud(to_octomap(c), origins(c), 5.0, dfg::map::InsertMethod::kGrid);
  }
  for (auto _ : state) {
    state.PauseTiming();
    dfg::map::LocalOcTree copy(t);
    state.ResumeTiming();
    benchmark::DoNotOptimize(
        copy.crop(octomap::point3d(-2.5f, -2.5f, -2.3f), octomap::point3d(2.5f, 2.5f, 2.7f)));
    state.PauseTiming();
    { dfg::map::LocalOcTree gone(std::move(copy)); }
    state.ResumeTiming();
  }
}
BENCHMARK(BM_Crop)->Unit(benchmark::kMillisecond);

// what publishing costs: the .bt bytes and the cell counts
void BM_SerializeAndCount(benchmark::State& state) {
  const auto c0 = scene(5000, 0.0), c1 = scene(5000, 0.2);
  auto t = make_tree();
  for (int i = 0; i < 6; ++i) {
    const auto& c = (i & 1) ? c1 : c0;
    t.crop(octomap::point3d(-2.5f, -2.5f, -2.5f), octomap::point3d(2.5f, 2.5f, 2.7f));
    t.insert_cloud(to_octomap(c), origins(c), 5.0, dfg::map::InsertMethod::kGrid);
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto b = dfg::map_io::tree_to_bytes(t);
    bytes = b.size();
    benchmark::DoNotOptimize(t.count_cells());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["nodes"] = static_cast<double>(t.size());
}
BENCHMARK(BM_SerializeAndCount)->Unit(benchmark::kMillisecond);

// The whole node callback: crop, insert, serialize, count, publish (through the harness).
void BM_MapNode(benchmark::State& state) {
  auto r =
      dfg::testing::NodeRunner::of<dfg::map::Map>({{"insert_method", method_name(state.range(0))}});
  auto c0 = scene(5000, 0.0), c1 = scene(5000, 0.2);
  auto m0 = std::make_shared<const dfg::msg::PointCloud>(c0),
       m1 = std::make_shared<const dfg::msg::PointCloud>(c1);
  int k = 0;
  auto once = [&] {
    const bool odd = (k++ & 1) != 0;
    dfg::msg::Pose pose;
    pose.T.t = {0, 0, odd ? 0.2 : 0.0};
    r.push("pose", pose);
    r.push("cloud", odd ? m1 : m0);
    r.step();
    r.clear_outputs();
  };
  for (int i = 0; i < 6; ++i) once();
  for (auto _ : state) once();
}
BENCHMARK(BM_MapNode)->ArgName("method")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
