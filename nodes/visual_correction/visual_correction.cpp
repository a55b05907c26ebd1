#include "visual_correction.hpp"

#include <cmath>

#include <Eigen/Dense>

#include <spdlog/logger.h>
#include <opencv2/imgproc.hpp>

#include "dfg_geometry/pose_msg.hpp"

namespace dfg::visual_correction {

bool to_camera_pose(const msg::Pose& p, CameraPose& out) {
  return geometry::pose_from_msg(p, out.R, out.c);
}

namespace {
void write_pose(const CameraPose& p, const Matrix6& cov, msg::Pose& out) {
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.T.R.data()) = p.R;
  out.T.t = {p.c.x(), p.c.y(), p.c.z()};
  out.has_covariance = true;
  Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(out.covariance.data()) = cov;
}
}  // namespace

void VisualCorrection::declare(Contract& c) {
  c.doc(
      "Corrects the IMU pose's drift with the camera: frames tracked against fixed landmarks, "
      "their PnP pose fused in an error-state Kalman filter of the drift (gated); the IMU poses "
      "and the frames published again with the corrected pose and its covariance");
  c.input<msg::Pose>("imu_pose", "IMU camera poses in W (pose_integrator), stamps increasing")
      .default_queue(256);
  c.input<msg::KeyImage>(
       "imu_frame",
       "every frame with its IMU pose (a key_image_gate with a tiny min_baseline), undistorted")
      .default_queue(4);
  c.output<msg::Pose>("pose", "the IMU poses corrected, with the covariance over (x y z rx ry rz)");
  c.output<msg::KeyImage>("frame", "the frames again, with their corrected pose and covariance");
  c.param<double>("position_walk", 0.0015, "m/sqrt(s): the drift's position random walk")
      .range(0.0, 10.0);
  c.param<double>("velocity_walk", 0.0025,
                  "m/s/sqrt(s): random walk of the drift's rate (the velocity bias' walk)")
      .range(0.0, 10.0);
  c.param<double>("initial_velocity", 0.008, "m/s: std of the velocity bias at the start")
      .range(0.0, 10.0);
  c.param<double>("attitude_walk", 0.002, "rad/sqrt(s): random walk of the heading's drift")
      .range(0.0, 10.0);
  c.param<double>("tilt_walk", 0.0002,
                  "rad/sqrt(s): random walk of roll and pitch (measured against gravity)")
      .range(0.0, 10.0);
  c.param<std::vector<double>>("up", {0.0, -1.0, 0.0},
                               "W's up direction (the default: the camera was level at the start)");
  c.param<double>("gate_chi2", 22.46,
                  "a measurement whose normalised innovation squared exceeds it is not fused "
                  "(chi-square, 6 dof: 22.46 is 0.999)")
      .range(0.1, 1e9);
  c.param<int>("reset_after_rejections", 10,
               "so many measurements not fused in a row: the landmarks are dropped and made anew")
      .range(1, 1000000);
  c.param<int>("max_tracks", 200, "tracked corners at most").range(10, 100000);
  c.param<int>("min_tracks", 120, "fewer: new corners are detected").range(0, 100000);
  c.param<double>("min_corner_distance", 12.0, "px between corners").range(1.0, 1000.0);
  c.param<double>("corner_quality", 0.01, "Shi-Tomasi quality relative to the best corner")
      .range(1e-6, 1.0);
  c.param<double>("max_fb_error", 1.0, "px: forward-backward tracking disagreement allowed")
      .range(0.01, 100.0);
  c.param<double>("min_parallax_deg", 6.0,
                  "a track is triangulated once its first and current rays part by this angle")
      .range(0.01, 90.0);
  c.param<double>("max_reprojection", 2.0, "px: triangulation check and PnP inlier bound")
      .range(0.01, 100.0);
  c.param<double>("min_range", 0.3, "m: nearer landmarks are not made").range(0.0, 1e6);
  c.param<double>("max_range", 30.0, "m: farther landmarks are not made").range(0.01, 1e6);
  c.param<int>("min_landmarks", 12, "tracked landmarks needed for a PnP").range(4, 100000);
  c.param<int>("min_inliers", 10, "PnP inliers needed for a measurement").range(4, 100000);
  c.param<double>("pixel_sigma", 1.0, "px: std of a tracked corner").range(1e-3, 100.0);
  c.param<double>("covariance_scale", 4.0,
                  "inflates the PnP covariance (the landmarks' own errors are not in it)")
      .range(1e-3, 1e6);
  c.param<int>("map_size", 0,
               "landmarks kept after their tracks are lost, to be found again (0: none)")
      .range(0, 1000000);
  c.param<int>("relocalise_every", 5, "frames between searches for kept landmarks")
      .range(1, 1000000);
  c.param<double>("relocalise_radius", 20.0,
                  "px around a kept landmark's predicted pixel searched for it")
      .range(1.0, 10000.0);
  c.param<int>("max_descriptor_distance", 50, "ORB Hamming distance of a match at most")
      .range(0, 256);
  c.param<double>("smoothing_s", 0.0,
                  "s: the published correction follows the filter's with this time constant (0: "
                  "at once); the motion between key images then stays the IMU's")
      .range(0.0, 1000.0);
  c.param<double>("frame_period_s", 0.0,
                  "s: a frame newer than the last tracked one by less than this is published "
                  "with the current correction but not tracked (0: every frame is tracked)")
      .range(0.0, 1000.0);
  c.param<double>("max_frame_motion", 0.5,
                  "m of IMU motion between consecutive frames taken for a pose jump: the "
                  "landmarks are dropped")
      .range(1e-3, 1e6);
  for (const char* name :
       {"frames", "dropped_bad_image", "dropped_bad_pose", "dropped_out_of_order",
        "dropped_pose_out_of_order", "measurements", "fused", "rejected", "bad_measurements",
        "no_measurement", "not_tracked", "tracks_lost", "corners_added", "landmarks_created",
        "landmark_outliers", "pose_jumps", "tracker_resets"})
    c.counter(name);
}

