#pragma once
// PoseBuffer: the recent camera poses (stamp order), and the pose at any stamp between two of
// them: linear in position, slerp in rotation.
#include <deque>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dfg/time.hpp"
#include "dfg_msg/pose.hpp"

namespace dfg::key_image_gate {

struct StampedPose {
  Nanos stamp = 0;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< R_WC
  Eigen::Vector3d t = Eigen::Vector3d::Zero();            ///< camera centre in W
  std::shared_ptr<const msg::Pose> msg;                   ///< the message it came from
};

class PoseBuffer {
 public:
  enum class Lookup {
    kOk,      ///< `out` holds the pose at the stamp
    kWait,    ///< no pose at or after the stamp yet
    kTooOld,  ///< the stamp is older than every buffered pose
    kGap,     ///< the poses around the stamp are further apart than the allowed gap
  };

  /// Appends a pose; the caller guarantees strictly increasing stamps.
  void add(StampedPose p) { poses_.push_back(std::move(p)); }
  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  Nanos newest() const { return poses_.back().stamp; }
  Nanos oldest() const { return poses_.front().stamp; }

  /// The pose at `t`; `max_gap` bounds the distance between the two poses interpolated.
  Lookup at(Nanos t, Nanos max_gap, StampedPose& out) const;

  /// Forgets poses that no stamp >= t can need (keeps the last one at or before t).
  void forget_before(Nanos t);
  /// Forgets poses older than newest() - span (keeps at least one).
  void keep_span(Nanos span);

 private:
  std::deque<StampedPose> poses_;
};

/// Interpolates between a (u = 0) and b (u = 1).
StampedPose interpolate(const StampedPose& a, const StampedPose& b, double u);

}  // namespace dfg::key_image_gate
