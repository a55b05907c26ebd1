// visual_correction's cost on one core: one 640x360 frame (tracking, PnP, fusion, new landmarks)
// and one IMU pose (predict, correct, publish), through the test harness as a graph runs them.
// Beside them, in the same run, the frame's OpenCV work done by bare calls as a first version
// would (both frames' pyramids built, forward and backward Lucas-Kanade of 200 corners, a RANSAC
// PnP of 100 points); the node keeps the last frame's pyramid. BM_Frame's time is for 50
// frames (items_per_second: frames). Frames rendered by the simulator beforehand, pylons room.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "dfg/testing.hpp"
#include "dfg_sim/frames.hpp"
#include "dfg_sim/renderer.hpp"
#include "dfg_sim/scene_loader.hpp"
#include "visual_correction.hpp"

using namespace dfg;

namespace {

constexpr double kPi = 3.14159265358979323846;

msg::CameraModel camera() {
  msg::CameraModel c;
  c.width = 640, c.height = 360;
  c.fx = c.fy = 565.0;
  c.cx = 319.5, c.cy = 179.5;
  return c;
}

sim::Rigid pose_of(double t) {
  return sim::Rigid{
      sim::R_QC(),
      {0.1 * t, 0.3 * std::sin(2 * kPi * t / 4.0), 1.0 + 0.1 * std::sin(2 * kPi * t / 2.5)}};
}

msg::Pose to_msg(const sim::Rigid& T, Nanos stamp) {
  msg::Pose p;
  p.stamp = stamp;
  p.T = sim::to_msg(T);
  return p;
}

const std::vector<msg::KeyImage>& frames() {
  static const std::vector<msg::KeyImage> f = [] {
    auto scene =
        std::make_shared<sim::Scene>(sim::load_scene_text(sim::default_scene_text(), "inline", ""));
    sim::Renderer renderer(scene, camera(), sim::RenderSettings{msg::Image::Encoding::kBgr8, 2.0});
    std::vector<msg::KeyImage> out;
    for (int k = 0; k < 60; ++k) {
      msg::KeyImage f;
      f.stamp = from_seconds(0.1 * k) + 1;
      renderer.render(pose_of(0.1 * k), 0.0, static_cast<std::uint64_t>(k + 1), f.image, nullptr);
      f.image.stamp = f.stamp;
      f.image.camera = camera();
      f.pose = to_msg(pose_of(0.1 * k), f.stamp);
      out.push_back(std::move(f));
    }
    return out;
  }();
  return f;
}

void BM_Frame(benchmark::State& state) {
  const auto& f = frames();
  std::int64_t frames_run = 0;
  double fused = 0, landmarks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto r = testing::NodeRunner::of<visual_correction::VisualCorrection>(
        {{"map_size", static_cast<int>(state.range(0))}});
    for (std::size_t k = 0; k < 10; ++k) {  // warm-up: landmarks made
      r.push("imu_frame", f[k]);
      r.step();
    }
    state.ResumeTiming();
    for (std::size_t k = 10; k < f.size(); ++k) {
      r.push("imu_frame", f[k]);
      r.step();
    }
    state.PauseTiming();
    frames_run += static_cast<std::int64_t>(f.size() - 10);
    fused += static_cast<double>(r.counter("fused"));
    landmarks +=
        static_cast<double>(r.node_as<visual_correction::VisualCorrection>().tracker().landmarks());
    state.ResumeTiming();
  }
  state.SetItemsProcessed(frames_run);
  state.counters["fused_per_frame"] = fused / static_cast<double>(frames_run);
  state.counters["landmarks_at_end"] = landmarks / static_cast<double>(state.iterations());
}
// map_size 0 (the default) and 1500 (kept landmarks, searched for every 5th frame)
BENCHMARK(BM_Frame)->Arg(0)->Arg(1500)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BareOpenCv(benchmark::State& state) {
  const auto& f = frames();
  std::vector<cv::Mat> gray;
  for (const auto& k : f) {
    cv::Mat g;
    cv::cvtColor(cv::Mat(k.image.height, k.image.width, CV_8UC3,
                         const_cast<std::uint8_t*>(k.image.data.data())),
                 g, cv::COLOR_BGR2GRAY);
    gray.push_back(g);
  }
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(gray[0], corners, 200, 0.01, 12);
  // 100 landmarks: the corners at 3 m, seen from the first pose (a fixed PnP problem).
  const cv::Matx33d K(565, 0, 319.5, 0, 565, 179.5, 0, 0, 1);
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (std::size_t i = 0; i < corners.size() && i < 100; ++i) {
    const double z = 3.0 + 0.01 * static_cast<double>(i);
    obj.emplace_back((corners[i].x - 319.5) / 565 * z, (corners[i].y - 179.5) / 565 * z, z);
    img.emplace_back(corners[i].x, corners[i].y);
  }
  const cv::Size win(21, 21);
  std::size_t k = 1;
  for (auto _ : state) {
    std::vector<cv::Mat> p0, p1;
    cv::buildOpticalFlowPyramid(gray[k - 1], p0, win, 3);
    cv::buildOpticalFlowPyramid(gray[k], p1, win, 3);
    std::vector<cv::Point2f> next, back;
    std::vector<unsigned char> ok;
    std::vector<float> err;
    cv::calcOpticalFlowPyrLK(p0, p1, corners, next, ok, err, win, 3);
    cv::calcOpticalFlowPyrLK(p1, p0, next, back, ok, err, win, 3);
    cv::Mat rvec = cv::Mat::zeros(3, 1, CV_64F), tvec = cv::Mat::zeros(3, 1, CV_64F);
    std::vector<int> inliers;
    cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, true, 100, 2.0f, 0.99, inliers);
    benchmark::DoNotOptimize(inliers.data());
    k = k + 1 < gray.size() ? k + 1 : 1;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BareOpenCv)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ImuPose(benchmark::State& state) {
  auto r = testing::NodeRunner::of<visual_correction::VisualCorrection>();
  Nanos t = 1;
  for (auto _ : state) {
    t += from_seconds(1.0 / 170);
    r.push("imu_pose", to_msg(pose_of(to_seconds(t)), t));
    r.step();
    if (r.outputs<msg::Pose>("pose").size() > 4096) {
      state.PauseTiming();
      r = testing::NodeRunner::of<visual_correction::VisualCorrection>();
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ImuPose)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
BENCHMARK_MAIN();