VisualCorrection::VisualCorrection(const Params& p) {
  DriftFilterSettings filter_settings;
  TrackerSettings tracker_settings;
  filter_settings.position_walk = p.get<double>("position_walk");
  filter_settings.velocity_walk = p.get<double>("velocity_walk");
  filter_settings.initial_velocity = p.get<double>("initial_velocity");
  filter_settings.attitude_walk = p.get<double>("attitude_walk");
  filter_settings.tilt_walk = p.get<double>("tilt_walk");
  filter_settings.gate_chi2 = p.get<double>("gate_chi2");
  const auto up = p.get<std::vector<double>>("up");
  if (up.size() != 3 || !Eigen::Vector3d(up[0], up[1], up[2]).allFinite() ||
      Eigen::Vector3d(up[0], up[1], up[2]).norm() < 1e-6)
    throw ValueError("visual_correction: up must be three finite numbers, not all zero");
  filter_settings.up = Eigen::Vector3d(up[0], up[1], up[2]).normalized();
  tracker_settings.max_tracks = p.get<int>("max_tracks");
  tracker_settings.min_tracks = p.get<int>("min_tracks");
  tracker_settings.min_corner_distance = p.get<double>("min_corner_distance");
  tracker_settings.corner_quality = p.get<double>("corner_quality");
  tracker_settings.max_fb_error = p.get<double>("max_fb_error");
  tracker_settings.min_parallax_deg = p.get<double>("min_parallax_deg");
  tracker_settings.max_reprojection = p.get<double>("max_reprojection");
  tracker_settings.min_range = p.get<double>("min_range");
  tracker_settings.max_range = p.get<double>("max_range");
  tracker_settings.min_landmarks = p.get<int>("min_landmarks");
  tracker_settings.min_inliers = p.get<int>("min_inliers");
  tracker_settings.pixel_sigma = p.get<double>("pixel_sigma");
  tracker_settings.covariance_scale = p.get<double>("covariance_scale");
  tracker_settings.map_size = p.get<int>("map_size");
  tracker_settings.relocalise_every = p.get<int>("relocalise_every");
  tracker_settings.relocalise_radius = p.get<double>("relocalise_radius");
  tracker_settings.max_descriptor_distance = p.get<int>("max_descriptor_distance");
  max_frame_motion_ = p.get<double>("max_frame_motion");
  reset_after_rejections_ = p.get<int>("reset_after_rejections");
  smoothing_s_ = p.get<double>("smoothing_s");
  frame_period_s_ = p.get<double>("frame_period_s");
  if (!(tracker_settings.min_range < tracker_settings.max_range))
    throw ValueError("visual_correction: min_range must be below max_range");
  if (tracker_settings.min_tracks > tracker_settings.max_tracks)
    throw ValueError("visual_correction: min_tracks must not exceed max_tracks");
  filter_ = DriftFilter(filter_settings);
  tracker_ = LandmarkTracker(tracker_settings);
}

