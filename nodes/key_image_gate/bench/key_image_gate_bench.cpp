// Cost of the gate at 640x360: a frame that becomes a key image (pose lookup, eq. 4.1,
// undistortion by cv::remap with the cached maps, KeyImage assembly, publish), a frame that
// does not, and side by side the bare cv::remap with the same maps and cv::undistort per call.
// The argument is OpenCV's thread count (cv::setNumThreads).
#include <benchmark/benchmark.h>

#include <sys/stat.h>
#include <cstdlib>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dfg/testing.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/vision.hpp"
#include "key_image_gate.hpp"

using namespace dfg;

namespace {

msg::CameraModel camera() {  // EuRoC cam0's lens scaled to 640x360
  msg::CameraModel c;
  c.width = 640;
  c.height = 360;
  c.fx = 458.654 * 640 / 752;
  c.fy = 457.296 * 640 / 752;
  c.cx = 367.215 * 640 / 752;
  c.cy = 248.375 * 360 / 480;
  c.k1 = -0.28340811;
  c.k2 = 0.07395907;
  c.p1 = 0.00019359;
  c.p2 = 1.76187114e-05;
  return c;
}

// A real photograph when the data is there (EuRoC cam0, centre crop), else noise.
cv::Mat photo() {
  std::string d;
  if (const char* e = std::getenv("DFG_DATA"); e && *e)
    d = e;
  else
    d = std::string(DFG_SOURCE_DIR) + "/../shared/data";
  cv::Mat m = cv::imread(d + "/euroc_v1_01_easy_micro/mav0/cam0/data/1403715273262142976.png",
                         cv::IMREAD_GRAYSCALE);
  if (m.empty()) {
    m = cv::Mat(360, 640, CV_8UC1);
    cv::randu(m, 0, 255);
    return m;
  }
  return m(cv::Rect((m.cols - 640) / 2, (m.rows - 360) / 2, 640, 360)).clone();
}

std::shared_ptr<const msg::Image> image_msg(const cv::Mat& m, Nanos stamp) {
  auto img = std::make_shared<msg::Image>();
  img->stamp = stamp;
  img->width = m.cols;
  img->height = m.rows;
  img->step = static_cast<int>(m.step);
  img->data.assign(m.data, m.data + m.total());
  img->camera = camera();
  return img;
}

msg::Pose pose(Nanos stamp, double x) {
  msg::Pose p;
  p.stamp = stamp;
  p.T.t = {x, 0, 0};
  return p;
}

void gate(benchmark::State& st, bool key) {
  cv::setNumThreads(static_cast<int>(st.range(0)));
  const cv::Mat m = photo();
  auto r = testing::NodeRunner::of<key_image_gate::KeyImageGate>();
  auto base = image_msg(m, 0);
  Nanos t = 0;
  std::int64_t n = 0;
  r.push("pose", pose(t, 0));
  r.push("image", base);
  r.step();  // first key image: maps built here, outside the timing
  for (auto _ : st) {
    t += from_millis(100);
    st.PauseTiming();
    auto img =
        std::make_shared<msg::Image>(*base);  // a new frame (its copy is not the gate's cost)
    img->stamp = t;
    std::shared_ptr<const msg::Image> frame = std::move(img);
    st.ResumeTiming();
    r.push("pose", pose(t, key ? static_cast<double>(++n) : 0.0));
    r.push("image", frame);
    r.step();
    if (n % 64 == 0) {
      st.PauseTiming();
      r.clear_outputs();
      st.ResumeTiming();
    }
  }
  st.counters["key_images"] = static_cast<double>(r.outputs<msg::KeyImage>("key_image").size());
}
void BM_GateKeyImage640x360(benchmark::State& st) { gate(st, true); }
void BM_GateNotKey640x360(benchmark::State& st) { gate(st, false); }

void BM_BareRemap640x360(benchmark::State& st) {
  cv::setNumThreads(static_cast<int>(st.range(0)));
  const cv::Mat m = photo();
  const msg::CameraModel c = camera();
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
  cv::Mat map1, map2, out;
  cv::initUndistortRectifyMap(K, D, cv::noArray(), K, m.size(), CV_16SC2, map1, map2);
  for (auto _ : st) {
    cv::remap(m, out, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    benchmark::DoNotOptimize(out.data);
  }
}

// The same remap into a freshly allocated message buffer, as the gate must (a published message
// is never reused): shows what allocation and first-touch page faults add.
void BM_BareRemapIntoNewBuffer640x360(benchmark::State& st) {
  cv::setNumThreads(static_cast<int>(st.range(0)));
  const cv::Mat m = photo();
  const msg::CameraModel c = camera();
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
  cv::Mat map1, map2;
  cv::initUndistortRectifyMap(K, D, cv::noArray(), K, m.size(), CV_16SC2, map1, map2);
  for (auto _ : st) {
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.total()));
    cv::Mat out(m.rows, m.cols, CV_8UC1, buf.data());
    cv::remap(m, out, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    benchmark::DoNotOptimize(buf.data());
  }
}

void BM_BareUndistortPerCall640x360(benchmark::State& st) {
  cv::setNumThreads(static_cast<int>(st.range(0)));
  const cv::Mat m = photo();
  const msg::CameraModel c = camera();
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
  cv::Mat out;
  for (auto _ : st) {
    cv::undistort(m, out, K, D);
    benchmark::DoNotOptimize(out.data);
  }
}

}  // namespace

#define DFG_BENCH(fn)                                                              \
  BENCHMARK(fn)->Arg(1)->Arg(2)->Repetitions(7)->ReportAggregatesOnly(true)->Unit( \
      benchmark::kMicrosecond)
DFG_BENCH(BM_GateKeyImage640x360);
DFG_BENCH(BM_BareRemap640x360);
DFG_BENCH(BM_BareRemapIntoNewBuffer640x360);
DFG_BENCH(BM_GateNotKey640x360);
DFG_BENCH(BM_BareUndistortPerCall640x360);
BENCHMARK_MAIN();
