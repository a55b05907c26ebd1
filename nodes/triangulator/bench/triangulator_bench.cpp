// The triangulator on 1000 noisy synthetic matches vs the bare cv::triangulatePoints it calls.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdlib>

#include <Eigen/Core>
#include <opencv2/calib3d.hpp>
#include <random>

#include "dfg/testing.hpp"
#include "triangulator.hpp"

namespace {

std::shared_ptr<const dfg::msg::RelativePose> pair(int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(20, 700), v(20, 460), z(2, 7);
  std::normal_distribution<double> noise(0, 0.5);
  auto key = [](double cx_world, dfg::Nanos stamp) {
    auto k = std::make_shared<dfg::msg::KeyImage>();
    k->stamp = stamp;
    k->pose.T.t.x = cx_world;
    auto& c = k->image.camera;
    c.width = 752;
    c.height = 480;
    c.fx = 458.654;
    c.fy = 457.296;
    c.cx = 367.215;
    c.cy = 248.375;
    return k;
  };
  auto f1 = std::make_shared<dfg::msg::Features>(), f2 = std::make_shared<dfg::msg::Features>();
  f1->key_image = key(0, 1);
  f2->key_image = key(0.3, 2);
  auto m = std::make_shared<dfg::msg::Matches>();
  for (int i = 0; i < n; ++i) {
    const double a = u(rng), b = v(rng), d = z(rng);
    const double x = (a - 367.215) / 458.654 * d;
    f1->keypoints.push_back(
        {static_cast<float>(a + noise(rng)), static_cast<float>(b + noise(rng))});
    f2->keypoints.push_back({static_cast<float>(458.654 * (x - 0.3) / d + 367.215 + noise(rng)),
                             static_cast<float>(b + noise(rng))});
    m->matches.push_back({i, i, 0});
  }
  m->first = f1;
  m->second = f2;
  auto rp = std::make_shared<dfg::msg::RelativePose>();
  rp->first = f1->key_image->pose;
  rp->second = f2->key_image->pose;
  rp->refined = true;
  rp->inlier_mask.assign(static_cast<std::size_t>(n), 1);
  rp->matches = m;
  return rp;
}

void BM_BareTriangulatePoints(benchmark::State& state) {
  const auto rp = pair(static_cast<int>(state.range(0)));
  const auto& m = *rp->matches;
  cv::Mat x1(2, static_cast<int>(m.matches.size()), CV_64F), x2 = x1.clone(), X;
  for (int i = 0; i < x1.cols; ++i) {
    const auto& a = m.first->keypoints[static_cast<std::size_t>(i)];
    const auto& b = m.second->keypoints[static_cast<std::size_t>(i)];
    x1.at<double>(0, i) = (a.x - 367.215) / 458.654;
    x1.at<double>(1, i) = (a.y - 248.375) / 457.296;
    x2.at<double>(0, i) = (b.x - 367.215) / 458.654;
    x2.at<double>(1, i) = (b.y - 248.375) / 457.296;
  }
  const cv::Matx34d P1(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0),
      P2(1, 0, 0, -0.3, 0, 1, 0, 0, 0, 0, 1, 0);
  for (auto _ : state) {
    cv::triangulatePoints(P1, P2, x1, x2, X);
    benchmark::DoNotOptimize(X.data);
  }
}

void BM_TriangulatorNode(benchmark::State& state) {
  const auto rp = pair(static_cast<int>(state.range(0)));
  auto r = dfg::testing::NodeRunner::of<dfg::triangulator::Triangulator>();
  std::size_t n = 0;
  for (auto _ : state) {
    r.push("relative_pose", rp);
    r.step();
    state.PauseTiming();
    n = r.last<dfg::msg::PointCloud>("cloud")->points.size();
    r.clear_outputs();
    state.ResumeTiming();
  }
  state.counters["points"] = static_cast<double>(n);
}

}  // namespace

BENCHMARK(BM_BareTriangulatePoints)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TriangulatorNode)->Arg(1000)->Unit(benchmark::kMicrosecond);
// DFG_BENCH_MALLOPT=1 applies the malloc setting of docs/platform.md (trap 3) before running, to
// show what a process that sets it at start-up gets.
int main(int argc, char** argv) {
  if (const char* m = std::getenv("DFG_BENCH_MALLOPT"); m && *m == '1') {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
