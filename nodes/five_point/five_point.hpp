#pragma once
// The "five_point" node: refines the second key image's pose from the matches (thesis 4.2.2).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera_geometry.hpp"
#include "dfg/node.hpp"
#include "dfg_msg/vision.hpp"

namespace dfg::five_point {

/// Essential matrix by the five-point algorithm inside a robust estimator
/// (cv::findEssentialMat), relative pose by cv::recoverPose, scale from the prior camera
/// centres' distance; emits the refined second camera P2' = P1 composed with [R|t].
class FivePoint final : public Node {
 public:
  static void declare(Contract& c);
  explicit FivePoint(const Params& p);
  void process(Context& ctx) override;

  /// The core of process(): fills `out` (always, the prior when refinement fails) and returns
  /// the counter that says what happened ("refined" or "unrefined_<reason>"), or
  /// "dropped_<reason>" when the matches cannot even carry a prior (out is then unusable).
  std::string refine(const std::shared_ptr<const msg::Matches>& m, msg::RelativePose& out,
                     std::string& detail);

 private:
  void prior_mask(const RigidPose& p1, const RigidPose& p2, msg::RelativePose& out) const;
  /// Marks the matches whose Sampson distance to E (normalized coordinates) is below thr.
  int sampson_mask(const Eigen::Matrix3d& E, double thr, std::vector<std::uint8_t>& mask) const;
  double threshold(const msg::Matches& m) const;  ///< threshold_px in normalized coordinates
  /// Final inliers of the refined [Rr|tr] (a_, b_ filled), scale from the prior baseline.
  template <class Unrefined>
  std::string accept(const RigidPose& p1, double baseline, const Eigen::Matrix3d& Rr,
                     const Eigen::Vector3d& tr, double thr, msg::RelativePose& out,
                     Unrefined&& unrefined);
  /// refinement: imu_anchored.
  template <class Unrefined>
  std::string anchored(const RigidPose& p1, const RigidPose& p2, double baseline,
                       const msg::Matches& m, msg::RelativePose& out, Unrefined&& unrefined);

  enum class Refinement { kFivePoint, kImuAnchored, kNone };  ///< parameter `refinement`
  Refinement refinement_;
  double prior_rotation_sigma_, prior_direction_sigma_, pixel_sigma_px_, prior_gate_px_;
  int method_;
  double threshold_px_, confidence_;
  int max_iters_, min_inliers_, refine_iterations_;
  double min_baseline_;
  // buffers reused between calls
  std::vector<cv::Point2d> x1_, x2_, in1_, in2_;
  std::vector<std::uint8_t> sampson_;
  std::vector<Eigen::Vector3d> a_, b_;
};

}  // namespace dfg::five_point
