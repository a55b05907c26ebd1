#pragma once
// The "flow_matcher" node: correspondences between consecutive key images from optical-flow
// tracks instead of descriptors (beyond the thesis; docs/evaluation.md, "Beyond the thesis").
//
// Why: SIFT descriptors of thin beams against the sky, or of a weakly textured surface, are few
// and unstable between views 0.2 m apart, so the ratio-tested matches that survive are too few
// to triangulate the wiry frame of thesis 6.6 (0% success in every descriptor configuration
// here). Corners of the previous key image (Shi-Tomasi) tracked into the current one with
// pyramidal Lucas-Kanade (OpenCV) need no descriptor and follow a beam junction as long as its
// neighbourhood moves as a whole. Each track is kept only when tracking it back lands within
// `max_fb_error_px` of where it started (forward-backward check), which rejects the tracks that
// slid along an edge or jumped to a lookalike.
//
// Output: the same Matches the descriptor matcher gives (first = previous key image), so
// five_point and the triangulator run unchanged; the Features it carries hold keypoints only
// (descriptor_size 0) and match i pairs keypoint i of both.
#include <memory>

#include <opencv2/core.hpp>

#include "dfg/node.hpp"
#include "dfg_msg/vision.hpp"

namespace dfg::flow_matcher {

struct FlowSettings {
  int max_corners = 1000;
  double quality_level = 0.01;  ///< of the strongest corner's min eigenvalue
  double min_distance_px = 7;
  int block_size = 7;
  int border_margin_px =
      4;  ///< corners this close to the undistorted image's black border are skipped
  int window_px = 21;
  int max_level = 4;  ///< pyramid levels above the image (4: displacements up to ~250 px)
  double max_fb_error_px = 1.0;
};

/// The tracks of `first`'s corners in `second` (grey images of one size): matched keypoints,
/// keypoint i of `a` with keypoint i of `b`; `distance` of a match = its forward-backward error.
struct Tracks {
  std::vector<msg::Keypoint> a, b;
  std::vector<float> fb_error;
  int corners = 0;  ///< detected in `first`
};
Tracks track(const cv::Mat& first, const cv::Mat& second, const FlowSettings& s);

class FlowMatcher final : public Node {
 public:
  static void declare(Contract& c);
  explicit FlowMatcher(const Params& p);
  void process(Context& ctx) override;

 private:
  FlowSettings s_;
  std::shared_ptr<const msg::KeyImage> previous_;
  cv::Mat previous_gray_;
};

}  // namespace dfg::flow_matcher
