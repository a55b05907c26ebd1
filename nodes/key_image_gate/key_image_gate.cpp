#include "key_image_gate.hpp"

#include <cmath>
#include <exception>

#include <spdlog/logger.h>

#include "baseline_criterion.hpp"
#include "dfg_geometry/pose_msg.hpp"

namespace dfg::key_image_gate {

namespace {
bool pose_valid(const msg::Pose& p, Eigen::Quaterniond& q, Eigen::Vector3d& t) {
  Eigen::Matrix3d R;
  if (!geometry::pose_from_msg(p, R, t)) return false;
  q = Eigen::Quaterniond(R).normalized();
  return true;
}

msg::Pose to_message(const StampedPose& p, Nanos stamp) {
  msg::Pose out;
  if (p.msg) {
    out.frame_id = p.msg->frame_id;
    out.has_covariance = p.msg->has_covariance;  // of the nearer neighbour
    out.covariance = p.msg->covariance;
  }
  out.stamp = stamp;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.T.R.data()) = p.q.toRotationMatrix();
  out.T.t = {p.t.x(), p.t.y(), p.t.z()};
  return out;
}
}  // namespace

void KeyImageGate::declare(Contract& c) {
  c.doc(
      "Selects key images by the sideways/vertical baseline to the last key image (thesis 4.1, "
      "eq. 4.1), pairs each frame with the interpolated camera pose, undistorts the key images");
  c.input<msg::Image>("image", "camera frames (gray, BGR or depth) with their camera model")
      .default_queue(8);
  c.input<msg::Pose>(
       "pose", "camera poses in W, stamps strictly increasing (e.g. pose_integrator at IMU rate)")
      .default_queue(1024);
  c.output<msg::KeyImage>(
      "key_image",
      "undistorted key image (camera without distortion), its pose at the frame's stamp, index");
  c.param<double>(
       "min_baseline", 0.2,
       "B_min (m): a frame becomes a key image when |t_x| or |t_y| of the motion in the last key "
       "image's camera frame exceeds it")
      .range(1e-4, 100.0);
  c.param<int>(
       "max_held_frames", 8,
       "frames held while waiting for a pose after their stamp; beyond, the oldest is dropped")
      .range(0, 1000);
  c.param<double>(
       "max_pose_gap_s", 0.1,
       "largest stamp difference of the two poses a frame's pose is interpolated between")
      .range(1e-6, 60.0);
  c.param<double>("pose_history_s", 5.0, "how far back poses are kept for frames that arrive late")
      .range(0.01, 3600.0);
  c.param("output_intrinsics", "same",
          "'same': the undistorted image keeps fx fy cx cy; 'optimal': "
          "cv::getOptimalNewCameraMatrix(alpha)")
      .one_of({"same", "optimal"});
  c.param<double>("optimal_alpha", 0.0,
                  "for output_intrinsics 'optimal': 0 keeps only valid pixels, 1 keeps all")
      .range(0.0, 1.0);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name :
       {"dropped_bad_camera", "dropped_bad_pose", "dropped_corrupt_image", "dropped_held_overflow",
        "dropped_image_out_of_order", "dropped_no_pose_before", "dropped_pose_gap",
        "dropped_pose_out_of_order", "dropped_undistort_failed", "held_at_stop", "not_key",
        "undistort_maps_built"})
    c.counter(name);
}

KeyImageGate::KeyImageGate(const Params& p)
    : min_baseline_(p.get<double>("min_baseline")),
      max_held_(static_cast<std::size_t>(p.get<int>("max_held_frames"))),
      max_gap_(from_seconds(p.get<double>("max_pose_gap_s"))),
      history_(from_seconds(p.get<double>("pose_history_s"))),
      undistorter_(p.get<std::string>("output_intrinsics") == "optimal" ? OutputIntrinsics::kOptimal
                                                                        : OutputIntrinsics::kSame,
                   p.get<double>("optimal_alpha")) {}

void KeyImageGate::process(Context& ctx) {
  if (auto pose = ctx.input<msg::Pose>("pose")) on_pose(ctx, pose);
  if (auto image = ctx.input<msg::Image>("image")) on_image(ctx, image);
}

