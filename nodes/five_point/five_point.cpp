#include "five_point.hpp"

#include <spdlog/logger.h>

#include <algorithm>
#include <opencv2/calib3d.hpp>

#include "pose_refinement.hpp"

namespace dfg::five_point {
namespace {

int parse_method(const std::string& m) {
  if (m == "ransac") return cv::RANSAC;
  if (m == "lmeds") return cv::LMEDS;
  if (m == "usac_default") return cv::USAC_DEFAULT;
  if (m == "usac_fast") return cv::USAC_FAST;
  if (m == "usac_accurate") return cv::USAC_ACCURATE;
  if (m == "usac_parallel") return cv::USAC_PARALLEL;
  return cv::USAC_MAGSAC;  // "usac_magsac" (the contract admits no other value)
}

// Keypoints of `f` at the match indices, in normalized image coordinates of its camera.
bool normalized(const msg::Features& f, const std::vector<msg::Match>& m, bool first,
                std::vector<cv::Point2d>& out) {
  const msg::CameraModel& c = f.key_image->image.camera;
  out.resize(m.size());
  const auto n = static_cast<std::int64_t>(f.keypoints.size());
  for (std::size_t k = 0; k < m.size(); ++k) {
    const std::int64_t i = first ? m[k].first : m[k].second;
    if (i < 0 || i >= n) return false;
    const auto& p = f.keypoints[static_cast<std::size_t>(i)];
    out[k] = {(p.x - c.cx) / c.fx, (p.y - c.cy) / c.fy};
  }
  if (c.distorted()) {  // key images are undistorted, but be exact if one is not
    const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    std::vector<cv::Point2d> px(out.size());
    for (std::size_t k = 0; k < out.size(); ++k)
      px[k] = {out[k].x * c.fx + c.cx, out[k].y * c.fy + c.cy};
    cv::undistortPoints(px, out, K, std::vector<double>{c.k1, c.k2, c.p1, c.p2, c.k3});
  }
  return true;
}

}  // namespace

void FivePoint::declare(Contract& c) {
  c.doc(
      "Refines the later key image's pose from the matches: five-point essential matrix + robust "
      "estimator, "
      "scale from the prior baseline (thesis 4.2.2)");
  c.input<msg::Matches>("matches",
                        "matches between consecutive key images (with their poses and cameras)");
  c.output<msg::RelativePose>(
      "relative_pose",
      "the refined second camera P2' in the world frame, or the prior (refined = false)");
  c.param("method", "usac_fast", "robust estimator of cv::findEssentialMat")
      .one_of({"ransac", "lmeds", "usac_default", "usac_fast", "usac_accurate", "usac_parallel",
               "usac_magsac"});
  c.param("refinement", "five_point",
          "five_point: essential matrix by the robust estimator, then LM (thesis 4.2.2); "
          "imu_anchored: LM from the prior with the prior's rotation and direction as soft "
          "constraints (no robust estimator); none: the prior passes on with the matches that fit "
          "its epipolar geometry (within prior_gate_px)")
      .one_of({"five_point", "imu_anchored", "none"});
  c.param<double>("prior_rotation_sigma_deg", 0.5,
                  "imu_anchored: standard deviation of the prior's relative rotation (deg)")
      .range(1e-3, 180.0);
  c.param<double>("prior_direction_sigma_deg", 5.0,
                  "imu_anchored: standard deviation of the prior's baseline direction (deg)")
      .range(1e-3, 180.0);
  c.param<double>("pixel_sigma_px", 0.5,
                  "imu_anchored: standard deviation of a keypoint's position (px)")
      .range(1e-3, 100.0);
  c.param<double>("prior_gate_px", 4.0,
                  "imu_anchored: matches farther than this (px, Sampson) from the prior's "
                  "epipolar geometry do not pull on the estimate; none: they are no inliers")
      .range(0.01, 1000.0);
  c.param<double>("threshold_px", 1.0, "inlier threshold (px; normalized by the mean focal length)")
      .range(0.01, 100.0);
  c.param<double>("confidence", 0.999, "RANSAC confidence").range(0.5, 0.999999);
  c.param<int>("max_iters", 1000, "maximum robust-estimator iterations").range(1, 1000000);
  c.param<int>("min_inliers", 15,
               "fewer inliers (after the cheirality check) leave the prior unrefined")
      .range(5, 100000);
  c.param<int>("refine_iterations", 10,
               "Levenberg-Marquardt iterations on the truncated Sampson distances after the "
               "robust estimate (0: off)")
      .range(0, 1000);
  c.param<double>("min_baseline", 1e-3,
                  "prior camera centres closer than this (m) carry no scale: unrefined")
      .range(0.0, 100.0);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name :
       {"dropped_bad_input", "refined", "unrefined_bad_camera", "unrefined_bad_pose",
        "unrefined_by_choice", "unrefined_degenerate", "unrefined_no_baseline",
        "unrefined_opencv_error", "unrefined_too_few_inliers", "unrefined_too_few_matches"})
    c.counter(name);
}