void VisualCorrection::process(Context& ctx) {
  if (auto pose = ctx.input<msg::Pose>("imu_pose")) on_pose(ctx, *pose);
  if (auto frame = ctx.input<msg::KeyImage>("imu_frame")) {
    if (!on_frame(ctx, *frame)) return;
    msg::KeyImage out = *frame;
    write_pose(published(*last_frame_imu_), filter_.pose_covariance(last_frame_imu_->c), out.pose);
    ctx.publish("frame", std::move(out));
  }
}

CameraPose VisualCorrection::published(const CameraPose& imu) const {
  CameraPose c;
  if (smoothing_s_ > 0) {
    c.R = pub_R_ * imu.R;
    c.c = pub_R_ * imu.c + pub_t_;
  } else {
    filter_.correct(imu.R, imu.c, c.R, c.c);
  }
  return c;
}

void VisualCorrection::follow_filter(double dt) {
  // A first-order lag towards the filter's correction: a fused measurement moves the published
  // pose over `smoothing_s` instead of at once, so that the motion between two key images stays
  // the IMU's (which a two-view triangulation needs) while the drift is still taken out.
  if (!(smoothing_s_ > 0)) return;
  const double a = 1.0 - std::exp(-dt / smoothing_s_);
  pub_t_ += a * (filter_.translation() - pub_t_);
  pub_R_ = exp_so3(a * log_so3(filter_.rotation() * pub_R_.transpose())) * pub_R_;
}

msg::Pose VisualCorrection::corrected_message(const msg::Pose& imu) const {
  msg::Pose out;
  out.stamp = imu.stamp;
  out.frame_id = imu.frame_id;
  CameraPose p;
  to_camera_pose(imu, p);
  write_pose(published(p), filter_.pose_covariance(p.c), out);
  return out;
}

void VisualCorrection::on_pose(Context& ctx, const msg::Pose& pose) {
  CameraPose p;
  if (!to_camera_pose(pose, p)) {
    ctx.count("dropped_bad_pose");
    ctx.log().warn("pose at {} holds NaN/Inf or no rotation: dropped", pose.stamp);
    return;
  }
  if (last_pose_stamp_ && pose.stamp <= *last_pose_stamp_) {
    ctx.count("dropped_pose_out_of_order");
    ctx.log().warn("pose at {} is not newer than the last one ({}): dropped", pose.stamp,
                   *last_pose_stamp_);
    return;
  }
  if (last_pose_stamp_) {
    const double dt = to_seconds(elapsed(*last_pose_stamp_, pose.stamp));
    filter_.predict(dt, p.c);
    follow_filter(dt);
  }
  last_pose_stamp_ = pose.stamp;
  ctx.publish("pose", corrected_message(pose));
}

