// sift node vs a bare cv::SIFT detect+compute on the same 640x360 real image, side by side.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdlib>

#include <cstdlib>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dfg/testing.hpp"
#include "sift.hpp"

namespace {

cv::Mat image_640x360() {
  const char* env = std::getenv("DFG_DATA");
  const std::string dir = env ? env : std::string(DFG_SOURCE_DIR) + "/../shared/data";
  // a textured EuRoC frame (1527 DoG keypoints in this crop, so the caps below matter)
  cv::Mat img =
      cv::imread(dir + "/euroc_v1_01_easy_micro/lcd_frames/left_img_1.png", cv::IMREAD_GRAYSCALE);
  if (img.empty()) return {};
  return img(cv::Rect((img.cols - 640) / 2, (img.rows - 360) / 2, 640, 360)).clone();
}

std::shared_ptr<const dfg::msg::KeyImage> key_image(const cv::Mat& m) {
  auto k = std::make_shared<dfg::msg::KeyImage>();
  k->image.width = m.cols;
  k->image.height = m.rows;
  k->image.step = m.cols;
  k->image.data.assign(m.data, m.data + m.total());
  return k;
}

void BM_BareOpenCvSift(benchmark::State& state) {
  const cv::Mat img = image_640x360();
  if (img.empty()) return state.SkipWithError("no data");
  auto sift = cv::SIFT::create(static_cast<int>(state.range(0)));
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  for (auto _ : state) {
    sift->detectAndCompute(img, cv::noArray(), kp, desc);
    benchmark::DoNotOptimize(desc.data);
  }
  state.counters["features"] = static_cast<double>(kp.size());
}

void BM_SiftNode(benchmark::State& state, const char* descriptor) {
  const cv::Mat img = image_640x360();
  if (img.empty()) return state.SkipWithError("no data");
  auto r = dfg::testing::NodeRunner::of<dfg::sift::Sift>(
      {{"descriptor", descriptor}, {"max_features", static_cast<int>(state.range(0))}});
  auto in = key_image(img);
  std::size_t n = 0;
  dfg::Nanos stamp = 0;
  for (auto _ : state) {
    state.PauseTiming();  // a fresh message per call, not timed: the node's own cost only
    auto k = std::make_shared<dfg::msg::KeyImage>(*in);
    k->stamp = ++stamp;
    r.clear_outputs();
    state.ResumeTiming();
    r.push("key_image", std::shared_ptr<const dfg::msg::KeyImage>(k));
    r.step();
    state.PauseTiming();
    n = r.last<dfg::msg::Features>("features")->keypoints.size();
    state.ResumeTiming();
  }
  state.counters["features"] = static_cast<double>(n);
}

void BM_OpenCvOrb(benchmark::State& state) {
  const cv::Mat img = image_640x360();
  auto orb = cv::ORB::create(static_cast<int>(state.range(0)));
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  for (auto _ : state) orb->detectAndCompute(img, cv::noArray(), kp, desc);
  state.counters["features"] = static_cast<double>(kp.size());
}

// The same work as the node's akaze path: one detectAndCompute (one scale space), every
// keypoint described; the node then keeps the strongest.
void BM_OpenCvAkaze(benchmark::State& state) {
  const cv::Mat img = image_640x360();
  auto akaze = cv::AKAZE::create();
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  for (auto _ : state) akaze->detectAndCompute(img, cv::noArray(), kp, desc);
  state.counters["features"] = static_cast<double>(kp.size());
}

}  // namespace

BENCHMARK(BM_BareOpenCvSift)->Arg(1000)->Arg(1500)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SiftNode, sift, "sift")
    ->Arg(1000)
    ->Arg(1500)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SiftNode, akaze, "akaze")->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvAkaze)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SiftNode, orb, "orb")->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvOrb)->Arg(1000)->Unit(benchmark::kMillisecond);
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