FivePoint::FivePoint(const Params& p)
    : refinement_(p.get<std::string>("refinement") == "none"           ? Refinement::kNone
                  : p.get<std::string>("refinement") == "imu_anchored" ? Refinement::kImuAnchored
                                                                       : Refinement::kFivePoint),
      prior_rotation_sigma_(p.get<double>("prior_rotation_sigma_deg") * M_PI / 180.0),
      prior_direction_sigma_(p.get<double>("prior_direction_sigma_deg") * M_PI / 180.0),
      pixel_sigma_px_(p.get<double>("pixel_sigma_px")),
      prior_gate_px_(p.get<double>("prior_gate_px")),
      method_(parse_method(p.get<std::string>("method"))),
      threshold_px_(p.get<double>("threshold_px")),
      confidence_(p.get<double>("confidence")),
      max_iters_(p.get<int>("max_iters")),
      min_inliers_(p.get<int>("min_inliers")),
      refine_iterations_(p.get<int>("refine_iterations")),
      min_baseline_(p.get<double>("min_baseline")) {}

double FivePoint::threshold(const msg::Matches& m) const {
  const auto& c1 = m.first->key_image->image.camera;
  const auto& c2 = m.second->key_image->image.camera;
  return threshold_px_ / ((c1.fx + c1.fy + c2.fx + c2.fy) / 4.0);
}

int FivePoint::sampson_mask(const Eigen::Matrix3d& E, double thr,
                            std::vector<std::uint8_t>& mask) const {
  mask.assign(x1_.size(), 0);
  int n = 0;
  for (std::size_t k = 0; k < x1_.size(); ++k) {
    const bool in = std::abs(sampson(E, {x1_[k].x, x1_[k].y, 1}, {x2_[k].x, x2_[k].y, 1})) < thr;
    mask[k] = in ? 1 : 0;
    n += in;
  }
  return n;
}

void FivePoint::prior_mask(const RigidPose& p1, const RigidPose& p2, msg::RelativePose& out) const {
  // refinement: none asks for the prior's matches within prior_gate_px (the prior is not
  // corrected, so its own error must fit); otherwise those within the inlier threshold
  const double px = refinement_ == Refinement::kNone ? prior_gate_px_ : threshold_px_;
  // matches consistent with the prior's epipolar geometry (Sampson distance), so the
  // triangulator gets the geometry it is handed and the matches that fit it
  out.inlier_mask.assign(x1_.size(), 0);
  out.inliers = 0;
  if (!valid(p1, 1e-3) || !valid(p2, 1e-3) || (p2.t - p1.t).norm() < std::max(min_baseline_, 1e-12))
    return;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  relative(p1, p2, R, t);
  out.inliers = sampson_mask(cross_matrix(t.normalized()) * R,
                             threshold(*out.matches) * px / threshold_px_, out.inlier_mask);
}

