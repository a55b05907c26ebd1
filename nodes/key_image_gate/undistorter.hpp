#pragma once
// Undistorter: removes radial-tangential lens distortion with maps computed once per camera
// model (cv::initUndistortRectifyMap) and applied by cv::remap for every key image.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "dfg_msg/image.hpp"

namespace dfg::key_image_gate {

enum class OutputIntrinsics {
  kSame,     ///< the output keeps fx fy cx cy (pixels near the border may come from outside)
  kOptimal,  ///< cv::getOptimalNewCameraMatrix with `alpha` (0: only valid pixels, 1: all)
};

class Undistorter {
 public:
  Undistorter(OutputIntrinsics mode, double alpha) : mode_(mode), alpha_(alpha) {}

  /// Writes the undistorted image (tightly packed, same encoding) and its camera model (no
  /// distortion) into `out`. The caller has checked `in.consistent()` and the camera model.
  /// Returns true when new maps were built for this call.
  bool undistort(const msg::Image& in, msg::Image& out);

  std::size_t cached_models() const { return cache_.size(); }

 private:
  struct Entry {
    msg::CameraModel in;   ///< the input model, with width/height of the image
    msg::CameraModel out;  ///< the output model
    cv::Mat map1, map2;
    std::uint64_t used = 0;
  };
  Entry& maps_for(const msg::CameraModel& cam, bool& built);

  OutputIntrinsics mode_;
  double alpha_;
  std::vector<Entry> cache_;  ///< a few models, least recently used evicted
  std::uint64_t clock_ = 0;
  static constexpr std::size_t kMaxModels = 4;
};

/// True when the model can describe an image of w x h (positive finite focal lengths, finite
/// coefficients, and a size that is either unset (0) or the image's).
bool camera_valid(const msg::CameraModel& cam, int w, int h);

}  // namespace dfg::key_image_gate
