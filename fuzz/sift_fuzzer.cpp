// Fuzzes the sift node's image input through the node harness: key images whose image has any
// width, height, step, encoding and buffer size (image_values.hpp), with each descriptor
// (sift, akaze, orb) and the black-border mask on or off.
//
// Contract for bad input: a counted drop, never a crash, an exception out of process() or a
// sanitizer report; published features hold one descriptor row per keypoint, each keypoint
// inside the image.
#include <fuzzer/FuzzedDataProvider.h>

#include <opencv2/core.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "dfg/testing.hpp"
#include "dfg_msg/vision.hpp"
#include "image_values.hpp"
#include "sift.hpp"

// OpenCV single-threaded: its worker threads made LeakSanitizer's stop-the-world fail ("Tracer
// caught signal 11", a fatal LSan error, not a finding) on a loaded machine, and one thread keeps
// every run of an input the same.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::setNumThreads(0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  static const char* kDescriptors[] = {"sift", "akaze", "orb"};
  dfg::Value::Map params;
  params["descriptor"] = std::string(kDescriptors[in.ConsumeIntegralInRange<int>(0, 2)]);
  params["max_features"] = in.ConsumeIntegralInRange<int>(1, 200);
  params["mask_black_border"] = in.ConsumeBool();
  params["black_border_margin_px"] = in.ConsumeIntegralInRange<int>(0, 10);
  auto r = dfg::testing::NodeRunner::of<dfg::sift::Sift>(params);
  r.start();
  std::size_t seen = 0;
  dfg::Nanos stamp = 0;
  while (in.remaining_bytes() > 0) {
    dfg::msg::KeyImage k;
    k.stamp = stamp = dfg::fuzz::stamp(in, stamp);
    k.index = seen;
    k.image = dfg::fuzz::image(in);
    k.image.stamp = k.stamp;
    r.push("key_image", std::move(k));
    r.step();
    const auto out = r.outputs<dfg::msg::Features>("features");
    for (; seen < out.size(); ++seen) {
      const dfg::msg::Features& f = *out[seen];
      const dfg::msg::Image& im = f.key_image->image;
      const std::size_t rows = f.keypoints.size();
      const std::size_t cols = static_cast<std::size_t>(f.descriptor_size);
      const bool sized = f.descriptor_type == dfg::msg::Features::DescriptorType::kBinary
                             ? f.descriptors_u8.size() == rows * cols
                             : f.descriptors_f32.size() == rows * cols;
      if (rows == 0 || !sized) {
        std::fprintf(stderr, "features: %zu keypoints, descriptors of the wrong size\n", rows);
        __builtin_trap();
      }
      for (const auto& kp : f.keypoints)
        if (!(kp.x >= -1 && kp.y >= -1 && kp.x <= im.width + 1 && kp.y <= im.height + 1)) {
          std::fprintf(stderr, "keypoint (%g, %g) outside the %dx%d image\n", kp.x, kp.y, im.width,
                       im.height);
          __builtin_trap();
        }
    }
  }
  r.stop();
  return 0;
}
