#pragma once
// visual_correction: corrects the IMU pose's drift with the camera. Every frame (with its IMU
// pose, from a key_image_gate that passes every frame) is tracked against fixed landmarks in W
// (LandmarkTracker); its pose by PnP is a measurement of the drift (DriftFilter), gated; every
// IMU pose is published corrected, with its covariance, and every frame again with its
// corrected pose, so that a depth filter and a map downstream work in the corrected W.
#include <memory>
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "dfg/node.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/vision.hpp"
#include "drift_filter.hpp"
#include "landmark_tracker.hpp"

namespace dfg::visual_correction {

class VisualCorrection final : public Node {
 public:
  static void declare(Contract& c);
  explicit VisualCorrection(const Params& p);
  void process(Context& ctx) override;

  const DriftFilter& filter() const { return filter_; }
  const LandmarkTracker& tracker() const { return tracker_; }

 private:
  /// One frame's work: tracking, PnP, fusion, new landmarks (or none within `frame_period_s`
  /// of the last tracked frame). False when the frame was skipped (bad image or pose, out of
  /// order): it is not published.
  bool on_frame(Context& ctx, const msg::KeyImage& frame);
  void on_pose(Context& ctx, const msg::Pose& pose);
  msg::Pose corrected_message(const msg::Pose& imu) const;
  /// The correction published: the filter's, or with `smoothing_s` one that follows it.
  CameraPose published(const CameraPose& imu) const;
  void follow_filter(double dt);

  DriftFilter filter_;
  LandmarkTracker tracker_;
  double max_frame_motion_;
  int reset_after_rejections_;
  double smoothing_s_;
  double frame_period_s_;
  Eigen::Matrix3d pub_R_ = Eigen::Matrix3d::Identity();  // the published correction
  Eigen::Vector3d pub_t_ = Eigen::Vector3d::Zero();
  int rejected_run_ = 0;
  std::optional<Nanos> last_pose_stamp_, last_frame_stamp_, last_tracked_stamp_;
  std::optional<CameraPose> last_frame_imu_;
  cv::Mat gray_;
};

/// The pose message's rotation and centre; false for NaN/Inf or a matrix that is no rotation.
bool to_camera_pose(const msg::Pose& p, CameraPose& out);

}  // namespace dfg::visual_correction
