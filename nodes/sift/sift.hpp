#pragma once
// The "sift" node: keypoints and descriptors of each key image (thesis 4.2.1).
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <string>

#include "dfg/node.hpp"
#include "dfg_msg/vision.hpp"

namespace dfg::sift {

/// Detects and describes interest points on every key image: OpenCV SIFT (DoG keypoints,
/// 128-float descriptors) by default, or AKAZE / ORB (binary descriptors) as cheaper choices.
class Sift final : public Node {
 public:
  static void declare(Contract& c);
  explicit Sift(const Params& p);
  void process(Context& ctx) override;

  /// Builds the message for `key_image` (no publishing): the core of process(), reachable by
  /// tests and benchmarks. Returns false with `why` set to the drop reason on bad input.
  bool extract(const std::shared_ptr<const msg::KeyImage>& key_image, msg::Features& out,
               std::string& why);

 private:
  /// Pixels that are 0 in the image and their neighbourhood (the black border that
  /// undistortion leaves) masked out; empty when the image has no black pixel.
  const cv::Mat& black_border_mask(const cv::Mat& gray);

  std::string descriptor_;
  int max_features_;
  bool mask_black_border_;
  int black_border_margin_px_;
  cv::Ptr<cv::Feature2D> detector_;  // created once, reused for every image
  std::vector<cv::KeyPoint> keypoints_;
  cv::Mat descriptors_, gray_, mask_, zero_;
};

}  // namespace dfg::sift
