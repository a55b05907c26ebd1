// Fuzzes key_image_gate's image and pose inputs through the node harness: frames of any width,
// height, step, encoding and buffer size with any camera model, and poses that may be NaN, not
// rotations, repeated or out of order, interleaved in any order, under parameters drawn from
// their declared ranges.
//
// Contract for bad input: a counted drop, never a crash, an exception out of process() or a
// sanitizer report; every key image it publishes is consistent (tightly packed, the input's
// size), has an undistorted camera and a finite pose.
#include <fuzzer/FuzzedDataProvider.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "dfg/testing.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/vision.hpp"
#include "fuzz_values.hpp"
#include "image_values.hpp"
#include "key_image_gate.hpp"

namespace {

dfg::msg::Pose pose(FuzzedDataProvider& in) {
  dfg::msg::Pose p;
  if (in.ConsumeBool()) {  // a rotation about z
    const double a = in.ConsumeFloatingPointInRange<double>(-4.0, 4.0);
    p.T.R = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  } else {
    for (double& v : p.T.R) v = dfg::fuzz::number(in);
  }
  p.T.t = {dfg::fuzz::number(in), dfg::fuzz::number(in), dfg::fuzz::number(in)};
  return p;
}

[[noreturn]] void fail(const char* what, const dfg::msg::KeyImage& k) {
  std::fprintf(stderr, "key image %llu at %lld: %s (%dx%d step %d, %zu bytes)\n",
               static_cast<unsigned long long>(k.index), static_cast<long long>(k.stamp), what,
               k.image.width, k.image.height, k.image.step, k.image.data.size());
  __builtin_trap();
}

}  // namespace

// OpenCV single-threaded: its worker threads made LeakSanitizer's stop-the-world fail ("Tracer
// caught signal 11", a fatal LSan error, not a finding) on a loaded machine, and one thread keeps
// every run of an input the same.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::setNumThreads(0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  dfg::Value::Map params;
  params["min_baseline"] = in.ConsumeFloatingPointInRange<double>(1e-4, 1.0);
  params["max_held_frames"] = in.ConsumeIntegralInRange<int>(0, 10);
  params["max_pose_gap_s"] = in.ConsumeFloatingPointInRange<double>(1e-6, 1.0);
  params["pose_history_s"] = in.ConsumeFloatingPointInRange<double>(0.01, 10.0);
  params["output_intrinsics"] = std::string(in.ConsumeBool() ? "same" : "optimal");
  params["optimal_alpha"] = in.ConsumeProbability<double>();
  auto r = dfg::testing::NodeRunner::of<dfg::key_image_gate::KeyImageGate>(params);
  r.start();
  dfg::Nanos image_stamp = 0, pose_stamp = 0;
  std::size_t seen = 0;
  while (in.remaining_bytes() > 0) {
    if (in.ConsumeBool()) {
      dfg::msg::Pose p = pose(in);
      p.stamp = pose_stamp = dfg::fuzz::stamp(in, pose_stamp);
      r.push("pose", p);
    } else {
      dfg::msg::Image m = dfg::fuzz::image(in);
      m.stamp = image_stamp = dfg::fuzz::stamp(in, image_stamp);
      r.push("image", std::move(m));
    }
    r.step();
    const auto out = r.outputs<dfg::msg::KeyImage>("key_image");
    for (; seen < out.size(); ++seen) {
      const dfg::msg::KeyImage& k = *out[seen];
      const dfg::msg::Image& im = k.image;
      if (!im.consistent()) fail("inconsistent image", k);
      if (im.step != im.width * dfg::msg::Image::channels(im.encoding))
        fail("not tightly packed", k);
      if (im.camera.distorted()) fail("camera still distorted", k);
      for (double v : k.pose.T.R)
        if (!std::isfinite(v)) fail("pose rotation not finite", k);
      if (!std::isfinite(k.pose.T.t.x) || !std::isfinite(k.pose.T.t.y) ||
          !std::isfinite(k.pose.T.t.z))
        fail("pose position not finite", k);
    }
  }
  r.stop();
  return 0;
}
