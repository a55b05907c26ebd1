#include "pose_buffer.hpp"

#include <algorithm>

namespace dfg::key_image_gate {

StampedPose interpolate(const StampedPose& a, const StampedPose& b, double u) {
  StampedPose out;
  out.t = (1.0 - u) * a.t + u * b.t;
  out.q = a.q.slerp(u, b.q).normalized();  // Eigen's slerp takes the shorter arc
  return out;
}

PoseBuffer::Lookup PoseBuffer::at(Nanos t, Nanos max_gap, StampedPose& out) const {
  if (poses_.empty()) return Lookup::kWait;
  auto it = std::lower_bound(poses_.begin(), poses_.end(), t,
                             [](const StampedPose& p, Nanos s) { return p.stamp < s; });
  if (it == poses_.end()) return Lookup::kWait;
  if (it->stamp == t) {
    out = *it;
    return Lookup::kOk;
  }
  if (it == poses_.begin()) return Lookup::kTooOld;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const Nanos gap = elapsed(a.stamp, b.stamp);  // saturated: stamps may be anywhere in int64
  if (gap > max_gap) return Lookup::kGap;
  const double u = static_cast<double>(t - a.stamp) / static_cast<double>(gap);
  out = interpolate(a, b, u);
  out.stamp = t;
  out.msg = u < 0.5 ? a.msg : b.msg;
  return Lookup::kOk;
}

void PoseBuffer::forget_before(Nanos t) {
  while (poses_.size() > 1 && poses_[1].stamp <= t) poses_.pop_front();
}

void PoseBuffer::keep_span(Nanos span) {
  if (poses_.empty()) return;
  const Nanos limit = elapsed(span, poses_.back().stamp);  // back - span, saturated
  while (poses_.size() > 1 && poses_.front().stamp < limit) poses_.pop_front();
}

}  // namespace dfg::key_image_gate
