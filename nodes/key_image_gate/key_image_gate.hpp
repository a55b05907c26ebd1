#pragma once
// key_image_gate: selects key images from the camera stream by the baseline criterion of
// thesis 4.1 (eq. 4.1), pairs each frame with the camera pose at its stamp, and undistorts the
// key images.
#include <deque>
#include <memory>
#include <optional>

#include "dfg/node.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/vision.hpp"
#include "pose_buffer.hpp"
#include "undistorter.hpp"

namespace dfg::key_image_gate {

class KeyImageGate final : public Node {
 public:
  static void declare(Contract& c);
  explicit KeyImageGate(const Params& p);
  void process(Context& ctx) override;
  void stop(Context& ctx) override;

 private:
  void on_pose(Context& ctx, const std::shared_ptr<const msg::Pose>& pose);
  void on_image(Context& ctx, const std::shared_ptr<const msg::Image>& image);
  /// Decides the held frames that the buffered poses now cover, oldest first.
  void resolve_held(Context& ctx);
  void decide(Context& ctx, const msg::Image& image, const StampedPose& pose);

  double min_baseline_;
  std::size_t max_held_;
  Nanos max_gap_, history_;

  PoseBuffer poses_;
  std::optional<Nanos> last_pose_stamp_, last_image_stamp_;
  std::deque<std::shared_ptr<const msg::Image>> held_;
  Undistorter undistorter_;

  bool have_key_ = false;
  StampedPose key_;
  std::uint64_t next_index_ = 0;
};

}  // namespace dfg::key_image_gate
