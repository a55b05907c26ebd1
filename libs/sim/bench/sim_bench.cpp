// The simulator's benchmarks (libs/sim, no node): the renderer at 640x360 on one core for the
// default scene (target: at least 30 fps), per encoding and per scene, on 1 and 2 threads, and
// scene loading.
#include <benchmark/benchmark.h>

#include "dfg_msg/image.hpp"
#include "dfg_sim/dynamics.hpp"
#include "dfg_sim/frames.hpp"
#include "dfg_sim/renderer.hpp"
#include "dfg_sim/scene_loader.hpp"

using namespace dfg::sim;

namespace {

dfg::msg::CameraModel default_camera() {
  dfg::msg::CameraModel c;
  c.width = 640, c.height = 360, c.fx = 565, c.fy = 565, c.cx = 319.5, c.cy = 179.5;
  c.k1 = -0.25, c.k2 = 0.06, c.p1 = 0.0005, c.p2 = -0.0003;
  return c;
}

std::shared_ptr<const Scene> scene_named(const std::string& name) {
  if (name == "default")
    return std::make_shared<Scene>(load_scene_text(default_scene_text(), "default", ""));
  return std::make_shared<Scene>(
      load_scene_file(std::string(DFG_SOURCE_DIR) + "/graphs/scenes/" + name + ".yaml"));
}

// Renders from the start pose, moving 1 cm and turning slightly per frame (no caching between
// frames).
void render_loop(benchmark::State& state, const std::string& scene_name,
                 dfg::msg::Image::Encoding enc, int threads = 1) {
  auto scene = scene_named(scene_name);
  RenderSettings rs;
  rs.encoding = enc;
  rs.threads = threads;
  Renderer r(scene, default_camera(), rs);
  dfg::msg::Image img;
  std::uint64_t k = 0;
  for (auto _ : state) {
    DroneState s;
    s.p = scene->start_position + Vec3{0.01 * static_cast<double>(k % 100), 0, 0};
    s.yaw = scene->start_yaw + 0.002 * static_cast<double>(k % 100);
    Rigid T{s.R_SQ() * R_QC(), s.p};
    r.render(T, 10.0, k++, img, nullptr);
    benchmark::DoNotOptimize(img.data.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

static void BM_RenderDefaultScene_Bgr(benchmark::State& s) {
  render_loop(s, "default", dfg::msg::Image::Encoding::kBgr8);
}
// The pixel pass on state.range(0) threads (1: the rows above); wall time is what counts here.
static void BM_RenderDefaultScene_Bgr_Threads(benchmark::State& s) {
  render_loop(s, "default", dfg::msg::Image::Encoding::kBgr8, static_cast<int>(s.range(0)));
}
static void BM_RenderDefaultScene_Gray(benchmark::State& s) {
  render_loop(s, "default", dfg::msg::Image::Encoding::kGray8);
}
static void BM_RenderEmergingObstacle_Bgr(benchmark::State& s) {
  render_loop(s, "emerging_obstacle", dfg::msg::Image::Encoding::kBgr8);
}
static void BM_RenderPerson_Bgr(benchmark::State& s) {
  render_loop(s, "assisted_person", dfg::msg::Image::Encoding::kBgr8);
}
static void BM_RenderWiryFrame_Bgr(benchmark::State& s) {
  render_loop(s, "assisted_wiry_frame", dfg::msg::Image::Encoding::kBgr8);
}
BENCHMARK(BM_RenderDefaultScene_Bgr)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderDefaultScene_Bgr_Threads)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderDefaultScene_Gray)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderEmergingObstacle_Bgr)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderPerson_Bgr)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderWiryFrame_Bgr)->Unit(benchmark::kMillisecond);

// Scene loading with texture generation (start-up cost).
static void BM_LoadDefaultScene(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(load_scene_text(default_scene_text(), "default", "").shapes.size());
}
BENCHMARK(BM_LoadDefaultScene)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
