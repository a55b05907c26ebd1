// Matching N x N real SIFT descriptors both ways (ratio 0.7 + back-matching): the node's Eigen
// path and its OpenCV option against a bare cv::BFMatcher knn written here, side by side.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdlib>

#include <cstdlib>
#include <map>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dfg/testing.hpp"
#include "matcher.hpp"

namespace {

std::string data() {
  const char* env = std::getenv("DFG_DATA");
  return (env ? std::string(env) : std::string(DFG_SOURCE_DIR) + "/../shared/data") +
         "/euroc_v1_01_easy_micro/";
}

// Descriptors of several real EuRoC images, concatenated up to n rows (one image has < 2000).
cv::Mat descriptors(const std::vector<std::string>& files, int n, bool orb) {
  cv::Mat all;
  for (const auto& f : files) {
    const cv::Mat img = cv::imread(data() + f, cv::IMREAD_GRAYSCALE);
    if (img.empty()) return {};
    cv::Ptr<cv::Feature2D> det = orb ? cv::Ptr<cv::Feature2D>(cv::ORB::create(1000))
                                     : cv::Ptr<cv::Feature2D>(cv::SIFT::create(1000));
    std::vector<cv::KeyPoint> kp;
    cv::Mat d;
    det->detectAndCompute(img, cv::noArray(), kp, d);
    all.push_back(d);
    if (all.rows >= n) break;
  }
  return all.rows >= n ? all.rowRange(0, n).clone() : cv::Mat();
}

struct Pair {
  cv::Mat a, b;
};
const Pair& pair(int n, bool orb = false) {
  static std::map<std::pair<int, bool>, Pair> cache;
  auto it = cache.find({n, orb});
  if (it != cache.end()) return it->second;
  const std::vector<std::string> left{"lcd_frames/left_img_1.png", "lcd_frames/left_img_3.png",
                                      "lcd_frames/left_img_0.png"};
  const std::vector<std::string> right{"lcd_frames/right_img_1.png", "lcd_frames/right_img_3.png",
                                       "lcd_frames/right_img_0.png"};
  return cache[{n, orb}] = Pair{descriptors(left, n, orb), descriptors(right, n, orb)};
}

dfg::msg::Features features(const cv::Mat& d, dfg::Nanos stamp) {
  dfg::msg::Features f;
  f.stamp = stamp;
  f.descriptor_size = d.cols;
  f.keypoints.resize(static_cast<std::size_t>(d.rows));
  if (d.type() == CV_8U) {
    f.descriptor_type = dfg::msg::Features::DescriptorType::kBinary;
    f.descriptors_u8.assign(d.data, d.data + d.total());
  } else {
    f.descriptors_f32.assign(d.ptr<float>(), d.ptr<float>() + d.total());
  }
  return f;
}

// The bare OpenCV way: knnMatch k=2 both directions, ratio test, mutual check.
std::size_t bare_bf(const cv::Mat& a, const cv::Mat& b, int norm) {
  cv::BFMatcher bf(norm);
  std::vector<std::vector<cv::DMatch>> ab, ba;
  bf.knnMatch(a, b, ab, 2);
  bf.knnMatch(b, a, ba, 2);
  std::vector<int> back(static_cast<std::size_t>(b.rows), -1);
  for (const auto& m : ba)
    if (m.size() == 2 && m[0].distance < 0.7f * m[1].distance)
      back[static_cast<std::size_t>(m[0].queryIdx)] = m[0].trainIdx;
  std::size_t n = 0;
  for (const auto& m : ab)
    if (m.size() == 2 && m[0].distance < 0.7f * m[1].distance &&
        back[static_cast<std::size_t>(m[0].trainIdx)] == m[0].queryIdx)
      ++n;
  return n;
}

void BM_BareBFMatcherKnn(benchmark::State& state, bool orb) {
  const Pair& p = pair(static_cast<int>(state.range(0)), orb);
  if (p.a.empty() || p.b.empty()) return state.SkipWithError("no data");
  std::size_t n = 0;
  for (auto _ : state) n = bare_bf(p.a, p.b, orb ? cv::NORM_HAMMING : cv::NORM_L2);
  state.counters["matches"] = static_cast<double>(n);
}

void BM_EigenL2Core(benchmark::State& state) {
  const Pair& p = pair(static_cast<int>(state.range(0)));
  if (p.a.empty() || p.b.empty()) return state.SkipWithError("no data");
  dfg::matcher::L2Matcher m;
  std::size_t n = 0;
  for (auto _ : state)
    n = m.match(p.a.ptr<float>(), p.a.rows, p.b.ptr<float>(), p.b.rows, 128, {0.7f, true}).size();
  state.counters["matches"] = static_cast<double>(n);
}

void BM_MatcherNode(benchmark::State& state, const char* backend, bool orb) {
  const Pair& p = pair(static_cast<int>(state.range(0)), orb);
  if (p.a.empty() || p.b.empty()) return state.SkipWithError("no data");
  auto r = dfg::testing::NodeRunner::of<dfg::matcher::Matcher>({{"backend", backend}});
  const auto fa = features(p.a, 0), fb = features(p.b, 0);
  dfg::Nanos stamp = 0;
  r.push("features", fa);
  r.step();
  std::size_t n = 0;
  for (auto _ : state) {
    state.PauseTiming();  // a fresh message per call (alternately a and b), not timed
    auto f = std::make_shared<dfg::msg::Features>(stamp % 2 ? fa : fb);
    f->stamp = ++stamp;
    r.clear_outputs();
    state.ResumeTiming();
    r.push("features", std::shared_ptr<const dfg::msg::Features>(f));
    r.step();
    state.PauseTiming();
    n = r.last<dfg::msg::Matches>("matches")->matches.size();
    state.ResumeTiming();
  }
  state.counters["matches"] = static_cast<double>(n);
}

}  // namespace

BENCHMARK_CAPTURE(BM_BareBFMatcherKnn, sift, false)
    ->Arg(1000)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MatcherNode, sift_eigen, "eigen", false)
    ->Arg(1000)
    ->Arg(1500)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MatcherNode, sift_opencv, "opencv", false)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EigenL2Core)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BareBFMatcherKnn, orb, true)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MatcherNode, orb_eigen, "eigen", true)
    ->Arg(1000)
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
