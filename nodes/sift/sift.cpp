#include "sift.hpp"

#include <spdlog/logger.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <opencv2/imgproc.hpp>

namespace dfg::sift {

void Sift::declare(Contract& c) {
  c.doc(
      "Interest points + descriptors of each key image: SIFT (default), AKAZE or ORB (thesis "
      "4.2.1)");
  c.input<msg::KeyImage>("key_image", "undistorted key image (gray or BGR, 8 bit)");
  c.output<msg::Features>(
      "features", "keypoints and descriptors; key_image points at the input, stamp = its stamp");
  c.param("descriptor", "sift", "sift (128 floats), akaze (61-byte MLDB) or orb (32 bytes)")
      .one_of({"sift", "akaze", "orb"});
  c.param<int>("max_features", 1500,
               "keep at most this many keypoints, strongest first (detection cost barely depends "
               "on it, matching grows with its square; 500 lost an EuRoC pair, see README)")
      .range(1, 100000);
  c.param<double>("contrast_threshold", 0.04, "sift: DoG contrast threshold (Lowe/OpenCV)")
      .range(0.0, 1.0);
  c.param<double>("edge_threshold", 10.0, "sift: principal-curvature ratio limit")
      .range(1.0, 1000.0);
  c.param<double>("sigma", 1.6, "sift: Gaussian sigma of the first octave (px)").range(0.5, 10.0);
  c.param<int>("n_octave_layers", 3, "sift: layers per octave").range(1, 10);
  c.param<bool>(
      "mask_black_border", true,
      "ignore keypoints on or near pixels that are exactly 0 (the border undistortion leaves)");
  c.param<int>("black_border_margin_px", 6, "how far from a 0 pixel a keypoint must lie")
      .range(0, 100);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"dropped_bad_encoding", "dropped_bad_image", "dropped_no_features"})
    c.counter(name);
}

Sift::Sift(const Params& p)
    : descriptor_(p.get<std::string>("descriptor")),
      max_features_(p.get<int>("max_features")),
      mask_black_border_(p.get<bool>("mask_black_border")),
      black_border_margin_px_(p.get<int>("black_border_margin_px")) {
  if (descriptor_ == "orb") {
    detector_ = cv::ORB::create(max_features_);
  } else if (descriptor_ == "akaze") {
    detector_ = cv::AKAZE::create();
  } else {
    detector_ = cv::SIFT::create(max_features_, p.get<int>("n_octave_layers"),
                                 p.get<double>("contrast_threshold"),
                                 p.get<double>("edge_threshold"), p.get<double>("sigma"));
  }
}

const cv::Mat& Sift::black_border_mask(const cv::Mat& gray) {
  cv::compare(gray, 0, zero_, cv::CMP_EQ);  // 255 where the pixel is 0
  if (cv::countNonZero(zero_) == 0) {
    mask_.release();
    return mask_;
  }
  if (black_border_margin_px_ > 0) {
    const int k = 2 * black_border_margin_px_ + 1;
    cv::dilate(zero_, zero_, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
  }
  cv::bitwise_not(zero_, mask_);
  return mask_;
}

bool Sift::extract(const std::shared_ptr<const msg::KeyImage>& key_image, msg::Features& out,
                   std::string& why) {
  const msg::Image& im = key_image->image;
  if (!im.consistent()) {
    why = "bad_image";
    return false;
  }
  if (im.encoding != msg::Image::Encoding::kGray8 && im.encoding != msg::Image::Encoding::kBgr8) {
    why = "bad_encoding";
    return false;
  }
  // A header over the message's buffer: no copy. OpenCV never writes through it.
  const cv::Mat wrapped(
      im.height, im.width, im.encoding == msg::Image::Encoding::kBgr8 ? CV_8UC3 : CV_8UC1,
      const_cast<std::uint8_t*>(im.data.data()), static_cast<std::size_t>(im.step));
  const cv::Mat* gray = &wrapped;
  if (im.encoding == msg::Image::Encoding::kBgr8) {
    cv::cvtColor(wrapped, gray_, cv::COLOR_BGR2GRAY);
    gray = &gray_;
  }
  cv::Mat no_mask;
  const cv::Mat& mask = mask_black_border_ ? black_border_mask(*gray) : no_mask;

  try {
    // One call for every descriptor: AKAZE has no keypoint cap, so it describes them all and
    // the cap below keeps the strongest. Detecting, capping, then describing only the kept
    // ones builds AKAZE's nonlinear scale space twice (detect and compute each build it),
    // which cost more than describing the surplus (nodes/sift/README.md, Speed).
    detector_->detectAndCompute(*gray, mask, keypoints_, descriptors_);
  } catch (const cv::Exception& e) {
    why = std::string("opencv_error: ") + e.what();
    return false;
  }
  const int n = std::min<int>(static_cast<int>(keypoints_.size()), descriptors_.rows);
  if (n == 0) {
    why = "no_features";
    return false;
  }

  // retainBest keeps ties, so a cap can be exceeded by a few: enforce it, strongest first.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  if (n > max_features_) {
    std::nth_element(order.begin(), order.begin() + max_features_, order.end(), [&](int a, int b) {
      return keypoints_[static_cast<std::size_t>(a)].response >
             keypoints_[static_cast<std::size_t>(b)].response;
    });
    order.resize(static_cast<std::size_t>(max_features_));
    std::sort(order.begin(), order.end());
  }

  out.stamp = key_image->stamp;
  out.key_image = key_image;
  const bool binary = descriptors_.type() == CV_8U;
  out.descriptor_type =
      binary ? msg::Features::DescriptorType::kBinary : msg::Features::DescriptorType::kFloat32;
  out.descriptor_size = descriptors_.cols;
  out.keypoints.resize(order.size());
  const std::size_t row_bytes =
      static_cast<std::size_t>(descriptors_.cols) * descriptors_.elemSize();
  if (binary)
    out.descriptors_u8.resize(order.size() * row_bytes);
  else
    out.descriptors_f32.resize(order.size() * static_cast<std::size_t>(descriptors_.cols));
  auto* dst = binary ? static_cast<void*>(out.descriptors_u8.data())
                     : static_cast<void*>(out.descriptors_f32.data());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const cv::KeyPoint& kp = keypoints_[static_cast<std::size_t>(order[k])];
    out.keypoints[k] = msg::Keypoint{kp.pt.x, kp.pt.y, kp.size, kp.angle, kp.response, kp.octave};
    std::memcpy(static_cast<std::uint8_t*>(dst) + k * row_bytes, descriptors_.ptr(order[k]),
                row_bytes);
  }
  return true;
}

void Sift::process(Context& ctx) {
  auto key_image = ctx.input<msg::KeyImage>("key_image");
  if (!key_image) return;
  msg::Features out;
  std::string why;
  if (!extract(key_image, out, why)) {
    const std::string counter = why.rfind("opencv_error", 0) == 0 ? "opencv_error" : why;
    ctx.count("dropped_" + counter);
    ctx.log().warn("key image {} (stamp {}): dropped, {} ({}x{}, {} bytes)", key_image->index,
                   key_image->stamp, why, key_image->image.width, key_image->image.height,
                   key_image->image.data.size());
    return;
  }
  ctx.publish("features", std::move(out));
}

}  // namespace dfg::sift

DFG_NODE(dfg::sift::Sift, "sift")
