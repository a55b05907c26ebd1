// five_point on 500 correspondences (20% outliers, 0.5 px noise): the node per method and the
// bare OpenCV calls (findEssentialMat + recoverPose on pixels) side by side.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdlib>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <random>

#include "dfg/testing.hpp"
#include "five_point.hpp"

namespace {

struct Scene {
  std::shared_ptr<dfg::msg::Matches> matches;
  std::vector<cv::Point2d> px1, px2;
  cv::Matx33d K{458.654, 0, 367.215, 0, 457.296, 248.375, 0, 0, 1};
};

Scene scene(int n) {
  Scene s;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-6, 6), uy(-4, 4), uz(2, 10), upx(0, 752), upy(0, 480);
  std::normal_distribution<double> noise(0, 0.5);
  const Eigen::Matrix3d R2 =
      Eigen::AngleAxisd(0.14, Eigen::Vector3d(0.1, 1, 0.2).normalized()).toRotationMatrix();
  const Eigen::Vector3d t2(0.4, 0.1, 0.1);  // camera 2 centre in camera 1 = world
  auto key = [](const Eigen::Matrix3d& R, const Eigen::Vector3d& t, dfg::Nanos stamp) {
    auto k = std::make_shared<dfg::msg::KeyImage>();
    k->stamp = stamp;
    auto& c = k->image.camera;
    c.width = 752;
    c.height = 480;
    c.fx = 458.654;
    c.fy = 457.296;
    c.cx = 367.215;
    c.cy = 248.375;
    for (int i = 0; i < 9; ++i) k->pose.T.R[static_cast<std::size_t>(i)] = R(i / 3, i % 3);
    k->pose.T.t = {t.x(), t.y(), t.z()};
    return k;
  };
  auto f1 = std::make_shared<dfg::msg::Features>(), f2 = std::make_shared<dfg::msg::Features>();
  f1->key_image = key(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 1);
  f2->key_image = key(R2, t2, 2);
  s.matches = std::make_shared<dfg::msg::Matches>();
  while (static_cast<int>(s.px1.size()) < n) {
    const Eigen::Vector3d X(ux(rng), uy(rng), uz(rng));
    const Eigen::Vector3d X2 = R2.transpose() * (X - t2);
    cv::Point2d a(458.654 * X.x() / X.z() + 367.215, 457.296 * X.y() / X.z() + 248.375);
    cv::Point2d b(458.654 * X2.x() / X2.z() + 367.215, 457.296 * X2.y() / X2.z() + 248.375);
    if (a.x < 0 || a.x >= 752 || a.y < 0 || a.y >= 480 || b.x < 0 || b.x >= 752 || b.y < 0 ||
        b.y >= 480)
      continue;
    if (s.px1.size() < static_cast<std::size_t>(n / 5)) {  // 20% outliers
      a = {upx(rng), upy(rng)};
      b = {upx(rng), upy(rng)};
    } else {
      a += cv::Point2d(noise(rng), noise(rng));
      b += cv::Point2d(noise(rng), noise(rng));
    }
    const int i = static_cast<int>(s.px1.size());
    s.px1.push_back(a);
    s.px2.push_back(b);
    f1->keypoints.push_back({static_cast<float>(a.x), static_cast<float>(a.y)});
    f2->keypoints.push_back({static_cast<float>(b.x), static_cast<float>(b.y)});
    s.matches->matches.push_back({i, i, 0});
  }
  s.matches->first = f1;
  s.matches->second = f2;
  return s;
}

void BM_BareFindEssentialRecoverPose(benchmark::State& state, int method) {
  const Scene s = scene(static_cast<int>(state.range(0)));
  int good = 0;
  for (auto _ : state) {
    cv::Mat mask, R, t;
    cv::Mat E = cv::findEssentialMat(s.px1, s.px2, s.K, method, 0.999, 1.0, 1000, mask);
    good = cv::recoverPose(E.rowRange(0, 3), s.px1, s.px2, s.K, R, t, mask);
  }
  state.counters["inliers"] = good;
}

void BM_FivePointNode(benchmark::State& state, const char* method, int lm_iterations) {
  const Scene s = scene(static_cast<int>(state.range(0)));
  auto r = dfg::testing::NodeRunner::of<dfg::five_point::FivePoint>(
      {{"method", method}, {"refine_iterations", lm_iterations}});
  int inliers = 0;
  for (auto _ : state) {
    r.push("matches", std::shared_ptr<const dfg::msg::Matches>(s.matches));
    r.step();
    state.PauseTiming();
    auto out = r.last<dfg::msg::RelativePose>("relative_pose");
    inliers = out && out->refined ? out->inliers : -1;
    r.clear_outputs();
    state.ResumeTiming();
  }
  state.counters["inliers"] = inliers;
}

}  // namespace

BENCHMARK_CAPTURE(BM_BareFindEssentialRecoverPose, ransac, cv::RANSAC)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BareFindEssentialRecoverPose, usac_default, cv::USAC_DEFAULT)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BareFindEssentialRecoverPose, usac_magsac, cv::USAC_MAGSAC)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BareFindEssentialRecoverPose, usac_fast, cv::USAC_FAST)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FivePointNode, usac_fast_lm10, "usac_fast", 10)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FivePointNode, usac_fast_lm0, "usac_fast", 0)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FivePointNode, usac_default_lm10, "usac_default", 10)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FivePointNode, usac_default_lm0, "usac_default", 0)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FivePointNode, ransac_lm10, "ransac", 10)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FivePointNode, usac_magsac_lm10, "usac_magsac", 10)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FivePointNode, usac_accurate_lm10, "usac_accurate", 10)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FivePointNode, lmeds_lm10, "lmeds", 10)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond);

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