std::string FivePoint::refine(const std::shared_ptr<const msg::Matches>& m, msg::RelativePose& out,
                              std::string& detail) {
  auto fail = [&](const char* counter, std::string why) {
    detail = std::move(why);
    return std::string(counter);
  };
  if (!m || !m->first || !m->second || !m->first->key_image || !m->second->key_image)
    return fail("dropped_bad_input", "matches without both features and key images");
  out.stamp = m->stamp;
  out.matches = m;
  out.first = m->first->key_image->pose;
  out.second_prior = m->second->key_image->pose;
  out.second = out.second_prior;
  out.refined = false;
  out.inliers = 0;
  out.inlier_mask.assign(m->matches.size(), 0);

  const msg::CameraModel& c1 = m->first->key_image->image.camera;
  const msg::CameraModel& c2 = m->second->key_image->image.camera;
  if (!camera_ok(c1) || !camera_ok(c2))
    return fail("unrefined_bad_camera", "camera model without focal length");
  if (!normalized(*m->first, m->matches, true, x1_) ||
      !normalized(*m->second, m->matches, false, x2_))
    return fail("dropped_bad_input", "match index outside the keypoints");

  const RigidPose p1 = from_msg(out.first), p2 = from_msg(out.second_prior);
  // the prior passes on, with the matches that fit its own epipolar geometry
  auto unrefined = [&](const char* counter, std::string why) {
    prior_mask(p1, p2, out);
    return fail(counter, std::move(why));
  };
  if (!valid(p1, 1e-3) || !valid(p2, 1e-3))
    return unrefined("unrefined_bad_pose", "prior pose not finite or not a rotation");
  const double baseline = (p2.t - p1.t).norm();
  if (baseline < min_baseline_ || baseline <= 0)
    return unrefined("unrefined_no_baseline", "prior baseline " + std::to_string(baseline) + " m");
  const std::size_t n = m->matches.size();
  if (n < static_cast<std::size_t>(std::max(5, min_inliers_)))
    return unrefined("unrefined_too_few_matches", std::to_string(n) + " matches");

  if (refinement_ == Refinement::kNone) return unrefined("unrefined_by_choice", "refinement: none");
  if (refinement_ == Refinement::kImuAnchored)
    return anchored(p1, p2, baseline, *m, out, unrefined);

  const double thr = threshold(*m);
  cv::Mat E, mask, R, t;
  int good = 0;
  try {
    E = cv::findEssentialMat(x1_, x2_, cv::Mat::eye(3, 3, CV_64F), method_, confidence_, thr,
                             max_iters_, mask);
    if (E.rows < 3 || E.cols != 3 || !cv::checkRange(E))
      return unrefined("unrefined_degenerate", "no essential matrix");
    E = E.rowRange(0, 3).clone();  // a minimal sample may give several stacked solutions
    // The inliers of the estimate: Sampson distance to E below the threshold, the same test
    // for every method (MAGSAC's own mask is much stricter, LMedS has none of its own).
    Eigen::Matrix3d Ee;
    for (int i = 0; i < 9; ++i) Ee(i / 3, i % 3) = E.at<double>(i / 3, i % 3);
    sampson_mask(Ee, thr, sampson_);
    const int n_in = static_cast<int>(std::count(sampson_.begin(), sampson_.end(), 1));
    if (n_in < min_inliers_)
      return unrefined("unrefined_too_few_inliers",
                       std::to_string(n_in) + " inliers of " + std::to_string(n));
    // recoverPose picks the one of E's four decompositions that puts the most points in front
    // of both cameras. A vote over at most kCheiralityVoters evenly spread inliers decides as
    // well as all of them and costs a fraction (it triangulates each point four times); the
    // final inliers are checked point by point below.
    constexpr int kCheiralityVoters = 100;
    const int every = std::max(1, n_in / kCheiralityVoters);
    in1_.clear();
    in2_.clear();
    for (std::size_t k = 0, seen = 0; k < n; ++k) {
      if (!sampson_[k] || seen++ % static_cast<std::size_t>(every) != 0) continue;
      in1_.push_back(x1_[k]);
      in2_.push_back(x2_[k]);
    }
    good = cv::recoverPose(E, in1_, in2_, cv::Mat::eye(3, 3, CV_64F), R, t);
  } catch (const cv::Exception& e) {
    return unrefined("unrefined_opencv_error", e.what());
  }
  if (good <= 0) return unrefined("unrefined_degenerate", "no decomposition puts points in front");
  Eigen::Matrix3d Rr;
  Eigen::Vector3d tr;
  for (int i = 0; i < 9; ++i) Rr(i / 3, i % 3) = R.at<double>(i / 3, i % 3);
  for (int i = 0; i < 3; ++i) tr(i) = t.at<double>(i);
  if (!Rr.allFinite() || !tr.allFinite() || tr.norm() < 0.5)
    return unrefined("unrefined_degenerate", "non-finite relative pose");

  // Levenberg-Marquardt on the (truncated) Sampson distances of all matches, then the final
  // inliers: close to the refined epipolar geometry and in front of both cameras.
  a_.resize(n);
  b_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    a_[k] = {x1_[k].x, x1_[k].y, 1.0};
    b_[k] = {x2_[k].x, x2_[k].y, 1.0};
  }
  if (refine_iterations_ > 0) refine_relative_pose(Rr, tr, a_, b_, thr, refine_iterations_);
  return accept(p1, baseline, Rr, tr, thr, out, unrefined);
}