bool VisualCorrection::on_frame(Context& ctx, const msg::KeyImage& frame) {
  ctx.count("frames");
  const msg::Image& img = frame.image;
  const auto& cam_model = img.camera;
  if (!img.consistent() || img.encoding == msg::Image::Encoding::kDepth32F ||
      !geometry::undistorted_camera_usable(img)) {
    ctx.count("dropped_bad_image");
    ctx.log().warn("frame at {}: corrupt image, depth encoding or unusable camera: skipped",
                   frame.stamp);
    return false;
  }
  CameraPose imu;
  if (!to_camera_pose(frame.pose, imu)) {
    ctx.count("dropped_bad_pose");
    ctx.log().warn("frame at {}: pose holds NaN/Inf or no rotation: skipped", frame.stamp);
    return false;
  }
  if (last_frame_stamp_ && frame.stamp <= *last_frame_stamp_) {
    ctx.count("dropped_out_of_order");
    ctx.log().warn("frame at {} is not newer than the last one ({}): skipped", frame.stamp,
                   *last_frame_stamp_);
    return false;
  }
  last_frame_stamp_ = frame.stamp;
  if (last_frame_imu_ && (imu.c - last_frame_imu_->c).norm() > max_frame_motion_) {
    // The landmarks' tracks span the jump: their triangulations would mix two poses.
    ctx.count("pose_jumps");
    ctx.log().warn(
        "frame at {}: the IMU pose jumped {:.2f} m since the last frame: landmarks "
        "dropped",
        frame.stamp, (imu.c - last_frame_imu_->c).norm());
    tracker_.reset();
  }
  last_frame_imu_ = imu;
  // A camera faster than the correction needs (a depth filter downstream gains from every
  // frame): the frames in between pass with the current correction. Tracking them too was
  // measured worse, not better (nodes/visual_correction/README.md, "Faster cameras").
  if (last_tracked_stamp_ &&
      to_seconds(elapsed(*last_tracked_stamp_, frame.stamp)) < frame_period_s_) {
    ctx.count("not_tracked");
    return true;
  }
  last_tracked_stamp_ = frame.stamp;

  const cv::Mat view(
      img.height, img.width, img.encoding == msg::Image::Encoding::kBgr8 ? CV_8UC3 : CV_8UC1,
      const_cast<std::uint8_t*>(img.data.data()), static_cast<std::size_t>(img.step));
  if (view.channels() == 3)
    cv::cvtColor(view, gray_, cv::COLOR_BGR2GRAY);
  else
    view.copyTo(gray_);
  const Pinhole cam{cam_model.fx, cam_model.fy, cam_model.cx, cam_model.cy};

  TrackerStats stats;
  tracker_.track(gray_, stats);
  CameraPose predicted;
  filter_.correct(imu.R, imu.c, predicted.R, predicted.c);
  tracker_.relocalise(gray_, cam, predicted, stats);
  if (auto m = tracker_.measure(cam, predicted, stats)) {
    ctx.count("measurements");
    switch (filter_.update(imu.R, imu.c, m->pose.R, m->pose.c, m->covariance)) {
      case DriftFilter::Update::kFused:
        ctx.count("fused");
        rejected_run_ = 0;
        break;
      case DriftFilter::Update::kRejected:
        ctx.count("rejected");
        ++rejected_run_;
        ctx.log().debug("frame at {}: PnP pose not fused (NIS {:.1f}, {} inliers)", frame.stamp,
                        filter_.last_nis(), m->inliers);
        break;
      case DriftFilter::Update::kBadMeasurement:
        ctx.count("bad_measurements");
        ++rejected_run_;
        break;
    }
    if (rejected_run_ >= reset_after_rejections_) {
      // The landmarks disagree with the filter for good (made from a bad stretch of tracks,
      // or the IMU pose moved under them): drop them, and make new ones from the filter's pose.
      ctx.count("tracker_resets");
      ctx.log().warn("frame at {}: {} visual measurements in a row not fused: landmarks dropped",
                     frame.stamp, rejected_run_);
      tracker_.reset();
      rejected_run_ = 0;
    }
  } else {
    ctx.count("no_measurement");
  }
  CameraPose corrected;
  filter_.correct(imu.R, imu.c, corrected.R, corrected.c);
  const double velocity_sigma =
      std::sqrt(filter_.covariance().bottomRightCorner<3, 3>().trace() / 3);
  tracker_.finish(gray_, cam, corrected, filter_.pose_covariance(imu.c), to_seconds(frame.stamp),
                  velocity_sigma, stats);
  ctx.count("tracks_lost", stats.lost);
  ctx.count("corners_added", stats.corners_added);
  ctx.count("landmarks_created", stats.landmarks_created);
  ctx.count("landmark_outliers", stats.landmark_outliers);
  ctx.count("landmarks_refound", stats.landmarks_refound);
  ctx.count("landmarks_forgotten", stats.landmarks_forgotten);
  return true;
}

}  // namespace dfg::visual_correction

DFG_NODE(dfg::visual_correction::VisualCorrection, "visual_correction")