void KeyImageGate::on_pose(Context& ctx, const std::shared_ptr<const msg::Pose>& pose) {
  StampedPose sp;
  if (!pose_valid(*pose, sp.q, sp.t)) {
    ctx.count("dropped_bad_pose");
    ctx.log().warn("pose at {} holds NaN/Inf or no rotation: dropped", pose->stamp);
    return;
  }
  if (last_pose_stamp_ && pose->stamp <= *last_pose_stamp_) {
    ctx.count("dropped_pose_out_of_order");
    ctx.log().warn("pose at {} is not newer than the last one ({}): dropped", pose->stamp,
                   *last_pose_stamp_);
    return;
  }
  last_pose_stamp_ = pose->stamp;
  sp.stamp = pose->stamp;
  sp.msg = pose;
  poses_.add(std::move(sp));
  resolve_held(ctx);
  poses_.keep_span(history_);
}

void KeyImageGate::on_image(Context& ctx, const std::shared_ptr<const msg::Image>& image) {
  if (!image->consistent()) {
    ctx.count("dropped_corrupt_image");
    ctx.log().warn("image at {} is corrupt ({}x{}, step {}, {} bytes): dropped", image->stamp,
                   image->width, image->height, image->step, image->data.size());
    return;
  }
  if (!camera_valid(image->camera, image->width, image->height)) {
    ctx.count("dropped_bad_camera");
    ctx.log().warn(
        "image at {} has an unusable camera model (fx {}, fy {}, {}x{} for a {}x{} image): dropped",
        image->stamp, image->camera.fx, image->camera.fy, image->camera.width, image->camera.height,
        image->width, image->height);
    return;
  }
  if (last_image_stamp_ && image->stamp <= *last_image_stamp_) {
    ctx.count("dropped_image_out_of_order");
    ctx.log().warn("image at {} is not newer than the last one ({}): dropped", image->stamp,
                   *last_image_stamp_);
    return;
  }
  last_image_stamp_ = image->stamp;
  held_.push_back(image);
  resolve_held(ctx);
  while (held_.size() > max_held_) {
    ctx.count("dropped_held_overflow");
    ctx.log().warn("image at {} waited for a pose after it in vain (max_held_frames {}): dropped",
                   held_.front()->stamp, max_held_);
    held_.pop_front();
  }
}

void KeyImageGate::resolve_held(Context& ctx) {
  while (!held_.empty()) {
    const auto& image = held_.front();
    StampedPose pose;
    const PoseBuffer::Lookup r = poses_.at(image->stamp, max_gap_, pose);
    if (r == PoseBuffer::Lookup::kWait) return;  // and so do all later frames
    if (r == PoseBuffer::Lookup::kTooOld) {
      ctx.count("dropped_no_pose_before");
      ctx.log().warn("image at {} is older than every buffered pose (oldest {}): dropped",
                     image->stamp, poses_.oldest());
    } else if (r == PoseBuffer::Lookup::kGap) {
      ctx.count("dropped_pose_gap");
      ctx.log().warn("image at {} falls into a gap of more than {} s between poses: dropped",
                     image->stamp, to_seconds(max_gap_));
    } else {
      decide(ctx, *image, pose);
      poses_.forget_before(image->stamp);
    }
    held_.pop_front();
  }
}

void KeyImageGate::decide(Context& ctx, const msg::Image& image, const StampedPose& pose) {
  if (have_key_) {
    const Eigen::Vector3d t_c = motion_in_key_frame(key_.q, key_.t, pose.t);  // eq. 4.1
    if (!exceeds_baseline(t_c, min_baseline_)) {
      ctx.count("not_key");
      return;
    }
  }
  msg::KeyImage out;
  out.stamp = image.stamp;
  out.index = next_index_;
  out.pose = to_message(pose, image.stamp);
  out.image.stamp = image.stamp;
  out.image.seq = image.seq;
  try {
    if (undistorter_.undistort(image, out.image)) {
      ctx.count("undistort_maps_built");
      ctx.log().info("undistortion maps built for a {}x{} camera (fx {:.2f}, k1 {:.4f})",
                     image.width, image.height, image.camera.fx, image.camera.k1);
    }
  } catch (const std::exception& e) {
    ctx.count("dropped_undistort_failed");
    ctx.log().warn("image at {}: undistortion failed ({}): dropped", image.stamp, e.what());
    return;
  }
  have_key_ = true;
  key_ = pose;
  ++next_index_;
  ctx.publish("key_image", std::move(out));
}

void KeyImageGate::stop(Context& ctx) {
  if (!held_.empty()) {
    ctx.count("held_at_stop", static_cast<std::int64_t>(held_.size()));
    ctx.log().info("{} frame(s) still waiting for a pose at stop", held_.size());
    held_.clear();
  }
}

}  // namespace dfg::key_image_gate

DFG_NODE(dfg::key_image_gate::KeyImageGate, "key_image_gate")