template <class Unrefined>
std::string FivePoint::accept(const RigidPose& p1, double baseline, const Eigen::Matrix3d& Rr,
                              const Eigen::Vector3d& tr, double thr, msg::RelativePose& out,
                              Unrefined&& unrefined) {
  const std::size_t n = a_.size();
  const Eigen::Matrix3d Er = cross_matrix(tr) * Rr;
  int inliers = 0;
  for (std::size_t k = 0; k < n; ++k) {
    double z1 = 0, z2 = 0;
    const bool in = std::abs(sampson(Er, a_[k], b_[k])) < thr &&
                    depths(Rr, tr, a_[k], b_[k], z1, z2) && z1 > 0 && z2 > 0;
    out.inlier_mask[k] = in ? 1 : 0;
    inliers += in;
  }
  if (inliers < min_inliers_)
    return unrefined("unrefined_too_few_inliers",
                     std::to_string(inliers) + " inliers after refinement");
  // X_2 = Rr X_1 + tr with |tr| = 1: camera 2's centre in camera 1 is -Rr^T tr; scale it to the
  // prior baseline and carry it into the world frame by the first (prior) camera.
  RigidPose p2r;
  p2r.R = p1.R * Rr.transpose();
  p2r.t = p1.t - baseline * (p1.R * Rr.transpose() * tr.normalized());
  to_msg(p2r, out.second);
  out.second.has_covariance = false;
  out.refined = true;
  out.inliers = inliers;
  return "refined";
}

template <class Unrefined>
std::string FivePoint::anchored(const RigidPose& p1, const RigidPose& p2, double baseline,
                                const msg::Matches& m, msg::RelativePose& out,
                                Unrefined&& unrefined) {
  // Why not the robust estimator here: between key images B_min apart with the obstacle several
  // metres away, the matches hardly separate a small rotation from a translation (the
  // bas-relief ambiguity), and the five-point estimate was measured 2.6-3.2 deg and up to 130
  // deg (direction) off where the IMU prior was 0.2-0.5 deg off (docs/evaluation.md, "IMU-
  // anchored refinement"). Starting from the prior, with the prior as a soft constraint, the
  // matches only correct what they do determine.
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  relative(p1, p2, R, t);
  t.normalize();
  const std::size_t n = x1_.size();
  a_.resize(n);
  b_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    a_[k] = {x1_[k].x, x1_[k].y, 1.0};
    b_[k] = {x2_[k].x, x2_[k].y, 1.0};
  }
  const double thr = threshold(m), per_px = thr / threshold_px_;
  const double gate = prior_gate_px_ * per_px;
  PosePrior prior{R, t, pixel_sigma_px_ * per_px / prior_rotation_sigma_,
                  pixel_sigma_px_ * per_px / prior_direction_sigma_};
  const Eigen::Matrix3d E0 = cross_matrix(t) * R;
  int gated = 0;
  for (std::size_t k = 0; k < n; ++k) gated += std::abs(sampson(E0, a_[k], b_[k])) < gate;
  if (gated < min_inliers_)
    return unrefined("unrefined_too_few_inliers", std::to_string(gated) + " matches within " +
                                                      std::to_string(prior_gate_px_) +
                                                      " px of the prior's epipolar geometry");
  if (refine_iterations_ > 0) {
    // Graduated truncation: the gate must be wide enough for the prior's own error, but a wide
    // truncation lets the few outlier pairs that happen to fall inside it outweigh the inliers
    // (each adds up to gate^2, an inlier about pixel_sigma^2): measured on the synthetic scene
    // of the tests, a 0.5 deg / 3 deg prior ended 2.5 deg off in direction after the gate
    // alone. So: the gate first, then 3 pixel sigmas around the estimate it gave.
    refine_relative_pose(R, t, a_, b_, gate, refine_iterations_, &prior);
    const double tight = std::min(gate, std::max(thr, 3.0 * pixel_sigma_px_ * per_px));
    if (tight < gate) refine_relative_pose(R, t, a_, b_, tight, refine_iterations_, &prior);
  }
  if (!R.allFinite() || !t.allFinite())
    return unrefined("unrefined_degenerate", "non-finite relative pose");
  return accept(p1, baseline, R, t, thr, out, unrefined);
}

void FivePoint::process(Context& ctx) {
  auto m = ctx.input<msg::Matches>("matches");
  if (!m) return;
  msg::RelativePose out;
  std::string detail;
  const std::string what = refine(m, out, detail);
  ctx.count(what);
  if (what.rfind("dropped_", 0) == 0) {
    ctx.log().warn("matches at stamp {}: {} ({}); dropped", m->stamp, what.substr(8), detail);
    return;
  }
  if (!out.refined)
    ctx.log().warn("matches at stamp {}: {} ({}); passing the prior on, unrefined", m->stamp,
                   what.substr(10), detail);
  ctx.publish("relative_pose", std::move(out));
}

}  // namespace dfg::five_point

DFG_NODE(dfg::five_point::FivePoint, "five_point")
